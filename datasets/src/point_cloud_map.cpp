// Point clouds and meshes to occupancy grids: frame, crop, local shift, voxelisation, filters.
#include "dfsr/datasets/point_cloud_map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "dfsr/datasets/map_preparation.hpp"
#include "dfsr/datasets/triangle_box_overlap.hpp"
#include "open3d_reader.hpp"
#include "pcd_header.hpp"

namespace dfsr::datasets {
namespace {

using Index3L = Eigen::Matrix<long long, 3, 1>;

[[noreturn]] void Fail(const std::string& source, const std::string& problem) {
  throw Error("LoadPointCloudMap: '" + source + "': " + problem);
}

/// File coordinates to world coordinates: the up-axis rotation, then `transform`.
struct WorldFrame {
  Eigen::Matrix3d linear;
  Vec3 offset;
  Vec3 operator()(const Vec3& p) const { return linear * p + offset; }
};

WorldFrame CheckOptions(const PointCloudMapOptions& o, const std::string& source) {
  if (!std::isfinite(o.resolution) || o.resolution <= 0.0) {
    Fail(source, "resolution must be a positive number of metres");
  }
  if (!std::isfinite(o.padding) || o.padding < 0.0) Fail(source, "padding must be >= 0");
  if (o.min_occupied_neighbours &&
      (*o.min_occupied_neighbours < 0 || *o.min_occupied_neighbours > 26)) {
    Fail(source, "min_occupied_neighbours must be in [0, 26], got " +
                     std::to_string(*o.min_occupied_neighbours));
  }
  if (!o.transform.allFinite() || o.transform.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    Fail(source, "transform must be finite with last row (0, 0, 0, 1)");
  }
  if (o.crop) CheckCropBox(*o.crop, "LoadPointCloudMap: '" + source + "'");
  const Eigen::Matrix3d up = UpAxisRotation(o.up_axis);
  return {o.transform.topLeftCorner<3, 3>() * up, o.transform.topRightCorner<3, 1>()};
}

/// The grid's place on the world lattice (voxel faces at multiples of the resolution): voxel
/// (0,0,0) is lattice cell `lo`; the local frame's origin is its low corner.
struct LocalFrame {
  Index3L lo;
  Index3 dims;
  double res;
  Vec3 shift() const { return lo.cast<double>() * res; }
  Vec3 ToLocal(const Vec3& world) const { return world - shift(); }
};

LocalFrame MakeLocalFrame(const Aabb& data, const PointCloudMapOptions& o,
                          const std::string& source) {
  const double res = o.resolution;
  // In voxels, as the coordinates below: 1e300 m of padding is no integer (found by fuzzing).
  const double pad_voxels = std::ceil(o.padding / res - 1e-9);
  if (!(pad_voxels < 1e15)) Fail(source, "padding too large for the resolution");
  const auto pad = static_cast<long long>(pad_voxels);
  LocalFrame f{Index3L::Zero(), Index3::Zero(), res};
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double lo = std::floor(data.lo[a] / res);
    const double hi = std::floor(data.hi[a] / res);
    if (!(std::abs(lo) < 1e15 && std::abs(hi) < 1e15)) {
      Fail(source, "coordinates too large for the resolution");
    }
    f.lo[a] = static_cast<long long>(lo) - pad;
    const long long n = static_cast<long long>(hi) + pad - f.lo[a] + 1;
    voxels *= static_cast<double>(n);
    if (n > std::numeric_limits<int>::max() || voxels > static_cast<double>(o.max_voxels)) {
      const Vec3 size = data.Size();
      Fail(source, "the grid would have more than max_voxels (" + std::to_string(o.max_voxels) +
                       ") voxels: the data spans " + std::to_string(size.x()) + " x " +
                       std::to_string(size.y()) + " x " + std::to_string(size.z()) +
                       " m; crop it or use a coarser resolution");
    }
    f.dims[a] = static_cast<int>(n);
  }
  return f;
}

/// The voxel of a local point, clamped into the grid (a point on the data's upper face can
/// round to one past the last voxel).
Index3 VoxelOfLocal(const LocalFrame& f, const Vec3& local) {
  Index3 v;
  for (int a = 0; a < 3; ++a) {
    const double i = std::floor(local[a] / f.res);
    v[a] = static_cast<int>(std::clamp(i, 0.0, static_cast<double>(f.dims[a] - 1)));
  }
  return v;
}

/// The grid from its occupied voxels: unobserved fill, the outlier filter (`min_neighbours`),
/// ground and ceiling, counts, and the "no free voxel" check.
OccupancyGrid Finish(const LocalFrame& f, const std::vector<std::uint8_t>& occupied,
                     int min_neighbours, const PointCloudMapOptions& o, PointCloudMapInfo& info,
                     const std::string& source) {
  const Cell fill = o.unobserved == Unobserved::kFree       ? Cell::kFree
                    : o.unobserved == Unobserved::kOccupied ? Cell::kOccupied
                                                            : Cell::kUnknown;
  OccupancyGrid grid(f.dims, Vec3::Zero(), f.res, fill);
  for (std::size_t idx = 0; idx < occupied.size(); ++idx) {
    if (occupied[idx]) grid.set(idx, Cell::kOccupied);
  }
  info.outliers_removed = RemoveIsolatedVoxels(grid, min_neighbours, fill);
  const Aabb b = grid.bounds();
  if (o.add_ground) AddGroundSlab(grid, b.lo.z(), source);
  if (o.add_ceiling) AddCeilingSlab(grid, b.hi.z(), source);
  info.voxels_occupied = grid.Count(Cell::kOccupied);
  info.voxels_free = grid.Count(Cell::kFree);
  info.voxels_unknown = grid.Count(Cell::kUnknown);
  info.shift = f.shift();
  info.bounds = grid.bounds();
  if (info.voxels_free == 0) {
    Fail(source, "the grid has no free voxel (" + std::to_string(info.voxels_occupied) +
                     " occupied, " + std::to_string(info.voxels_unknown) +
                     " unknown); a scan observes only surfaces: set unobserved to kFree to "
                     "treat unobserved space as free");
  }
  return grid;
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// Does the PLY file declare faces? (Its header is text up to "end_header".)
bool PlyHasFaces(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open the file");
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) {
    Fail(path, "not a PLY file (first line is not 'ply')");
  }
  while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
    std::istringstream s(line);
    std::string element;
    std::string name;
    long long n = 0;
    if (s >> element >> name >> n && element == "element" && name == "face" && n > 0) return true;
  }
  return false;
}

}  // namespace

