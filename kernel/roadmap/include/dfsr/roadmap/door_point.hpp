// Extension point: where on the intersection of two adjacent leaves the door goes. The door
// builder has decided adjacency and found the largest ball of the intersection; the rule picks
// the door point from it (the paper: the ball's centre).
#pragma once

#include <string>

#include "dfsr/geometry/lp.hpp"
#include "dfsr/roadmap/piece.hpp"

namespace dfsr {

class DoorPoint {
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
  /// True if the door is always the given ball's centre. Updaters that reuse doors across
  /// decompositions (GraphUpdater::needs_ball_centre_doors) need it: a largest ball survives
  /// clipping that misses it, other door points do not.
  virtual bool is_ball_centre() const = 0;
  virtual std::string spec() const = 0;

 protected:
  virtual Vec3 DoCompute(const Piece& a, const Piece& b, const ChebyshevBall& ball) const = 0;
};

}  // namespace dfsr
