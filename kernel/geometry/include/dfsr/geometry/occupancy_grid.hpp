// Dense 3-D occupancy grid. Voxel (i,j,k) covers origin + res*[i,i+1) x [j,j+1) x [k,k+1).
#pragma once

#include <cstdint>
#include <vector>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/geometry/types.hpp"

namespace dfsr {

enum class Cell : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// All cells start as `fill`. Throws dfsr::Error on non-positive dims or resolution,
  /// non-finite origin, or more than 2^31 cells.
  OccupancyGrid(const Index3& dims, const Vec3& origin, double resolution, Cell fill = Cell::kFree);

  const Index3& dims() const { return dims_; }
  const Vec3& origin() const { return origin_; }
  double resolution() const { return res_; }
  std::size_t size() const { return cells_.size(); }
  Aabb bounds() const;

  bool InBounds(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims_.x() && j < dims_.y() && k < dims_.z();
  }
  std::size_t Index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims_.y()) * k);
  }
  Index3 Unindex(std::size_t idx) const;

  Cell at(int i, int j, int k) const { return static_cast<Cell>(cells_[Index(i, j, k)]); }
  Cell at(std::size_t idx) const { return static_cast<Cell>(cells_[idx]); }
  void set(int i, int j, int k, Cell c) { cells_[Index(i, j, k)] = static_cast<std::uint8_t>(c); }
  void set(std::size_t idx, Cell c) { cells_[idx] = static_cast<std::uint8_t>(c); }
  /// Occupied or unknown: what c-space and safety treat as an obstacle.
  bool IsBlocked(std::size_t idx) const { return cells_[idx] != 0; }
  bool IsBlocked(int i, int j, int k) const { return cells_[Index(i, j, k)] != 0; }

  Vec3 VoxelCenter(int i, int j, int k) const;
  Vec3 VoxelCenter(std::size_t idx) const;
  Aabb VoxelBox(int i, int j, int k) const;
  /// Voxel containing p (may be out of bounds; floor of (p - origin)/res).
  Index3 VoxelOf(const Vec3& p) const;

  /// Marks every voxel whose centre lies in the box [lo, hi] (world coordinates) as `c`.
  void FillBox(const Aabb& box, Cell c);

  std::size_t Count(Cell c) const;
  /// FNV-1a 64 over dims, origin, resolution and cells: pins generated maps in tests.
  std::uint64_t Checksum() const;

  const std::vector<std::uint8_t>& raw() const { return cells_; }

 private:
  Index3 dims_ = Index3::Zero();
  Vec3 origin_ = Vec3::Zero();
  double res_ = 1.0;
  std::vector<std::uint8_t> cells_;
};

/// Configuration space for a spherical robot of radius r: a voxel is blocked if its cube lies
/// closer than r to a blocked voxel's cube (conservative: every point of a free c-space voxel
/// is at least r from every obstacle). Unknown counts as occupied. Result has only
/// kFree/kOccupied. Throws on negative or non-finite r.
OccupancyGrid DilateForRobot(const OccupancyGrid& grid, double robot_radius);

/// Blocked voxels with at least one free voxel among their 26 neighbours (indices, ascending).
/// A convex set containing a free point that meets a blocked voxel meets one of these.
std::vector<std::uint32_t> SurfaceVoxels(const OccupancyGrid& grid);

/// Connected components of free voxels (6-connectivity): label per voxel (-1 for blocked)
/// and the number of components; sizes[c] = voxels in component c.
struct FreeComponents {
  std::vector<std::int32_t> label;
  std::vector<std::size_t> sizes;
  int count() const { return static_cast<int>(sizes.size()); }
};
FreeComponents ComputeFreeComponents(const OccupancyGrid& grid);

}  // namespace dfsr