Eigen::Matrix3d UpAxisRotation(UpAxis up) {
  Eigen::Matrix3d r;
  switch (up) {
    case UpAxis::kZ:
      r.setIdentity();
      break;
    case UpAxis::kMinusZ:
      r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
      break;
    case UpAxis::kY:
      r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
      break;
    case UpAxis::kMinusY:
      r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
      break;
    case UpAxis::kX:
      r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
      break;
    case UpAxis::kMinusX:
      r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
      break;
  }
  return r;
}

UpAxis ParseUpAxis(const std::string& text) {
  static const std::pair<const char*, UpAxis> kNames[] = {
      {"z", UpAxis::kZ},       {"-z", UpAxis::kMinusZ}, {"y", UpAxis::kY},
      {"-y", UpAxis::kMinusY}, {"x", UpAxis::kX},       {"-x", UpAxis::kMinusX}};
  for (const auto& [name, axis] : kNames) {
    if (text == name) return axis;
  }
  throw Error("up axis '" + text + "' is none of z, -z, y, -y, x, -x");
}

const std::vector<std::string>& PointCloudMapExtensions() {
  static const std::vector<std::string> kExtensions = {".pcd", ".ply", ".xyz", ".pts",
                                                       ".obj", ".stl", ".off"};
  return kExtensions;
}

OccupancyGrid PointCloudToGrid(std::span<const Vec3> points, const PointCloudMapOptions& options,
                               PointCloudMapInfo* info_out, const std::string& source) {
  const WorldFrame to_world = CheckOptions(options, source);
  PointCloudMapInfo info;
  info.points_read = points.size();
  if (points.empty()) Fail(source, "the point cloud is empty (0 points)");
  std::vector<Vec3> kept;
  kept.reserve(points.size());
  Aabb data;
  for (const Vec3& p : points) {
    if (!p.allFinite()) {
      ++info.non_finite_skipped;
      continue;
    }
    const Vec3 w = to_world(p);
    if (options.crop && !options.crop->Contains(w)) {
      ++info.cropped_out;
      continue;
    }
    data.Extend(w);
    kept.push_back(w);
  }
  if (info.non_finite_skipped == points.size()) {
    Fail(source, "all " + std::to_string(points.size()) + " points are non-finite (NaN or inf)");
  }
  if (kept.empty()) {
    Fail(source, "all " + std::to_string(points.size() - info.non_finite_skipped) +
                     " finite points lie outside the crop box");
  }
  const LocalFrame frame = MakeLocalFrame(data, options, source);
  const OccupancyGrid shape(frame.dims, Vec3::Zero(), frame.res);
  std::vector<std::uint8_t> occupied(shape.size(), 0);
  for (const Vec3& w : kept) {
    const Index3 v = VoxelOfLocal(frame, frame.ToLocal(w));
    occupied[shape.Index(v.x(), v.y(), v.z())] = 1;
  }
  OccupancyGrid grid =
      Finish(frame, occupied, options.min_occupied_neighbours.value_or(1), options, info, source);
  if (info_out) *info_out = info;
  return grid;
}

