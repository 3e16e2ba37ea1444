#include "dfsr/roadmap/safety.hpp"

namespace dfsr {
namespace {

// Volume of piece ∩ rows by clipping the piece's geometry (no LP: independent of the roadmap).
double IntersectionVolume(const Piece& piece, std::span<const Halfspace> rows) {
  PolytopeGeometry g = piece.geometry;
  int next = static_cast<int>(piece.poly.size());
  for (const Halfspace& h : rows) {
    g = Clip(g, h, next++);
    if (g.empty()) return 0.0;
  }
  return g.volume;
}

}  // namespace

bool InteriorsMeet(const Piece& piece, const Polytope& box, const SafetyOptions& options) {
  if (piece.empty()) return false;
  return IntersectionVolume(piece, box.rows()) > options.volume_tol;
}

std::size_t StaticViolations(const Piece& piece, const CspaceMap& map,
                             const SafetyOptions& options) {
  if (piece.empty()) return 0;
  std::size_t violations = 0;
  const Aabb bounds = map.grid.bounds().Padded(1e-9);
  if (!bounds.Contains(piece.geometry.aabb.lo) || !bounds.Contains(piece.geometry.aabb.hi))
    ++violations;
  Index3 lo, hi;
  if (!map.VoxelRange(piece.geometry.aabb, lo, hi)) return violations;
  const double h = 0.5 * map.grid.resolution();
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        if (!map.grid.IsBlocked(i, j, k)) continue;
        const Vec3 c = map.grid.VoxelCenter(i, j, k);
        // Exact separations first (a face of either solid), then the clipped volume.
        bool separated = false;
        for (const Halfspace& r : piece.poly.rows())
          if (r.n.dot(c) - h * r.n.lpNorm<1>() >= r.d) {
            separated = true;
            break;
          }
        if (separated) continue;
        const Polytope cube = Polytope::FromAabb(Aabb::Centered(c, Vec3::Constant(h)));
        if (IntersectionVolume(piece, cube.rows()) > options.volume_tol) ++violations;
      }
  return violations;
}

}  // namespace dfsr
