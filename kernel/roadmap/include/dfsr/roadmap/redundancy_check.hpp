// Extension point: DeRedun of Algorithm 2 - is one decomposition piece contained in another?
#pragma once

#include <string>

#include "dfsr/roadmap/piece.hpp"
#include "dfsr/roadmap/seam_variant.hpp"

namespace dfsr {

/// Contract: Contains(a, b) is true iff piece a ⊆ piece b within the check's tolerance() (a
/// may stand that far out of b). Both pieces are bounded and non-empty; in Algorithm 2 they
/// are pieces of the same parent, but a check must not rely on that unless it says so. A check
/// declared non-exact in its registry entry (a baseline; variants::Capability::kExactContainment)
/// may answer false when a ⊆ b, but never true when a ⊄ b: dropping an uncovered piece loses
/// free space, keeping a nested one only costs pieces and graph size.
class RedundancyCheck : public SeamVariant {
 public:
  virtual ~RedundancyCheck() = default;
  /// `tolerance` (m, finite, >= 0): how far a may stand out of b and still count as inside.
  /// Throws dfsr::Error otherwise.
  explicit RedundancyCheck(double tolerance);
  RedundancyCheck(const RedundancyCheck&) = delete;
  RedundancyCheck& operator=(const RedundancyCheck&) = delete;

  /// False for an empty piece; false if a's AABB leaves b's AABB padded by tolerance() (at
  /// least 1e-9 m, for the rounding of the vertices the AABBs come from): a free pre-test that
  /// rejects no a within that distance of b. Otherwise the check's own DoContains.
  /// Inline: DeRedun calls it for every ordered pair of a leaf's pieces, and most pairs end
  /// at the pre-test.
  bool Contains(const Piece& a, const Piece& b) const {
    if (a.empty() || b.empty()) return false;
    // a within `tolerance` of b implies aabb(a) ⊆ aabb(b) padded by it: a free pre-test that
    // rejects no pair the check itself would accept at that distance.
    if (!b.geometry.aabb.ContainsPadded(a.geometry.aabb, pad_)) return false;
    return DoContains(a, b);
  }
  /// The containment tolerance (m) the check was made with.
  double tolerance() const { return tolerance_; }

 protected:
  virtual bool DoContains(const Piece& a, const Piece& b) const = 0;

 private:
  double tolerance_;
  /// The pre-test's pad: tolerance_, at least the vertices' rounding (1e-9 m). The AABBs are
  /// of computed vertices: the pad keeps their rounding from failing the pre-test of a piece
  /// that a check with tolerance 0 (exact arithmetic on the rows) accepts.
  double pad_;
};

}  // namespace dfsr
