// The point-cloud and mesh front end on dfsr's side (Open3D only parses the files): the
// preparation PointCloudToGrid and MeshToGrid do with any points, options and triangle
// indices, including NaN and infinite coordinates, degenerate triangles and bad indices. A grid
// it returns must be a real grid; anything else is a dfsr::Error.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdlib>
#include <cstring>

#include "dfsr/datasets/point_cloud_map.hpp"

namespace {

// A double as the bytes give it (any bit pattern: NaN, infinity, subnormal) or, more often, a
// value in a map-sized range, so the fuzzer reaches the voxelisation and not only the checks.
double Coordinate(FuzzedDataProvider& in) {
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) {
    const auto bits = in.ConsumeIntegral<std::uint64_t>();
    double d;
    static_assert(sizeof d == sizeof bits);
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  return in.ConsumeFloatingPointInRange<double>(-20.0, 20.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  using dfsr::datasets::PointCloudMapOptions;
  PointCloudMapOptions o;
  const bool mesh = in.ConsumeBool();
  o.resolution = in.ConsumeBool() ? Coordinate(in) : in.ConsumeFloatingPointInRange(0.05, 2.0);
  o.up_axis = static_cast<dfsr::datasets::UpAxis>(in.ConsumeIntegralInRange<int>(0, 5));
  o.min_occupied_neighbours = in.ConsumeIntegralInRange<int>(-1, 27);
  o.unobserved = static_cast<dfsr::datasets::Unobserved>(in.ConsumeIntegralInRange<int>(0, 2));
  o.padding = in.ConsumeBool() ? Coordinate(in) : 0.0;
  o.add_ground = in.ConsumeBool();
  o.add_ceiling = in.ConsumeBool();
  if (in.ConsumeBool()) {
    dfsr::Aabb crop;
    crop.lo = dfsr::Vec3(Coordinate(in), Coordinate(in), Coordinate(in));
    crop.hi = dfsr::Vec3(Coordinate(in), Coordinate(in), Coordinate(in));
    o.crop = crop;
  }
  if (in.ConsumeBool())
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) o.transform(r, c) = Coordinate(in);
  // Bounded so that one input stays fast (a larger grid is the same code at more voxels).
  o.max_voxels = std::size_t{1} << 18;

  const int vertices = in.ConsumeIntegralInRange<int>(0, 64);
  std::vector<dfsr::Vec3> points;
  for (int i = 0; i < vertices; ++i)
    points.emplace_back(Coordinate(in), Coordinate(in), Coordinate(in));
  try {
    dfsr::OccupancyGrid grid;
    if (mesh) {
      dfsr::datasets::TriangleMesh m;
      m.vertices = points;
      while (in.remaining_bytes() > 0)
        m.triangles.push_back({in.ConsumeIntegralInRange<int>(-1, vertices),
                               in.ConsumeIntegralInRange<int>(-1, vertices),
                               in.ConsumeIntegralInRange<int>(-1, vertices)});
      grid = dfsr::datasets::MeshToGrid(m, o);
    } else {
      grid = dfsr::datasets::PointCloudToGrid(points, o);
    }
    if (grid.size() == 0 || grid.size() > o.max_voxels) std::abort();
  } catch (const dfsr::Error&) {
  }
  return 0;
}