OccupancyGrid MeshToGrid(const TriangleMesh& mesh, const PointCloudMapOptions& options,
                         PointCloudMapInfo* info_out, const std::string& source) {
  const WorldFrame to_world = CheckOptions(options, source);
  PointCloudMapInfo info;
  info.is_mesh = true;
  info.points_read = mesh.vertices.size();
  info.triangles_read = mesh.triangles.size();
  if (mesh.triangles.empty()) Fail(source, "the mesh has no triangles");
  std::vector<Vec3> world(mesh.vertices.size());
  std::transform(mesh.vertices.begin(), mesh.vertices.end(), world.begin(), to_world);
  std::vector<std::array<Vec3, 3>> kept;
  Aabb data;
  for (const auto& t : mesh.triangles) {
    std::array<Vec3, 3> tri;
    bool finite = true;
    for (int c = 0; c < 3; ++c) {
      if (t[c] < 0 || static_cast<std::size_t>(t[c]) >= world.size()) {
        Fail(source, "a triangle refers to vertex " + std::to_string(t[c]) + " of " +
                         std::to_string(world.size()));
      }
      tri[c] = world[t[c]];
      finite = finite && tri[c].allFinite();
    }
    if (!finite) {
      ++info.non_finite_skipped;
      continue;
    }
    Aabb box;
    for (const Vec3& v : tri) box.Extend(v);
    if (options.crop) {
      if (!TriangleOverlapsBox(tri[0], tri[1], tri[2], *options.crop)) {
        ++info.cropped_out;
        continue;
      }
      box.lo = box.lo.cwiseMax(options.crop->lo);
      box.hi = box.hi.cwiseMin(options.crop->hi);
    }
    data.Extend(box);
    kept.push_back(tri);
  }
  if (info.non_finite_skipped == mesh.triangles.size()) {
    Fail(source, "every triangle has a non-finite vertex (NaN or inf)");
  }
  if (kept.empty()) Fail(source, "every triangle lies outside the crop box");
  const LocalFrame frame = MakeLocalFrame(data, options, source);
  const OccupancyGrid shape(frame.dims, Vec3::Zero(), frame.res);
  std::vector<std::uint8_t> occupied(shape.size(), 0);
  for (const auto& tri : kept) {
    const std::array<Vec3, 3> local = {frame.ToLocal(tri[0]), frame.ToLocal(tri[1]),
                                       frame.ToLocal(tri[2])};
    Aabb box;
    for (const Vec3& v : local) box.Extend(v);
    const Index3 lo = VoxelOfLocal(frame, box.lo);
    const Index3 hi = VoxelOfLocal(frame, box.hi);
    for (int k = lo.z(); k <= hi.z(); ++k) {
      for (int j = lo.y(); j <= hi.y(); ++j) {
        for (int i = lo.x(); i <= hi.x(); ++i) {
          const std::size_t idx = shape.Index(i, j, k);
          if (occupied[idx]) continue;
          Aabb voxel = shape.VoxelBox(i, j, k);
          if (options.crop) {  // only the part of the triangle inside the crop box counts
            voxel.lo = voxel.lo.cwiseMax(options.crop->lo - frame.shift());
            voxel.hi = voxel.hi.cwiseMin(options.crop->hi - frame.shift());
            if (voxel.IsEmpty()) continue;
          }
          if (TriangleOverlapsBox(local[0], local[1], local[2], voxel)) occupied[idx] = 1;
        }
      }
    }
  }
  OccupancyGrid grid =
      Finish(frame, occupied, options.min_occupied_neighbours.value_or(0), options, info, source);
  if (info_out) *info_out = info;
  return grid;
}

OccupancyGrid LoadPointCloudMap(const std::string& path, const PointCloudMapOptions& options,
                                PointCloudMapInfo* info) {
  const std::string ext = LowerExtension(path);
  const auto& known = PointCloudMapExtensions();
  if (std::find(known.begin(), known.end(), ext) == known.end()) {
    std::string list;
    for (const auto& e : known) list += (list.empty() ? "" : ", ") + e;
    Fail(path, "unknown extension '" + ext + "' (point clouds and meshes: " + list + ")");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) Fail(path, "no such file");
  if (std::filesystem::file_size(path, ec) == 0) Fail(path, "the file is empty");
  CheckOptions(options, path);
  const bool mesh =
      ext == ".obj" || ext == ".stl" || ext == ".off" || (ext == ".ply" && PlyHasFaces(path));
  if (mesh) return MeshToGrid(detail::ReadMeshWithOpen3D(path), options, info, path);
  if (ext == ".pcd") {
    const long long declared = detail::CheckPcdHeader(path);
    if (declared == 0) Fail(path, "the point cloud is empty (POINTS 0)");
  }
  const std::vector<Vec3> points = detail::ReadPointsWithOpen3D(path);
  return PointCloudToGrid(points, options, info, path);
}

}  // namespace dfsr::datasets
