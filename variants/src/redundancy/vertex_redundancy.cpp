#include "dfsr/variants/vertex_redundancy.hpp"

namespace dfsr::variants {

bool VertexRedundancy::DoContains(const Piece& a, const Piece& b) const {
  // The verdict is the conjunction of SignedDistance(v) <= tol over every vertex v of a and
  // row of b: any order gives it, bit for bit. b's last row first, over every vertex: in a
  // decomposition b's rows are its parent's then its own cut (Piece's compaction appends the
  // cut), and a sibling's vertices satisfy the parent's rows, so the cut is the row that
  // rejects; the other rows only for the pairs that pass it.
  const std::span<const Halfspace> rows = b.poly.rows();
  if (rows.empty()) return true;
  const double tol = tolerance();
  const Halfspace& last = rows.back();
  for (const Vec3& v : a.geometry.vertices)
    if (last.SignedDistance(v) > tol) return false;
  const std::span<const Halfspace> others = rows.first(rows.size() - 1);
  for (const Vec3& v : a.geometry.vertices)
    for (const Halfspace& h : others)
      if (h.SignedDistance(v) > tol) return false;
  return true;
}

}  // namespace dfsr::variants
