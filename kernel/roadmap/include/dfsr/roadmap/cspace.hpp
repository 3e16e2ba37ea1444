// The configuration-space map that polyhedronization and the safety oracle work on.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr {

/// How seed generators that work on obstacle points see a surface voxel.
enum class ObstaclePoints {
  kCentres,  ///< Its centre: one point per voxel (fewer points, more exact repair).
  kCorners,  ///< Its 8 corners.
};

/// "centres" / "corners" (the spelling of the generators' `points` parameter).
const char* ToString(ObstaclePoints p);
ObstaclePoints ObstaclePointsFromString(const std::string& s);

/// The occupancy grid dilated by the robot radius, with its surface voxels marked. Only
/// surface voxels need separating from a polytope that contains a free point (DESIGN.md §4).
struct CspaceMap {
  OccupancyGrid grid;                 ///< kFree / kOccupied after dilation.
  std::vector<std::uint8_t> surface;  ///< 1 for surface voxels, per grid index.
  std::vector<std::uint32_t> surface_list;
  double robot_radius = 0.0;

  /// Dilates `map` by `robot_radius` and marks the surface. Throws on bad radius.
  static CspaceMap Build(const OccupancyGrid& map, double robot_radius);

  /// Surface voxels whose cube meets the closed box, ascending index.
  void SurfaceVoxelsIn(const Aabb& box, std::vector<std::uint32_t>& out) const;
  /// Obstacle points of the surface voxels whose cubes meet the box (replaces `out`).
  void ObstaclePointsIn(const Aabb& box, ObstaclePoints kind, std::vector<Vec3>& out) const;
  /// Index range of voxels whose cubes meet the box, clamped to the grid: [lo, hi] inclusive;
  /// returns false if the box misses the grid.
  bool VoxelRange(const Aabb& box, Index3& lo, Index3& hi) const;
};

}  // namespace dfsr
