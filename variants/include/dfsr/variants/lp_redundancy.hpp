// Redundancy check "lp": a ⊆ b iff max n·x over a is at most d + tol for every row n·x <= d of
// b. One support-function LP per row, no vertex enumeration: the check needs only a's rows.
#pragma once

#include "dfsr/geometry/lp.hpp"
#include "dfsr/roadmap/redundancy_check.hpp"

namespace dfsr::variants {

/// Not thread safe: the LP's Rng and workspace are mutable members, so one object must be used
/// from one thread at a time (the roadmap owns one check and calls it from its own thread).
class LpRedundancy final : public RedundancyCheck {
 public:
  /// tol (m): a's support along a row of b may exceed that row's offset by this. The LP itself
  /// is solved within LpOptions::feasibility_tol (1e-9 m), so answers within about that of the
  /// boundary may differ from "vertex".
  explicit LpRedundancy(double tol = 1e-9) : RedundancyCheck(tol) {}

 protected:
  bool DoContains(const Piece& a, const Piece& b) const override;

 private:
  mutable Rng rng_;
  mutable LpWorkspace ws_;
};

}  // namespace dfsr::variants
