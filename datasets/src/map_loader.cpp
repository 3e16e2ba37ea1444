// LoadMap: the extension table. A new format is one row of kReaders.
#include "dfsr/datasets/map_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>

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

OccupancyGrid ReadOctomap(const std::string& path, const MapLoadOptions& options, MapLoadInfo&) {
  LoadOptions o;
  o.resolution = options.resolution;
  o.unknown_as = options.unknown_as;
  o.max_voxels = options.max_voxels;
  return LoadOctomap(path, o);
}

OccupancyGrid ReadVoxels(const std::string& path, const MapLoadOptions& options, MapLoadInfo&) {
  OccupancyGrid grid = ReadVoxelFile(path);
  if (options.resolution > 0.0 && options.resolution != grid.resolution()) {
    throw Error("voxel file '" + path + "': stored at " + std::to_string(grid.resolution()) +
                " m; a raw voxel map is read at its own resolution (drop --res)");
  }
  if (options.unknown_as != Cell::kUnknown) {
    for (std::size_t i = 0; i < grid.size(); ++i)
      if (grid.at(i) == Cell::kUnknown) grid.set(i, options.unknown_as);
  }
  return grid;
}

/// Point clouds and meshes (Open3D) with the loader's default preparation; a resolution of 0
/// keeps its default (0.1 m): a cloud has no resolution of its own.
OccupancyGrid ReadPointCloud(const std::string& path, const MapLoadOptions& options,
                             MapLoadInfo& info) {
  PointCloudMapOptions o;
  if (options.resolution > 0.0) o.resolution = options.resolution;
  o.up_axis = options.up_axis;
  o.max_voxels = options.max_voxels;
  o.unobserved = options.unknown_as == Cell::kFree       ? Unobserved::kFree
                 : options.unknown_as == Cell::kOccupied ? Unobserved::kOccupied
                                                         : Unobserved::kUnknown;
  PointCloudMapInfo cloud;
  OccupancyGrid grid = LoadPointCloudMap(path, o, &cloud);
  info.shift = cloud.shift;
  info.rotation = UpAxisRotation(o.up_axis);  // o.transform is the identity here.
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

}  // namespace

const std::vector<MapFormat>& MapFormats() {
  static const std::vector<MapFormat> formats = [] {
    std::vector<MapFormat> f;
    for (const MapReader& r : Readers()) f.push_back(r.format);
    return f;
  }();
  return formats;
}

OccupancyGrid LoadMap(const std::string& path, const MapLoadOptions& options, MapLoadInfo* info) {
  if (!std::isfinite(options.resolution) || options.resolution < 0.0) {
    throw Error("map '" + path + "': resolution must be >= 0 (0 = the file's own)");
  }
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const MapReader& r : Readers()) {
    if (std::find(r.format.extensions.begin(), r.format.extensions.end(), ext) ==
        r.format.extensions.end())
      continue;
    MapLoadInfo loaded;
    OccupancyGrid grid = r.read(path, options, loaded);
    if (grid.Count(Cell::kFree) == 0) {
      throw Error("map '" + path + "': no free voxel (nothing to build a roadmap in)");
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
