// Random pillars and boxes for the paper-scale "cluster_paper" scenario.
#include "dfsr/datasets/random_field_map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "dfsr/datasets/map_dims.hpp"
#include "dfsr/geometry/rng.hpp"

namespace dfsr::datasets {
namespace {

void Check(bool ok, const std::string& what) {
  if (!ok) throw Error("random field map: " + what);
}

void CheckRange(double lo, double hi, const std::string& what) {
  Check(std::isfinite(lo) && std::isfinite(hi) && lo > 0.0 && lo <= hi,
        what + " side range must be finite with 0 < min <= max, got [" + std::to_string(lo) + ", " +
            std::to_string(hi) + "]");
}

}  // namespace

OccupancyGrid MakeRandomFieldMap(const RandomFieldMapOptions& o, std::uint64_t seed) {
  Check(o.pillars >= 0 && o.boxes >= 0, "pillar and box counts must be >= 0");
  CheckRange(o.pillar_diameter_min, o.pillar_diameter_max, "pillar diameter");
  CheckRange(o.box_side_min, o.box_side_max, "box side");
  OccupancyGrid grid(DimsForSize(o.size, o.resolution, "random field map"), Vec3::Zero(),
                     o.resolution);
  const Index3 d = grid.dims();
  const Vec3 extent = d.cast<double>() * o.resolution;
  Rng rng(seed);
  // Sets every voxel of the AABB [lo, hi] whose centre `inside` accepts, and the centre's own.
  auto fill = [&](const Vec3& centre, const Vec3& lo, const Vec3& hi, auto inside) {
    const Index3 a = grid.VoxelOf(lo.cwiseMax(Vec3::Zero())).cwiseMax(Index3::Zero());
    const Index3 b = grid.VoxelOf(hi.cwiseMin(extent)).cwiseMin(d - Index3::Ones());
    for (int k = a.z(); k <= b.z(); ++k) {
      for (int j = a.y(); j <= b.y(); ++j) {
        for (int i = a.x(); i <= b.x(); ++i)
          if (inside(grid.VoxelCenter(i, j, k) - centre)) grid.set(i, j, k, Cell::kOccupied);
      }
    }
    const Index3 c = grid.VoxelOf(centre).cwiseMax(Index3::Zero()).cwiseMin(d - Index3::Ones());
    grid.set(c.x(), c.y(), c.z(), Cell::kOccupied);
  };
  auto uniform_centre = [&] {
    return Vec3(rng.Uniform(0.0, extent.x()), rng.Uniform(0.0, extent.y()),
                rng.Uniform(0.0, extent.z()));
  };
  for (int p = 0; p < o.pillars; ++p) {
    const double r = 0.5 * rng.Uniform(o.pillar_diameter_min, o.pillar_diameter_max);
    Vec3 c = uniform_centre();
    c.z() = 0.5 * extent.z();
    const Vec3 half(r, r, 0.5 * extent.z());
    fill(c, c - half, c + half,
         [r](const Vec3& v) { return v.x() * v.x() + v.y() * v.y() <= r * r; });
  }
  for (int b = 0; b < o.boxes; ++b) {
    Vec3 half;
    for (int a = 0; a < 3; ++a) half[a] = 0.5 * rng.Uniform(o.box_side_min, o.box_side_max);
    const double yaw = rng.Uniform(0.0, std::numbers::pi);
    const Vec3 c = uniform_centre();
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    const double reach = std::hypot(half.x(), half.y());  // Of the footprint, any yaw.
    const Vec3 aabb(reach, reach, half.z());
    fill(c, c - aabb, c + aabb, [&](const Vec3& v) {
      const double u = cs * v.x() + sn * v.y();  // The box's own axes.
      const double w = -sn * v.x() + cs * v.y();
      return std::abs(u) <= half.x() && std::abs(w) <= half.y() && std::abs(v.z()) <= half.z();
    });
  }
  return grid;
}

}  // namespace dfsr::datasets
