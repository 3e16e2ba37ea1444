// Extension point: DeRedun of Algorithm 2 - is one decomposition piece contained in another?
#pragma once

#include <string>

#include "dfsr/roadmap/piece.hpp"

namespace dfsr {

/// Contract: Contains(a, b) is true iff piece a ⊆ piece b (within the kernel's containment
/// tolerance). Both pieces are bounded and non-empty; in Algorithm 2 they are pieces of the
/// same parent, but a check must not rely on that unless it says so.
class RedundancyCheck {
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
  virtual std::string spec() const = 0;
  /// Whether the check meets the contract above. A non-exact check (a baseline) may answer
  /// false when a ⊆ b, but never true when a ⊄ b: dropping an uncovered piece loses free
  /// space, keeping a nested one only costs pieces and graph size.
  virtual bool exact() const { return true; }

 protected:
  virtual bool DoContains(const Piece& a, const Piece& b) const = 0;
};

}  // namespace dfsr
