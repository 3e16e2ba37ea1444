// Seeded waypoint loops for dynamic obstacles, kept in the map's free space.
#pragma once

#include <string>
#include <vector>

#include "dfsr/geometry/occupancy_grid.hpp"
#include "dfsr/geometry/rng.hpp"

namespace dfsr::datasets {

struct PathSpec {
  Vec3 half = Vec3::Constant(0.5);  ///< The obstacle's half-extents (m).
  /// true: the box stands on a floor level of the map (the most common lowest free layer of
  /// the columns, else the next most common where the box fits) and moves horizontally;
  /// false: it flies at seeded heights.
  bool on_ground = true;
  int waypoints = 5;
  double min_leg = 4.0;   ///< m, so the obstacle sweeps through the roadmap, not in place.
  double max_leg = 15.0;  ///< m.
  int tries = 200;        ///< Candidates per waypoint; the freest one wins if none is clear.
  /// true: every leg, the closing one included, is free of blocked voxels along its whole
  /// sweep (map runs: a box must not drive through a wall); a waypoint without a free leg is
  /// left out, and a loop with no free leg at all is refused. false (the built-in scenarios,
  /// whose results are pinned): the freest candidate leg is kept.
  bool free_legs = false;
  /// free_legs only: fresh first waypoints tried before giving up on a floor level.
  int restarts = 20;
  /// Names the map in error messages ("map room.bt").
  std::string where = "the map";
};

/// Waypoints visited in a loop. Each waypoint's box (any yaw: the xy half-extent is the
/// circumscribed radius) lies in free voxels inside the map; each leg, sampled every half
/// voxel, is free if one of `tries` candidates makes it so, else (unless spec.free_legs) the
/// candidate with the fewest blocked samples is kept (the closing leg counts for the last
/// waypoint). A ground obstacle tries the map's floor levels from the most common down until
/// its box fits. Throws dfsr::Error naming spec.where and the box if no free place (or, with
/// free_legs, no free leg) exists.
std::vector<Vec3> PickWaypoints(const OccupancyGrid& map, const PathSpec& spec, Rng& rng);

}  // namespace dfsr::datasets
