// Extension point: where on the intersection of two adjacent leaves the door goes. The door
// builder has decided adjacency and found the largest ball of the intersection; the rule picks
// the door point from it (the paper: the ball's centre).
#pragma once

#include <string>

#include "dfsr/geometry/lp.hpp"
#include "dfsr/roadmap/piece.hpp"
#include "dfsr/roadmap/seam_variant.hpp"

namespace dfsr {

/// Whether the door is always the ball's centre is declared in the registry entry
/// (variants::Capability::kBallCentreDoors): updaters that reuse doors across decompositions
/// (prior(reuse_doors=true)) need it, as a largest ball survives clipping that misses it and
/// other door points do not.
class DoorPoint : public SeamVariant {
 public:
  virtual ~DoorPoint() = default;
  DoorPoint() = default;
  DoorPoint(const DoorPoint&) = delete;
  DoorPoint& operator=(const DoorPoint&) = delete;

  /// The door of adjacent pieces a and b; `ball` is a largest ball of a ∩ b (radius >= the
  /// adjacency threshold). Deterministic: the same pieces and ball give the same point.
  Vec3 Compute(const Piece& a, const Piece& b, const ChebyshevBall& ball) const {
    return DoCompute(a, b, ball);
  }

 protected:
  virtual Vec3 DoCompute(const Piece& a, const Piece& b, const ChebyshevBall& ball) const = 0;
};

}  // namespace dfsr
