// Grid-level map preparation, shared by every map format LoadMap reads: the crop box check, a
// crop of a grid to a box, the isolated-voxel outlier filter, and solid ground and ceiling
// slabs at given heights.
#pragma once

#include <cstddef>
#include <string>

#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

/// Throws dfsr::Error "<where>: crop box ... " (no prefix if `where` is empty) naming the fault: a
/// non-finite (NaN or inf) corner, an inverted axis (lo > hi) or an empty one (lo == hi: no volume
/// to keep).
void CheckCropBox(const Aabb& box, const std::string& where);

/// The voxels of `grid` that overlap `box` with positive volume, on the same lattice (a voxel
/// half inside is kept: cropping never splits a voxel). `cut`, if given, gets the number of
/// voxels dropped. Throws dfsr::Error naming `where` if the box holds no voxel of the grid
/// (saying where the grid lies), or if the box is bad (CheckCropBox).
OccupancyGrid CropGrid(const OccupancyGrid& grid, const Aabb& box, const std::string& where,
                       std::size_t* cut = nullptr);

/// The outlier filter: every occupied voxel with fewer than `min_neighbours` occupied voxels
/// among its 26 neighbours (judged on the grid before the filter) is dropped. A dropped voxel
/// becomes free if all 26 neighbours lie in the grid and none is unknown (speckle in observed
/// free space), and `unobserved` otherwise (it was never really observed). 0 turns the filter
/// off. Returns the number of voxels dropped. Throws dfsr::Error if min_neighbours is not in
/// [0, 26].
std::size_t RemoveIsolatedVoxels(OccupancyGrid& grid, int min_neighbours, Cell unobserved);

/// A solid floor: every voxel layer whose bottom face lies below `z` (m, the grid's frame) is
/// made occupied, and at least the lowest layer. Returns the voxels that were not occupied
/// before. Throws dfsr::Error naming `where` if z is not finite or lies outside the grid's
/// height range (a slab outside the grid would fill nothing, or everything).
std::size_t AddGroundSlab(OccupancyGrid& grid, double z, const std::string& where);
/// A solid ceiling: every voxel layer whose top face lies above `z`, and at least the highest
/// layer. As AddGroundSlab otherwise.
std::size_t AddCeilingSlab(OccupancyGrid& grid, double z, const std::string& where);

}  // namespace dfsr::datasets
