// dfsr's raw voxel format (docs/FORMATS.md, "Raw voxel maps"): a text header, then one byte
// per voxel (0 free, 1 occupied, 2 unknown), x fastest, then y, then z.
#pragma once

#include <string>

#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

/// The version WriteVoxelFile writes and ReadVoxelFile accepts.
inline constexpr int kVoxelFileVersion = 1;

/// Writes `grid` to `path` in the raw voxel format. Throws dfsr::Error naming the file if it
/// cannot be written.
void WriteVoxelFile(const std::string& path, const OccupancyGrid& grid);

/// Reads a raw voxel file. Throws dfsr::Error naming the file and the problem: cannot open,
/// wrong magic or version, a missing, malformed or out-of-range header field (dims >= 1,
/// resolution > 0 and finite, origin finite), data shorter or longer than the header's dims
/// say, or a voxel byte other than 0, 1, 2.
OccupancyGrid ReadVoxelFile(const std::string& path);

}  // namespace dfsr::datasets
