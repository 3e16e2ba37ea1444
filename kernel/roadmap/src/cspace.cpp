#include "dfsr/roadmap/cspace.hpp"

#include <algorithm>
#include <cmath>

namespace dfsr {

const char* ToString(ObstaclePoints p) {
  return p == ObstaclePoints::kCorners ? "corners" : "centres";
}

ObstaclePoints ObstaclePointsFromString(const std::string& s) {
  if (s == "centres") return ObstaclePoints::kCentres;
  if (s == "corners") return ObstaclePoints::kCorners;
  throw Error("obstacle points '" + s + "': expected centres or corners");
}

CspaceMap CspaceMap::Build(const OccupancyGrid& map, double robot_radius) {
  CspaceMap c;
  c.robot_radius = robot_radius;
  c.grid = DilateForRobot(map, robot_radius);
  c.surface_list = SurfaceVoxels(c.grid);
  c.surface.assign(c.grid.size(), 0);
  for (std::uint32_t idx : c.surface_list) c.surface[idx] = 1;
  return c;
}

bool CspaceMap::VoxelRange(const Aabb& box, Index3& lo, Index3& hi) const {
  const Vec3 a = (box.lo - grid.origin()) / grid.resolution();
  const Vec3 b = (box.hi - grid.origin()) / grid.resolution();
  for (int ax = 0; ax < 3; ++ax) {
    // Voxel i covers [i, i+1) in index units; a closed box [a, b] meets cubes floor(a)..floor(b)
    // (the cube at floor(b) may only touch it: conservative).
    const double fa = std::floor(a[ax]);
    const double fb = std::floor(b[ax]);
    const int n = grid.dims()[ax];
    if (fb < 0 || fa > n - 1) return false;
    lo[ax] = static_cast<int>(std::max(0.0, fa));
    hi[ax] = static_cast<int>(std::min(static_cast<double>(n - 1), fb));
  }
  return true;
}

void CspaceMap::SurfaceVoxelsIn(const Aabb& box, std::vector<std::uint32_t>& out) const {
  out.clear();
  Index3 lo, hi;
  if (!VoxelRange(box, lo, hi)) return;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const std::size_t idx = grid.Index(i, j, k);
        if (surface[idx]) out.push_back(static_cast<std::uint32_t>(idx));
      }
}

void CspaceMap::ObstaclePointsIn(const Aabb& box, ObstaclePoints kind,
                                 std::vector<Vec3>& out) const {
  std::vector<std::uint32_t> cubes;
  SurfaceVoxelsIn(box, cubes);
  const double h = 0.5 * grid.resolution();
  out.clear();
  out.reserve(cubes.size() * (kind == ObstaclePoints::kCorners ? 8 : 1));
  for (std::uint32_t idx : cubes) {
    const Vec3 c = grid.VoxelCenter(idx);
    if (kind == ObstaclePoints::kCentres) {
      out.push_back(c);
      continue;
    }
    for (int k = 0; k < 8; ++k)
      out.emplace_back(c.x() + ((k & 1) ? h : -h), c.y() + ((k & 2) ? h : -h),
                       c.z() + ((k & 4) ? h : -h));
  }
}

}  // namespace dfsr
