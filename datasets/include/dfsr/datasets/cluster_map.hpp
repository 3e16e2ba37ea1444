// "cluster" map: clustered random obstacles from thresholded 3-D Perlin noise.
#pragma once

#include <cstdint>

#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

struct ClusterMapOptions {
  Vec3 size = Vec3(50.0, 50.0, 5.0);  ///< m; the paper's 50 x 50 x 5 m.
  double resolution = 0.2;            ///< m; the paper's voxel size.
  /// Fraction of voxels occupied, met exactly (ties broken by voxel index). 0.3 is the
  /// field's convention; with this noise the free space stays one piece (> 99.8 % of the free
  /// voxels in the largest component, also after the 0.2 m robot dilation).
  double fill = 0.3;
  /// Noise lattice spacing in voxels (frequency 1/33 ~ 0.03 per voxel index, the field's
  /// "complexity" 0.025-0.035): blobs of a few metres.
  int period = 33;
};

/// Origin (0,0,0), dims = round(size / resolution). Voxels with the highest noise values are
/// occupied until exactly round(fill * cells) are. Throws dfsr::Error on bad options.
OccupancyGrid MakeClusterMap(const ClusterMapOptions& options, std::uint64_t seed);

}  // namespace dfsr::datasets
