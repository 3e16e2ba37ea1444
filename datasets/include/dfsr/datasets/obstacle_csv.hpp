// Dynamic obstacles replayed from a CSV of timed poses (a tracker's output, a simulation log):
// the format is documented in docs/FORMATS.md ("Obstacle tracks").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dfsr/datasets/scenario.hpp"

namespace dfsr::datasets {

/// The columns an obstacle CSV may have, in their documented order: t, id, x, y, z (required),
/// qw, qx, qy, qz (the box's orientation, all four or none), hx, hy, hz (half-extents, all
/// three or none).
const std::vector<std::string>& ObstacleCsvColumns();

/// How the CSV's poses become grid-frame poses.
struct ObstacleCsvOptions {
  /// The map file's frame to the grid: grid = rotation * file - shift (MapLoadInfo), so the
  /// CSV is written in the map file's own coordinates.
  Mat3 rotation = Mat3::Identity();
  Vec3 shift = Vec3::Zero();
  /// Half-extents (m) of every box when the file has no hx, hy, hz columns; none: those
  /// columns are required.
  std::optional<Vec3> default_half;
  /// A quaternion's norm may differ from 1 by this much (rounded CSV values) before it is
  /// refused; within it the quaternion is normalised.
  double quaternion_tolerance = 1e-3;
};

/// Reads the obstacles of the CSV at `path`, one per id in the order of their first row, each
/// with its track (DynamicObstacle::track, kind "track", half = its first row's). Throws
/// dfsr::Error naming the file and the line: a missing or empty file, no header, an unknown,
/// repeated or missing column, a line with more or fewer fields than the header (a truncated
/// line), a field that is not a finite number, a negative time, an empty id, a half-extent
/// <= 0, a quaternion that is not a unit one, an obstacle's rows out of time order (or two
/// at the same time), an obstacle with one row only, or no rows at all.
std::vector<DynamicObstacle> ReadObstacleCsv(const std::string& path,
                                             const ObstacleCsvOptions& options = {});

}  // namespace dfsr::datasets
