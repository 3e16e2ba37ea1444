// A researcher's own map in: one entry point that picks the reader by the file's extension.
#pragma once

#include <optional>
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

  // Preparation, in the order it applies after reading. Boxes and heights are in the map's
  // upright frame: the file's coordinates turned by `up_axis`, before any local shift (what
  // MapLoadInfo::shift undoes), so a georeferenced map is cropped in its own coordinates.
  /// Keep only this box (m). Point clouds: the points inside it; meshes: the triangles' parts
  /// inside it; OctoMap trees: the known space inside it (before voxelising, so a crop also
  /// keeps a huge tree within max_voxels); raw voxels: the voxels that overlap it. Unset: the
  /// whole map. A box that is not finite, inverted or empty, or that holds none of the map, is
  /// refused (CheckCropBox).
  std::optional<Aabb> crop;
  /// The isolated-voxel outlier filter (RemoveIsolatedVoxels): occupied voxels with fewer than
  /// this many occupied voxels among their 26 neighbours are dropped; 0 is off, at most 26.
  /// Unset: the format's own default, 1 for point clouds (isolated points are sensor speckle)
  /// and 0 for meshes, OctoMap trees (the tree's sensor model has filtered them) and raw voxels
  /// (taken as written).
  std::optional<int> min_occupied_neighbours;
  /// A solid floor (AddGroundSlab): every voxel layer below this height (m) becomes occupied,
  /// at least one, e.g. the floor a Kinect scan never saw, so that ground obstacles stand on it
  /// and the roadmap stays above it. Unset: none. Must lie within the map's height range.
  std::optional<double> ground_z;
  /// A solid ceiling (AddCeilingSlab): every voxel layer above this height (m), at least one.
  /// Unset: none. Must lie within the map's height range, above ground_z.
  std::optional<double> ceiling_z;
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

  // What the preparation did (MapLoadOptions), for the commands' reports.
  /// Point clouds: points in the file; meshes: vertices; 0 for the other formats.
  std::size_t points_read = 0;
  /// Point clouds: points (meshes: triangles) with a NaN or infinite coordinate, skipped.
  std::size_t non_finite_skipped = 0;
  /// What the crop removed: points of a point cloud, triangles of a mesh (wholly outside),
  /// grid voxels of an OctoMap tree or a raw voxel file.
  std::size_t cropped = 0;
  /// "points", "triangles" or "voxels": the unit of `cropped`.
  std::string cropped_unit = "voxels";
  /// The outlier filter's threshold as applied (the format's default if unset) and the
  /// occupied voxels it dropped.
  int min_occupied_neighbours = 0;
  std::size_t outliers_removed = 0;
  /// Voxels the ground and ceiling slabs made occupied (that were not before).
  std::size_t ground_voxels = 0;
  std::size_t ceiling_voxels = 0;
};

/// Throws dfsr::Error "map 'PATH': ..." naming a bad option: a negative or non-finite
/// resolution, a bad crop box (CheckCropBox), a filter threshold outside [0, 26], a non-finite
/// ground or ceiling height, or a ground at or above the ceiling.
void CheckMapLoadOptions(const MapLoadOptions& options, const std::string& path);

/// One line of what the preparation did, for the commands' reports, e.g. "crop kept (0, 0, 0) to
/// (4, 3, 2.5) m, 1200 voxels cut; outlier filter (< 1 of 26 neighbours): 35 voxels dropped;
/// ground below 0.1 m: 4800 voxels". Empty if nothing was asked and nothing was dropped.
std::string DescribePreparation(const MapLoadOptions& options, const MapLoadInfo& info);

/// Every format LoadMap reads, in the order of its error messages.
const std::vector<MapFormat>& MapFormats();

/// Reads the map at `path` by its extension (case-insensitive): .bt and .ot (OctoMap), .voxels
/// (the raw voxel format, docs/FORMATS.md), and the point clouds and meshes Open3D reads
/// (PointCloudMapExtensions: .pcd, .ply, .obj, .stl, ...; shifted into a local frame), then
/// prepares it as `options` asks (crop, outlier filter, ground, ceiling). Throws dfsr::Error
/// naming the file: an extension no reader takes (listing the supported ones), bad options
/// (CheckMapLoadOptions), or the reader's or a preparation step's own error; a map without a
/// single free voxel is refused too (nothing to cover).
OccupancyGrid LoadMap(const std::string& path, const MapLoadOptions& options = {},
                      MapLoadInfo* info = nullptr);

}  // namespace dfsr::datasets
