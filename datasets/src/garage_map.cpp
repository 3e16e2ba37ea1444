// Underground garage generator for the "sparse" scenario.
#include "dfsr/datasets/garage_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dfsr/datasets/map_dims.hpp"
#include "dfsr/geometry/rng.hpp"

namespace dfsr::datasets {
namespace {

/// Voxel box [lo, hi) per axis, clipped to the grid.
void FillVoxels(OccupancyGrid& grid, Index3 lo, Index3 hi, Cell c) {
  lo = lo.cwiseMax(Index3::Zero());
  hi = hi.cwiseMin(grid.dims());
  for (int k = lo.z(); k < hi.z(); ++k) {
    for (int j = lo.y(); j < hi.y(); ++j) {
      for (int i = lo.x(); i < hi.x(); ++i) grid.set(i, j, k, c);
    }
  }
}

class GarageBuilder {
 public:
  GarageBuilder(const GarageMapOptions& o, std::uint64_t seed)
      : o_(o),
        grid_(DimsForSize(o.size, o.resolution, "garage map"), Vec3::Zero(), o.resolution),
        rng_(seed),
        d_(grid_.dims()) {
    if (d_.z() < 3) throw Error("garage map: needs at least 3 voxel layers (floor, room, ceiling)");
    if (!(o.column_pitch > 0.0) || !(o.column_width > 0.0) || !(o.stall_width > 0.0) ||
        !(o.first_column > 0.0) || !(o.car_probability >= 0.0 && o.car_probability <= 1.0) ||
        !(o.beam_depth >= 0.0 && o.beam_depth < o.size.z()) || !(o.beam_width > 0.0)) {
      throw Error(
          "garage map: pitch, widths and first column must be > 0, probability in [0,1], beam "
          "depth in [0, height)");
    }
  }

  OccupancyGrid Build() {
    Slabs();
    OuterWalls();
    const std::vector<int> cx = ColumnLine(d_.x());
    const std::vector<int> cy = ColumnLine(d_.y());
    Columns(cx, cy);
    for (std::size_t row = 0; row < cy.size(); row += 2) ParkingRow(cx, cy[row]);
    Core(cx, cy);
    if (o_.beam_depth > 0.0) Beams(cx, cy);  // No draw: the seeded layout is the same.
    return std::move(grid_);
  }

 private:
  int V(double metres) const { return static_cast<int>(std::lround(metres / o_.resolution)); }
  int Top() const { return d_.z() - 1; }  // first ceiling layer; the room is k in [1, Top())

  void Slabs() {
    FillVoxels(grid_, {0, 0, 0}, {d_.x(), d_.y(), 1}, Cell::kOccupied);
    FillVoxels(grid_, {0, 0, Top()}, {d_.x(), d_.y(), d_.z()}, Cell::kOccupied);
  }

  void OuterWalls() {
    const int nx = d_.x();
    const int ny = d_.y();
    FillVoxels(grid_, {0, 0, 1}, {1, ny, Top()}, Cell::kOccupied);
    FillVoxels(grid_, {nx - 1, 0, 1}, {nx, ny, Top()}, Cell::kOccupied);
    FillVoxels(grid_, {0, 0, 1}, {nx, 1, Top()}, Cell::kOccupied);
    FillVoxels(grid_, {0, ny - 1, 1}, {nx, ny, Top()}, Cell::kOccupied);
    // Openings at seeded positions along each wall, away from the corners.
    const int ramp_w = V(4.0);
    const int ramp_h = std::min(V(3.0), Top() - 1);
    const int door_w = V(1.2);
    const int door_h = std::min(V(2.2), Top() - 1);
    const int y_ramp = Along(ny, ramp_w);
    FillVoxels(grid_, {0, y_ramp, 1}, {1, y_ramp + ramp_w, 1 + ramp_h}, Cell::kFree);
    const int x_gate = Along(nx, ramp_w);
    FillVoxels(grid_, {x_gate, ny - 1, 1}, {x_gate + ramp_w, ny, 1 + ramp_h}, Cell::kFree);
    const int y_door = Along(ny, door_w);
    FillVoxels(grid_, {nx - 1, y_door, 1}, {nx, y_door + door_w, 1 + door_h}, Cell::kFree);
  }

  /// Start of an opening of `width` voxels on a wall of `length` voxels, 1 m from corners.
  int Along(int length, int width) {
    const int lo = std::min(V(1.0), length - 1);
    const int span = std::max(1, length - width - 2 * lo);
    return lo + static_cast<int>(rng_.Below(static_cast<std::uint64_t>(span)));
  }

