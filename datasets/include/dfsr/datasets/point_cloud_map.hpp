// Occupancy grids from point clouds (.pcd, .ply) and triangle meshes (.obj, .stl, .off, .ply
// with faces), read with Open3D and voxelised in a local frame.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

/// What a voxel that no point or triangle touched becomes. A point cloud observes only
/// surfaces, so the space between them is unobserved.
enum class Unobserved {
  /// Kept as Cell::kUnknown: blocked in c-space exactly like occupied (the paper's rule, and
  /// the safe one). A bare point cloud then has no free voxel and loading fails.
  kUnknown,
  /// Cell::kOccupied: the same for planning, without the distinction in the grid.
  kOccupied,
  /// Cell::kFree: everything not occupied is free (the usual "points are obstacles" reading
  /// of a complete scan). The roadmap is exactly safe against the grid, not against what the
  /// scanner never saw.
  kFree,
};

/// The axis of a file's frame that points up.
enum class UpAxis { kZ, kMinusZ, kY, kMinusY, kX, kMinusX };

/// "z", "-z", "y", "-y", "x" or "-x" (for command lines); throws dfsr::Error naming them.
UpAxis ParseUpAxis(const std::string& text);

/// The proper rotation taking the file's `up` axis to +z (a quarter or half turn about x or y).
Mat3 UpAxisRotation(UpAxis up);

/// How a file becomes a grid; every field has a default. Steps, in order: read, drop non-finite
/// points, rotate by `up_axis`, apply `transform`, crop, shift into the local frame,
/// voxelise, filter outliers (point clouds only), add ground and ceiling.
struct PointCloudMapOptions {
  /// Voxel edge (m). 0.1 m resolves a Kinect-class indoor scan without huge grids.
  double resolution = 0.1;
  /// The file's axis that points up (a proper rotation takes it to +z). Camera-frame clouds
  /// (y down, z forward) need kMinusY; most maps are kZ.
  UpAxis up_axis = UpAxis::kZ;
  /// Affine map [A t; 0 0 0 1] applied after the up-axis rotation (world = A p + t);
  /// identity by default, so a map already in its world frame needs nothing.
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  /// World box (after rotation and transform) to keep; points and triangle parts outside it
  /// are dropped and counted. Default: keep everything.
  std::optional<Aabb> crop;
  /// Outlier filter (RemoveIsolatedVoxels): an occupied voxel with fewer than this many
  /// occupied voxels among its 26 neighbours is dropped (sensor speckle, flying pixels); 0 turns
  /// it off. Unset: 1 for point clouds (isolated voxels go), 0 for meshes (a mesh's triangles
  /// are surfaces, not noise); set, it applies to both.
  std::optional<int> min_occupied_neighbours;
  /// What voxels touched by no data become (see Unobserved). Default kUnknown: safe, and it
  /// makes a surface-only cloud fail with "no free voxel" rather than invent free space.
  Unobserved unobserved = Unobserved::kUnknown;
  /// Free margin (m) around the data's bounding box, rounded up to whole voxels, so the
  /// robot can pass around the outermost obstacles. Filled per `unobserved` like any gap.
  double padding = 0.0;
  /// Mark the lowest / highest voxel layer of the grid occupied: a floor or roof the scan
  /// missed (Kinect scans rarely see their floor), so planning stays between them.
  bool add_ground = false;
  bool add_ceiling = false;
  /// Refuse grids larger than this many voxels (memory: one byte each) with a message that
  /// suggests a crop or a coarser resolution, instead of exhausting memory.
  std::size_t max_voxels = std::size_t{1} << 28;
};

/// What loading did, for reports and for the tests.
struct PointCloudMapInfo {
  /// Points in the file (point clouds) or vertices (meshes).
  std::size_t points_read = 0;
  /// Triangles in the file (0 for point clouds).
  std::size_t triangles_read = 0;
  /// Points (or triangles with a vertex) with a NaN or infinite coordinate: skipped.
  std::size_t non_finite_skipped = 0;
  /// Points outside the crop box (meshes: triangles entirely outside it).
  std::size_t cropped_out = 0;
  /// Occupied voxels removed by the outlier filter.
  std::size_t outliers_removed = 0;
  std::size_t voxels_occupied = 0;
  std::size_t voxels_free = 0;
  std::size_t voxels_unknown = 0;
  /// The grid is in a local frame: world = local + shift (m). shift is a multiple of the
  /// resolution (voxel faces stay on the world lattice), so a georeferenced map at (5e5, 4e6,
  /// 100) m gives the same grid as at the origin. Add it to roadmap coordinates for the world.
  Vec3 shift = Vec3::Zero();
  /// The grid's bounds in the local frame (the grid origin is the local origin).
  Aabb bounds;
  /// True if the file was read as a triangle mesh.
  bool is_mesh = false;
};

/// Loads a point cloud (.pcd: ascii, binary, binary_compressed, any FIELDS layout; .ply
/// without faces; .xyz, .pts) or a triangle mesh (.obj, .stl, .off, .ply with faces) into a
/// grid in the local frame (see PointCloudMapInfo::shift). Points occupy their voxel;
/// triangles occupy every voxel whose box they meet (TriangleOverlapsBox), not only their
/// vertices' voxels. The extension chooses the reader (case-insensitive).
/// Throws dfsr::Error naming the file and the problem: missing or unreadable file, unknown
/// extension, a file Open3D cannot parse (garbage, truncated), a PCD header that promises
/// more data than the file holds, no points, only non-finite points, nothing left after the
/// crop, a grid over `max_voxels`, no free voxel, or bad options.
OccupancyGrid LoadPointCloudMap(const std::string& path, const PointCloudMapOptions& options = {},
                                PointCloudMapInfo* info = nullptr);

/// Extensions LoadPointCloudMap reads, lower-case with the dot (".pcd", ".ply", ...), for a
/// dispatcher.
const std::vector<std::string>& PointCloudMapExtensions();

/// The grid of points already in memory (`source` names them in errors), with the same
/// preparation steps as LoadPointCloudMap.
OccupancyGrid PointCloudToGrid(std::span<const Vec3> points, const PointCloudMapOptions& options,
                               PointCloudMapInfo* info = nullptr,
                               const std::string& source = "point cloud");

/// A triangle mesh in memory: vertices and index triples.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// The grid of a mesh already in memory, as LoadPointCloudMap does for mesh files.
OccupancyGrid MeshToGrid(const TriangleMesh& mesh, const PointCloudMapOptions& options,
                         PointCloudMapInfo* info = nullptr, const std::string& source = "mesh");

}  // namespace dfsr::datasets
