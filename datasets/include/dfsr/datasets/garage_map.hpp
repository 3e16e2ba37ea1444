// "sparse" map: an underground garage (slabs, outer walls with openings, columns, cars).
#pragma once

#include <cstdint>

#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

struct GarageMapOptions {
  Vec3 size = Vec3(50.0, 50.0, 5.0);  ///< m; the paper's 50 x 50 x 5 m.
  double resolution = 0.2;            ///< m. Slabs and walls are one voxel thick.
  double column_pitch = 8.0;          ///< m between column centres (a common garage grid).
  double column_width = 0.6;          ///< m, square columns, floor to ceiling.
  double first_column = 5.0;          ///< m from the outer wall to the first column line.
  /// Probability that a parking stall holds a car (seeded gaps, as in a real garage).
  double car_probability = 0.7;
  double stall_width = 2.4;  ///< m along the row.
  /// Downstand beams under the ceiling along every column line, both ways (a flat-slab garage
  /// has none; a beam-and-slab one has them): depth below the ceiling and width (m). 0: none.
  double beam_depth = 0.0;
  double beam_width = 0.4;
};

/// Layout (all in voxels, so box edges never straddle a voxel centre):
/// - floor and ceiling slabs: the bottom and top voxel layers;
/// - outer walls: the outermost voxel ring, with a 4 m ramp opening (3 m high) in the west
///   wall, a 4 m vehicle opening in the north wall and a 1.2 x 2.2 m door in the east wall,
///   at seeded positions;
/// - columns on a square grid of `column_pitch`;
/// - on every other column line (along x), a double row of cars parked nose to nose across
///   the line (car 4.2-4.8 x 1.7-1.9 x 1.4-1.6 m, seeded), in stalls between the columns;
///   the aisles between double rows keep their column line in the middle;
/// - with beam_depth > 0, beams under the ceiling along every column line, x and y, from wall
///   to wall;
/// - one solid stair/lift core (one column pitch x 6 m, floor to ceiling) between two
///   columns of a parking line, seeded.
/// Obstacles are solid (no hollow shells), so no free pocket is sealed inside one.
OccupancyGrid MakeGarageMap(const GarageMapOptions& options, std::uint64_t seed);

}  // namespace dfsr::datasets