  /// Column centre indices along an axis of n voxels: first_column, then every pitch, keeping
  /// the column at least 3 m from the far wall.
  std::vector<int> ColumnLine(int n) const {
    std::vector<int> c;
    for (double m = o_.first_column; V(m) + V(3.0) <= n; m += o_.column_pitch) c.push_back(V(m));
    return c;
  }

  Index3 ColumnLo(int ci, int cj) const {
    const int w = std::max(1, V(o_.column_width));
    return {ci - w / 2, cj - w / 2, 1};
  }

  void Columns(const std::vector<int>& cx, const std::vector<int>& cy) {
    const int w = std::max(1, V(o_.column_width));
    for (const int cj : cy) {
      for (const int ci : cx) {
        const Index3 lo = ColumnLo(ci, cj);
        FillVoxels(grid_, lo, {lo.x() + w, lo.y() + w, Top()}, Cell::kOccupied);
      }
    }
  }

  /// Cars nose to nose across column line y = cj, in stalls between the columns (and between
  /// the walls and the end columns).
  void ParkingRow(const std::vector<int>& cx, int cj) {
    const int w = std::max(1, V(o_.column_width));
    const int gap = V(0.2);                      // clearance to columns and to the car opposite
    std::vector<std::pair<int, int>> stretches;  // free [a, b) along x between columns
    int a = 1;
    for (const int ci : cx) {
      const int lo = ColumnLo(ci, cj).x();
      stretches.emplace_back(a + gap, lo - gap);
      a = lo + w;
    }
    stretches.emplace_back(a + gap, d_.x() - 1 - gap);
    const int stall = std::max(1, V(o_.stall_width));
    for (const auto& [s0, s1] : stretches) {
      const int count = (s1 - s0) / stall;
      const int start = s0 + (s1 - s0 - count * stall) / 2;
      for (int s = 0; s < count; ++s) {
        for (const int side : {1, -1}) {
          if (rng_.Uniform01() >= o_.car_probability) continue;
          const int len = V(rng_.Uniform(4.2, 4.8));
          const int wid = V(rng_.Uniform(1.7, 1.9));
          const int hgt = std::min(V(rng_.Uniform(1.4, 1.6)), Top() - 1);
          const int x0 = start + s * stall + (stall - wid) / 2;
          const int y_near = cj + side * (w / 2 + 1 + gap);
          const int y0 = side > 0 ? y_near : y_near - len;
          FillVoxels(grid_, {x0, y0, 1}, {x0 + wid, y0 + len, 1 + hgt}, Cell::kOccupied);
        }
      }
    }
  }

  /// Beams of beam_width x beam_depth under the ceiling along each column line (x and y).
  void Beams(const std::vector<int>& cx, const std::vector<int>& cy) {
    const int w = std::max(1, V(o_.beam_width));
    const int z0 = std::max(1, Top() - std::max(1, V(o_.beam_depth)));
    for (const int ci : cx)
      FillVoxels(grid_, {ci - w / 2, 1, z0}, {ci - w / 2 + w, d_.y() - 1, Top()}, Cell::kOccupied);
    for (const int cj : cy)
      FillVoxels(grid_, {1, cj - w / 2, z0}, {d_.x() - 1, cj - w / 2 + w, Top()}, Cell::kOccupied);
  }

  /// One stair/lift core between two adjacent columns of a parking line, replacing stalls.
  void Core(const std::vector<int>& cx, const std::vector<int>& cy) {
    if (cx.size() < 2 || cy.empty()) return;
    const auto rows = static_cast<std::uint64_t>((cy.size() + 1) / 2);
    const int cj = cy[2 * rng_.Below(rows)];
    const auto c = static_cast<std::size_t>(rng_.Below(cx.size() - 1));
    const int x0 = cx[c];
    const int x1 = cx[c + 1];
    FillVoxels(grid_, {x0, cj - V(3.0), 1}, {x1, cj + V(3.0), Top()}, Cell::kOccupied);
  }

  const GarageMapOptions& o_;
  OccupancyGrid grid_;
  Rng rng_;
  Index3 d_;
};

}  // namespace

OccupancyGrid MakeGarageMap(const GarageMapOptions& options, std::uint64_t seed) {
  return GarageBuilder(options, seed).Build();
}

}  // namespace dfsr::datasets
