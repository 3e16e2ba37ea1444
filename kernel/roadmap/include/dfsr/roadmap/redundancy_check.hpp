// Extension point: DeRedun of Algorithm 2 - is one decomposition piece contained in another?
#pragma once

#include <string>

#include "dfsr/roadmap/piece.hpp"
#include "dfsr/roadmap/seam_variant.hpp"

namespace dfsr {

/// Contract: Contains(a, b) is true iff piece a ⊆ piece b (within the kernel's containment
/// tolerance). Both pieces are bounded and non-empty; in Algorithm 2 they are pieces of the
/// same parent, but a check must not rely on that unless it says so. A check declared non-exact
/// in its registry entry (a baseline; variants::Capability::kExactContainment) may answer
/// false when a ⊆ b, but never true when a ⊄ b: dropping an uncovered piece loses free space,
/// keeping a nested one only costs pieces and graph size.
class RedundancyCheck : public SeamVariant {
 public:
  virtual ~RedundancyCheck() = default;
  RedundancyCheck() = default;
  RedundancyCheck(const RedundancyCheck&) = delete;
  RedundancyCheck& operator=(const RedundancyCheck&) = delete;

  bool Contains(const Piece& a, const Piece& b) const {
    if (a.empty() || b.empty()) return false;
    if (!b.geometry.aabb.Padded(1e-9).Contains(a.geometry.aabb.lo) ||
        !b.geometry.aabb.Padded(1e-9).Contains(a.geometry.aabb.hi))
      return false;  // a ⊆ b implies aabb(a) ⊆ aabb(b): a free, exact pre-test.
    return DoContains(a, b);
  }

 protected:
  virtual bool DoContains(const Piece& a, const Piece& b) const = 0;
};

}  // namespace dfsr
