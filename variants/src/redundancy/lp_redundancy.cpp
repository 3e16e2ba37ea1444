#include "dfsr/variants/lp_redundancy.hpp"

#include <algorithm>

namespace dfsr::variants {

namespace {

// Bit-identical rows: pieces of one parent copy the parent's rows, so such a row of b holds on
// a exactly and needs no LP.
bool HasRow(const Polytope& p, const Halfspace& h) {
  return std::ranges::any_of(p.rows(),
                             [&](const Halfspace& r) { return r.n == h.n && r.d == h.d; });
}

}  // namespace

bool LpRedundancy::DoContains(const Piece& a, const Piece& b) const {
  for (const Halfspace& h : b.poly.rows()) {
    if (HasRow(a.poly, h)) continue;
    const LpResult r = MaximizeOver(a.poly, h.n, rng_, ws_);
    // A failed solve (a numerically empty or unbounded) never claims containment.
    if (r.status != LpStatus::kOptimal || r.value > h.d + tolerance()) return false;
  }
  return true;
}

}  // namespace dfsr::variants
