// "Randomly generated" map: many small axis-aligned obstacles at uniform positions, the kind of
// random map the paper's cluster scenario names (and the field's random-forest / random-box
// simulators draw), as opposed to the few smooth blobs of thresholded noise (cluster_map.hpp).
#pragma once

#include <cstdint>

#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

struct RandomFieldMapOptions {
  Vec3 size = Vec3(50.0, 50.0, 5.0);  ///< m; the paper's 50 x 50 x 5 m.
  double resolution = 0.2;            ///< m; the paper's voxel size.
  /// Floor-to-ceiling cylinders (the pillars of a random forest): how many and their diameter
  /// range (m). They split the volume horizontally.
  int pillars = 250;
  double pillar_diameter_min = 0.4;
  double pillar_diameter_max = 1.2;
  /// Free-floating boxes at a random yaw (any height): how many and their side range per axis
  /// (m). They split the volume in height, which pillars never do; the yaw keeps their faces
  /// off the grid's axes, as a random map's are.
  int boxes = 250;
  double box_side_min = 0.4;
  double box_side_max = 1.6;
};

/// Origin (0,0,0), dims = round(size / resolution). A voxel is occupied when its centre lies in
/// an obstacle (and every obstacle occupies at least its centre's voxel). Centres are uniform
/// over the map (obstacles are clipped at its border); pillars first, then boxes, all from one
/// Rng(seed), so a seed gives one map. No floor or ceiling slab: the map's bounds close it.
/// Throws dfsr::Error on bad options.
OccupancyGrid MakeRandomFieldMap(const RandomFieldMapOptions& options, std::uint64_t seed);

}  // namespace dfsr::datasets
