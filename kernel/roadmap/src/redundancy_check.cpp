#include "dfsr/roadmap/redundancy_check.hpp"

#include <algorithm>
#include <cmath>

namespace dfsr {

namespace {

// The AABBs are of computed vertices: at least this pad keeps their rounding from failing the
// pre-test of a piece that a check with tolerance 0 (exact arithmetic on the rows) accepts.
constexpr double kVertexRounding = 1e-9;

}  // namespace

RedundancyCheck::RedundancyCheck(double tolerance) : tolerance_(tolerance) {
  if (!(std::isfinite(tolerance) && tolerance >= 0.0))
    throw Error("RedundancyCheck: tolerance must be finite and >= 0");
}

bool RedundancyCheck::Contains(const Piece& a, const Piece& b) const {
  if (a.empty() || b.empty()) return false;
  // a within `tolerance` of b implies aabb(a) ⊆ aabb(b) padded by it: a free pre-test that
  // rejects no pair the check itself would accept at that distance.
  const Aabb box = b.geometry.aabb.Padded(std::max(tolerance_, kVertexRounding));
  if (!box.Contains(a.geometry.aabb.lo) || !box.Contains(a.geometry.aabb.hi)) return false;
  return DoContains(a, b);
}

}  // namespace dfsr
