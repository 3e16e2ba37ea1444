// Shared by the synthetic generators, so every map rounds its size the same way.
#include "dfsr/datasets/map_dims.hpp"

#include <cmath>

namespace dfsr::datasets {

Index3 DimsForSize(const Vec3& size, double resolution, const std::string& what) {
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    throw Error(what + ": resolution must be positive and finite");
  }
  if (!AllFinite(size) || (size.array() <= 0.0).any()) {
    throw Error(what + ": size must be positive and finite");
  }
  Index3 dims;
  for (int a = 0; a < 3; ++a) {
    const double n = std::round(size[a] / resolution);
    if (n > 2147483647.0) throw Error(what + ": map too large");
    dims[a] = std::max(1, static_cast<int>(n));
  }
  return dims;
}

}  // namespace dfsr::datasets
