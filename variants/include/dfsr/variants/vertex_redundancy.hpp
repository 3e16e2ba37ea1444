// Redundancy check "vertex": a ⊆ b iff every vertex of a satisfies every row of b (exact for
// convex polytopes, up to the containment tolerance). The paper's choice.
#pragma once

#include "dfsr/roadmap/redundancy_check.hpp"

namespace dfsr::variants {

class VertexRedundancy final : public RedundancyCheck {
 public:
  /// tol (m): a vertex of a may stand this far outside a row of b.
  explicit VertexRedundancy(double tol = 1e-9) : RedundancyCheck(tol) {}

 protected:
  bool DoContains(const Piece& a, const Piece& b) const override;
};

}  // namespace dfsr::variants
