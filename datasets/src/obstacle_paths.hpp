// Seeded waypoint loops for dynamic obstacles, kept in the map's free space.
#pragma once

#include <vector>

#include "dfsr/geometry/occupancy_grid.hpp"
#include "dfsr/geometry/rng.hpp"

namespace dfsr::datasets {

struct PathSpec {
  Vec3 half = Vec3::Constant(0.5);  ///< The obstacle's half-extents (m).
  /// true: the box stands on the map's dominant floor level (the most common lowest free
  /// layer of the columns) and moves horizontally; false: it flies at seeded heights.
  bool on_ground = true;
  int waypoints = 5;
  double min_leg = 4.0;   ///< m, so the obstacle sweeps through the roadmap, not in place.
  double max_leg = 15.0;  ///< m.
  int tries = 200;        ///< Candidates per waypoint; the freest one wins if none is clear.
};

/// Waypoints visited in a loop. Each waypoint's box (any yaw: the xy half-extent is the
/// circumscribed radius) lies in free voxels inside the map; each leg, sampled every half
/// voxel, is free if one of `tries` candidates makes it so, else the candidate with the fewest
/// blocked samples is kept (the closing leg counts for the last waypoint). Throws dfsr::Error
/// if no free place for the box exists.
std::vector<Vec3> PickWaypoints(const OccupancyGrid& map, const PathSpec& spec, Rng& rng);

}  // namespace dfsr::datasets
