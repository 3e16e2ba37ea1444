// Shared machinery of the point-obstacle generators (rils, firi): one gathering of the surface
// cubes and obstacle points per local box, and the nearest-first greedy plane selection of
// DecompUtil and FIRI over flat arrays (no sort: each step takes the nearest survivor, found in
// the same pass that drops the points the last plane cut off). Internal to variants/src/seed.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "dfsr/roadmap/cspace.hpp"
#include "dfsr/roadmap/seed_generator.hpp"

namespace dfsr::variants::detail {

/// The obstacles of one local box, gathered once for the inflation and the repair.
struct ObstacleSet {
  std::vector<std::uint32_t> cubes;  ///< Surface voxels whose cubes meet the box, ascending.
  std::vector<Vec3> points;          ///< Their centres, or 8 corners each (cube order).
};

/// Same content as CspaceMap::SurfaceVoxelsIn + ObstaclePointsIn, in one scan over x-rows.
void GatherObstacles(const CspaceMap& map, const Aabb& box, ObstaclePoints kind, ObstacleSet& out);

/// Nearest-first greedy selection. Candidates are points (ids 0..n-1, each with a key and the
/// coordinates the discard test uses) and `fixed` candidates (ids n.., never discarded: FIRI's
/// box rows). Next() yields the survivor with the smallest (key, id); Discard(h) drops every
/// point with h.SignedDistance >= -tol. The sequence is that of sorting by (key, id) and
/// skipping dropped points, so results do not depend on how the arrays are reordered.
class NearestFirst {
 public:
  /// Loads the points; buffers are kept between calls (one object per thread).
  void Reset(std::span<const Vec3> coords, std::span<const double> keys,
             std::span<const std::uint8_t> usable = {});
  void AddFixed(double key, std::uint32_t id);
  /// The next candidate; false when none is left. A point returned is removed.
  bool Next(std::uint32_t& id);
  void Discard(const Halfspace& h, double tol);

 private:
  void FindMin();
  std::vector<double> x_, y_, z_, key_;
  std::vector<std::uint32_t> id_;
  std::size_t n_ = 0;
  std::size_t min_pos_ = 0;  ///< Position of the smallest point survivor (n_ if none).
  bool dirty_ = false;       ///< min_pos_ is stale (a point was taken since the last pass).
  std::vector<double> fixed_key_;
  std::vector<std::uint32_t> fixed_id_;
};

/// The tangent-plane step shared by both forms of rils (DecompUtil's hyperplane step) in the
/// frame u = C⁻¹(x - d) of an ellipsoid: nearest point first in |u|; the plane through it
/// tangent to the scaled ellipsoid (normal C⁻ᵀu); drops points on or beyond. Every plane keeps
/// `keep` (its offset is raised to the shape if round-off or a point inside the ellipsoid would
/// cut it). Appends the planes to `poly`.
void TangentPlanes(const Mat3& cinv, const Vec3& centre, std::span<const Vec3> points,
                   const SeedShape& keep, NearestFirst& nf, std::vector<double>& keys,
                   Polytope& poly);

/// DecompUtil's segment ellipsoid: the sphere with the segment as diameter, oriented along it;
/// its two short axes shrunk (rolling about the segment) until no point is strictly inside,
/// then the third axis regrown and shrunk the same way. Returns C⁻¹ and sets `c` = C.
Mat3 SegmentEllipsoid(const Vec3& a, const Vec3& b, std::span<const Vec3> points, Mat3& c);

}  // namespace dfsr::variants::detail
