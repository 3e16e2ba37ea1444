// Grid dimensions of a synthetic map from its size in metres.
#pragma once

#include <string>

#include "dfsr/geometry/types.hpp"

namespace dfsr::datasets {

/// round(size / resolution) per axis, at least 1. Throws dfsr::Error (prefixed by `what`) on a
/// non-finite or non-positive size or resolution, or a map of more than 2^31 cells.
Index3 DimsForSize(const Vec3& size, double resolution, const std::string& what);

}  // namespace dfsr::datasets
