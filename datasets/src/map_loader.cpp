// LoadMap: the extension table. A new format is one row of kReaders.
#include "dfsr/datasets/map_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

#include "dfsr/datasets/map_preparation.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "dfsr/geometry/kernel_range.hpp"

namespace dfsr::datasets {
namespace {

using Reader =
    std::function<OccupancyGrid(const std::string&, const MapLoadOptions&, MapLoadInfo&)>;

struct MapReader {
  MapFormat format;
  Reader read;
};

/// The isolated-voxel filter on a voxelised grid (default off for grids: they hold no sensor
/// noise of their own), its setting and count recorded in `info`.
void FilterIsolatedVoxels(OccupancyGrid& grid, const MapLoadOptions& options, MapLoadInfo& info) {
  info.min_occupied_neighbours = options.min_occupied_neighbours.value_or(0);
  info.outliers_removed =
      RemoveIsolatedVoxels(grid, info.min_occupied_neighbours, options.unknown_as);
}

/// OctoMap trees: cropped before voxelising; the filter (default off) on the grid.
OccupancyGrid ReadOctomap(const std::string& path, const MapLoadOptions& options,
                          MapLoadInfo& info) {
  LoadOptions o;
  o.resolution = options.resolution;
  o.unknown_as = options.unknown_as;
  o.max_voxels = options.max_voxels;
  o.crop = options.crop;
  OccupancyGrid grid = LoadOctomap(path, o, &info.cropped);
  FilterIsolatedVoxels(grid, options, info);
  return grid;
}

/// Raw voxels: cropped and filtered (default off) on the grid as stored.
OccupancyGrid ReadVoxels(const std::string& path, const MapLoadOptions& options,
                         MapLoadInfo& info) {
  OccupancyGrid grid = ReadVoxelFile(path);
  if (options.resolution > 0.0 && options.resolution != grid.resolution()) {
    throw Error("voxel file '" + path + "': stored at " + std::to_string(grid.resolution()) +
                " m; a raw voxel map is read at its own resolution (drop --res)");
  }
  if (options.unknown_as != Cell::kUnknown) {
    for (std::size_t i = 0; i < grid.size(); ++i)
      if (grid.at(i) == Cell::kUnknown) grid.set(i, options.unknown_as);
  }
  if (options.crop) grid = CropGrid(grid, *options.crop, "map '" + path + "'", &info.cropped);
  FilterIsolatedVoxels(grid, options, info);
  return grid;
}

/// Point clouds and meshes (Open3D), cropped by point (or triangle) and filtered before and as
/// they are voxelised; a resolution of 0 keeps the loader's default (0.1 m): a cloud has no
/// resolution of its own.
OccupancyGrid ReadPointCloud(const std::string& path, const MapLoadOptions& options,
                             MapLoadInfo& info) {
  PointCloudMapOptions o;
  if (options.resolution > 0.0) o.resolution = options.resolution;
  o.up_axis = options.up_axis;
  o.max_voxels = options.max_voxels;
  o.crop = options.crop;
  o.min_occupied_neighbours = options.min_occupied_neighbours;
  o.unobserved = options.unknown_as == Cell::kFree       ? Unobserved::kFree
                 : options.unknown_as == Cell::kOccupied ? Unobserved::kOccupied
                                                         : Unobserved::kUnknown;
  PointCloudMapInfo cloud;
  OccupancyGrid grid = LoadPointCloudMap(path, o, &cloud);
  info.shift = cloud.shift;
  info.rotation = UpAxisRotation(o.up_axis);  // o.transform is the identity here.
  info.points_read = cloud.points_read;
  info.non_finite_skipped = cloud.non_finite_skipped;
  info.cropped = cloud.cropped_out;
  info.cropped_unit = cloud.is_mesh ? "triangles" : "points";
  info.min_occupied_neighbours = options.min_occupied_neighbours.value_or(cloud.is_mesh ? 0 : 1);
  info.outliers_removed = cloud.outliers_removed;
  return grid;
}

const std::vector<MapReader>& Readers() {
  static const std::vector<MapReader> readers = {
      {{{".bt"}, "OctoMap binary tree"}, ReadOctomap},
      {{{".ot"}, "OctoMap full-data tree"}, ReadOctomap},
      {{{".voxels"}, "dfsr raw voxels"}, ReadVoxels},
      {{PointCloudMapExtensions(), "point cloud or mesh (Open3D)"}, ReadPointCloud},
  };
  return readers;
}

std::string SupportedList() {
  std::string s;
  for (const MapReader& r : Readers()) {
    for (const std::string& e : r.format.extensions) s += (s.empty() ? "" : ", ") + e;
    s += " (" + r.format.name + ")";
  }
  return s;
}

/// The same cells with the origin at zero: what a map beyond the kernel's range
/// (kMaxKernelCoordinate) is built in. The voxel lattice is unchanged, only translated.
OccupancyGrid AtLocalOrigin(const OccupancyGrid& grid) {
  OccupancyGrid local(grid.dims(), Vec3::Zero(), grid.resolution());
  for (std::size_t i = 0; i < grid.size(); ++i) local.set(i, grid.at(i));
  return local;
}

/// A slab height in the upright frame as a height in the grid (the grid lies at loaded.shift in
/// that frame: point clouds and meshes); refused, in the upright frame's numbers, if it lies
/// outside the map.
double GridHeight(const OccupancyGrid& grid, double z, const MapLoadInfo& loaded, const char* what,
                  const std::string& where) {
  const Aabb b = grid.bounds();
  const double lo = b.lo.z() + loaded.shift.z();
  const double hi = b.hi.z() + loaded.shift.z();
  if (z < lo || z > hi) {
    std::ostringstream s;
    s << where << ": " << what << " height " << z << " m lies outside the map (z " << lo << " to "
      << hi << " m in its upright frame)";
    throw Error(s.str());
  }
  return std::clamp(z - loaded.shift.z(), b.lo.z(), b.hi.z());
}

}  // namespace

std::string DescribePreparation(const MapLoadOptions& o, const MapLoadInfo& info) {
  std::ostringstream s;
  s.precision(6);
  auto part = [&s] { return s.tellp() > 0 ? "; " : ""; };
  if (info.non_finite_skipped > 0)
    s << part() << info.non_finite_skipped << " non-finite " << info.cropped_unit << " skipped";
  if (o.crop)
    s << part() << "crop to (" << o.crop->lo.x() << ", " << o.crop->lo.y() << ", " << o.crop->lo.z()
      << ") - (" << o.crop->hi.x() << ", " << o.crop->hi.y() << ", " << o.crop->hi.z()
      << ") m: " << info.cropped << " " << info.cropped_unit << " cut";
  if (info.min_occupied_neighbours > 0)
    s << part() << "outlier filter (< " << info.min_occupied_neighbours
      << " of 26 neighbours occupied): " << info.outliers_removed << " voxels dropped";
  if (o.ground_z)
    s << part() << "ground below " << *o.ground_z << " m: " << info.ground_voxels << " voxels";
  if (o.ceiling_z)
    s << part() << "ceiling above " << *o.ceiling_z << " m: " << info.ceiling_voxels << " voxels";
  return s.str();
}

void CheckMapLoadOptions(const MapLoadOptions& o, const std::string& path) {
  const std::string where = "map '" + path + "'";
  if (!std::isfinite(o.resolution) || o.resolution < 0.0)
    throw Error(where + ": resolution must be >= 0 (0 = the file's own)");
  if (o.crop) CheckCropBox(*o.crop, where);
  if (o.min_occupied_neighbours &&
      (*o.min_occupied_neighbours < 0 || *o.min_occupied_neighbours > 26))
    throw Error(where + ": the outlier filter's neighbour count must be in [0, 26], got " +
                std::to_string(*o.min_occupied_neighbours));
  for (const auto& [z, what] : {std::pair{o.ground_z, "ground"}, {o.ceiling_z, "ceiling"}})
    if (z && !std::isfinite(*z)) throw Error(where + ": " + what + " height must be finite");
  if (o.ground_z && o.ceiling_z && *o.ground_z >= *o.ceiling_z) {
    std::ostringstream s;
    s << where << ": the ground (" << *o.ground_z << " m) must lie below the ceiling ("
      << *o.ceiling_z << " m)";
    throw Error(s.str());
  }
}

const std::vector<MapFormat>& MapFormats() {
  static const std::vector<MapFormat> formats = [] {
    std::vector<MapFormat> f;
    for (const MapReader& r : Readers()) f.push_back(r.format);
    return f;
  }();
  return formats;
}

OccupancyGrid LoadMap(const std::string& path, const MapLoadOptions& options, MapLoadInfo* info) {
  CheckMapLoadOptions(options, path);
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const MapReader& r : Readers()) {
    if (std::find(r.format.extensions.begin(), r.format.extensions.end(), ext) ==
        r.format.extensions.end())
      continue;
    MapLoadInfo loaded;
    OccupancyGrid grid = r.read(path, options, loaded);
    const std::string where = "map '" + path + "'";
    if (options.ground_z)
      loaded.ground_voxels =
          AddGroundSlab(grid, GridHeight(grid, *options.ground_z, loaded, "ground", where), where);
    if (options.ceiling_z)
      loaded.ceiling_voxels = AddCeilingSlab(
          grid, GridHeight(grid, *options.ceiling_z, loaded, "ceiling", where), where);
    if (grid.Count(Cell::kFree) == 0) {
      throw Error(
          "map '" + path + "': no free voxel (nothing to build a roadmap in)" +
          (options.ground_z || options.ceiling_z ? " after the ground and ceiling slabs" : ""));
    }
    // A georeferenced map (e.g. UTM coordinates) is moved to a local frame, as point clouds
    // are: the kernel would refuse it (RequireKernelRange). Maps within range keep their frame.
    const Aabb b = grid.bounds();
    if (std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff()) > kMaxKernelCoordinate) {
      loaded.shift += grid.origin();
      grid = AtLocalOrigin(grid);
    }
    if (info) *info = loaded;
    return grid;
  }
  throw Error("map '" + path + "': unknown map format '" + ext +
              "'; supported: " + SupportedList());
}

}  // namespace dfsr::datasets
