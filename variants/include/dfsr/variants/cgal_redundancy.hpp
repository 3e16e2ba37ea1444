// Redundancy check "cgal": the exact reference. a ⊆ b iff, for every row n·x <= d of b, the
// maximum of n·x over a (an LP solved exactly by CGAL's solver over CGAL::Gmpzf) is at most
// d + tol, compared exactly. CGAL types stay in the one translation unit that implements it.
#pragma once

#include "dfsr/roadmap/redundancy_check.hpp"

namespace dfsr::variants {

/// "Exact" means: every row's normal components and offset, and tol, are taken as the exact
/// rational values of their doubles, and the LP optimum and the comparison are computed without
/// rounding. The answer is then the exact truth for those polytopes, which are the stored rows,
/// not the ideal planes they round (a unit normal is itself rounded). a's cached vertices are
/// not used. If a's rows are exactly infeasible, a is empty and the answer is true.
class CgalRedundancy final : public RedundancyCheck {
 public:
  /// tol (m): b's offsets relaxed to d + tol (sum taken exactly). 0: no tolerance.
  explicit CgalRedundancy(double tol = 0.0) : RedundancyCheck(tol) {}

 protected:
  bool DoContains(const Piece& a, const Piece& b) const override;
};

}  // namespace dfsr::variants
