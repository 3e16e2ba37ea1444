// A researcher's own map in: one entry point that picks the reader by the file's extension.
#pragma once

#include <string>
#include <vector>

#include "dfsr/datasets/octomap_loader.hpp"
#include "dfsr/datasets/point_cloud_map.hpp"
#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

/// What LoadMap does with a map file.
struct MapLoadOptions {
  /// Voxel size of the grid (m); 0 = the file's own. Only OctoMap trees re-voxelise; a raw
  /// voxel file must be read at its own resolution (any other is refused).
  double resolution = 0.0;
  /// The robot radius the map will be dilated by (m); recorded by callers, not used here.
  double robot_radius = 0.2;
  /// What unobserved space becomes (OctoMap trees; a raw voxel file stores its own cells,
  /// whose kUnknown voxels this maps too).
  Cell unknown_as = Cell::kUnknown;
  /// Point clouds and meshes: the file's axis that points up (a camera-frame scan: -y).
  UpAxis up_axis = UpAxis::kZ;
  /// Refuse a grid of more voxels than this (OctoMap trees, point clouds and meshes; a raw
  /// voxel file holds its voxels, so its size bounds it): memory, not a silent exhaustion.
  std::size_t max_voxels = std::size_t{1} << 28;
};

/// A map format LoadMap reads: its file extensions (lower case, with the dot) and its name.
struct MapFormat {
  std::vector<std::string> extensions;
  std::string name;
};

/// What LoadMap did beyond the grid.
struct MapLoadInfo {
  /// World = grid frame + shift (m): point clouds and meshes are shifted into a local frame
  /// (PointCloudMapInfo::shift), and so is any map reaching beyond the kernel's range
  /// (kMaxKernelCoordinate, 5 km: a georeferenced tree or voxel file), by its origin; zero for
  /// the other maps, read in their own frame.
  Vec3 shift = Vec3::Zero();
  /// The file's frame to the world frame (before the shift): grid = rotation * file - shift.
  /// The up-axis rotation for point clouds and meshes; identity for the other formats.
  Mat3 rotation = Mat3::Identity();
};

/// Every format LoadMap reads, in the order of its error messages.
const std::vector<MapFormat>& MapFormats();

/// Reads the map at `path` by its extension (case-insensitive): .bt and .ot (OctoMap), .voxels
/// (the raw voxel format, docs/FORMATS.md), and the point clouds and meshes Open3D reads
/// (PointCloudMapExtensions: .pcd, .ply, .obj, .stl, ...; shifted into a local frame). Throws
/// dfsr::Error naming the file: an extension no reader takes (listing the supported ones), bad
/// options, or the reader's own error; a map without a single free voxel is refused too (nothing to
/// cover).
OccupancyGrid LoadMap(const std::string& path, const MapLoadOptions& options = {},
                      MapLoadInfo* info = nullptr);

}  // namespace dfsr::datasets
