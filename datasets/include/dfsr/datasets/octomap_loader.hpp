// Loads an OctoMap tree, binary (.bt) or full-data (.ot), into a dense OccupancyGrid.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

struct LoadOptions {
  /// Voxel size of the grid (m); 0 = the tree's own resolution (an exact copy).
  double resolution = 0.0;
  /// World box to keep; default: the bounding box of the tree's known (free or occupied)
  /// leaves, since everything outside it was never observed. A crop box is intersected with
  /// that bounding box (the grid never reaches into space the tree never observed). The grid
  /// origin is the box's low corner snapped down to the tree's voxel lattice, so at the tree's
  /// resolution grid and tree voxels coincide.
  std::optional<Aabb> crop;
  /// What unobserved space becomes. kUnknown keeps the distinction (it is blocked in c-space
  /// all the same, the design's rule); kOccupied merges it; kFree is the optimistic rule
  /// (unsafe, for experiments only).
  Cell unknown_as = Cell::kUnknown;
  /// Refuse grids of more voxels than this (about 10 bytes each while loading): a tree of a
  /// few nodes at opposite corners of the key space spans 65536 voxels per axis. The point
  /// cloud loader's limit (PointCloudMapOptions::max_voxels).
  std::size_t max_voxels = std::size_t{1} << 28;
};

/// Re-voxelisation is conservative: a grid voxel is occupied if any occupied leaf overlaps it
/// (with positive volume), free only if free leaves cover all of it, and `unknown_as`
/// otherwise. Leaves come at mixed depths; each is treated as its whole cube.
/// The format comes from the file's first line, not its name: a binary tree (.bt, occupied /
/// free bits) or a full-data tree (.ot, log-odds per node, occupied above the tree's
/// threshold). Unobserved space is what neither format stores.
/// Throws dfsr::Error naming the file and the problem: unreadable file, not an OctoMap
/// OcTree, malformed header, truncated or corrupt data, node-count mismatch, empty tree, an
/// empty crop, a grid over `max_voxels`, or bad options. The data is validated before liboctomap
/// parses it, because liboctomap does not check for a truncated stream. `cropped`, if given,
/// gets how many voxels fewer the grid has than without the crop.
OccupancyGrid LoadOctomap(const std::string& path, const LoadOptions& options = {},
                          std::size_t* cropped = nullptr);

}  // namespace dfsr::datasets
