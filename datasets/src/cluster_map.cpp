// Thresholded Perlin noise, the convention of the field's random 50 x 50 x 5 m maps.
#include "dfsr/datasets/cluster_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dfsr/datasets/map_dims.hpp"
#include "dfsr/datasets/perlin_noise.hpp"

namespace dfsr::datasets {

OccupancyGrid MakeClusterMap(const ClusterMapOptions& options, std::uint64_t seed) {
  if (!std::isfinite(options.fill) || options.fill < 0.0 || options.fill > 1.0) {
    throw Error("cluster map: fill must be in [0, 1], got " + std::to_string(options.fill));
  }
  OccupancyGrid grid(DimsForSize(options.size, options.resolution, "cluster map"), Vec3::Zero(),
                     options.resolution);
  const PerlinNoise3 noise(seed, options.period);
  const Index3& d = grid.dims();
  std::vector<std::int64_t> value(grid.size());
  for (int k = 0; k < d.z(); ++k) {
    for (int j = 0; j < d.y(); ++j) {
      for (int i = 0; i < d.x(); ++i) value[grid.Index(i, j, k)] = noise.At(i, j, k);
    }
  }
  const auto n = static_cast<double>(grid.size());
  const auto target = static_cast<std::size_t>(std::llround(options.fill * n));
  if (target == 0) return grid;
  // Threshold = the target-th largest value; voxels above it are occupied, and ties at it are
  // taken in index order so the count is exact and the rule has no platform dependence.
  std::vector<std::int64_t> sorted = value;
  const auto nth = sorted.begin() + static_cast<std::ptrdiff_t>(grid.size() - target);
  std::nth_element(sorted.begin(), nth, sorted.end());
  const std::int64_t threshold = *nth;
  std::size_t above = 0;
  for (const std::int64_t v : value) above += v > threshold ? 1 : 0;
  std::size_t ties_left = target - above;
  for (std::size_t idx = 0; idx < value.size(); ++idx) {
    if (value[idx] > threshold || (value[idx] == threshold && ties_left > 0)) {
      if (value[idx] == threshold) --ties_left;
      grid.set(idx, Cell::kOccupied);
    }
  }
  return grid;
}

}  // namespace dfsr::datasets
