// Grid-level map preparation: crop, isolated-voxel filter, ground and ceiling slabs.
#include "dfsr/datasets/map_preparation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace dfsr::datasets {
namespace {

std::string PointText(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

std::string BoxText(const Aabb& b) { return PointText(b.lo) + " to " + PointText(b.hi); }

constexpr const char* kAxis[3] = {"x", "y", "z"};

/// Voxel layers along z, as a height range, for messages.
std::string HeightRange(const OccupancyGrid& grid) {
  const Aabb b = grid.bounds();
  std::ostringstream s;
  s << "z " << b.lo.z() << " to " << b.hi.z() << " m";
  return s.str();
}

void CheckSlabHeight(const OccupancyGrid& grid, double z, const char* what,
                     const std::string& where) {
  const Aabb b = grid.bounds();
  if (!std::isfinite(z)) throw Error(where + ": " + what + " height must be finite");
  if (z < b.lo.z() || z > b.hi.z()) {
    std::ostringstream s;
    s << where << ": " << what << " height " << z << " m lies outside the map ("
      << HeightRange(grid) << ")";
    throw Error(s.str());
  }
}

/// Makes layers [k0, k1] occupied; returns how many voxels changed.
std::size_t FillLayers(OccupancyGrid& grid, int k0, int k1) {
  std::size_t changed = 0;
  const Index3& d = grid.dims();
  for (int k = k0; k <= k1; ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        if (grid.at(i, j, k) == Cell::kOccupied) continue;
        grid.set(i, j, k, Cell::kOccupied);
        ++changed;
      }
  return changed;
}

}  // namespace

void CheckCropBox(const Aabb& box, const std::string& where_text) {
  const std::string where = where_text.empty() ? std::string() : where_text + ": ";
  if (!box.lo.allFinite() || !box.hi.allFinite())
    throw Error(where + "crop box " + BoxText(box) + " is not finite (NaN or inf)");
  for (int a = 0; a < 3; ++a) {
    if (box.lo[a] > box.hi[a])
      throw Error(where + "crop box " + BoxText(box) + " is inverted along " + kAxis[a] +
                  " (low corner above the high one)");
    if (box.lo[a] == box.hi[a])
      throw Error(where + "crop box " + BoxText(box) + " is empty (no thickness along " + kAxis[a] +
                  ")");
  }
}

OccupancyGrid CropGrid(const OccupancyGrid& grid, const Aabb& box, const std::string& where,
                       std::size_t* cut) {
  CheckCropBox(box, where);
  const double res = grid.resolution();
  Index3 lo;
  Index3 hi;  // inclusive
  for (int a = 0; a < 3; ++a) {
    // Voxel i spans [origin + i res, origin + (i+1) res]: it overlaps (lo, hi) with positive
    // volume iff i < (hi - origin) / res and i + 1 > (lo - origin) / res.
    const double first = std::floor((box.lo[a] - grid.origin()[a]) / res);
    const double last = std::ceil((box.hi[a] - grid.origin()[a]) / res) - 1.0;
    lo[a] = static_cast<int>(std::clamp(first, 0.0, static_cast<double>(grid.dims()[a])));
    hi[a] = static_cast<int>(std::clamp(last, -1.0, static_cast<double>(grid.dims()[a] - 1)));
    if (lo[a] > hi[a]) {
      throw Error(where + ": crop box " + BoxText(box) + " holds none of the map (the map spans " +
                  BoxText(grid.bounds()) + "; the crop box is in the map's upright frame)");
    }
  }
  const Index3 dims = hi - lo + Index3::Ones();
  const Vec3 origin = grid.origin() + lo.cast<double>() * res;
  OccupancyGrid out(dims, origin, res);
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i)
        out.set(i, j, k, grid.at(lo.x() + i, lo.y() + j, lo.z() + k));
  if (cut) *cut = grid.size() - out.size();
  return out;
}

std::size_t RemoveIsolatedVoxels(OccupancyGrid& grid, int min_neighbours, Cell unobserved) {
  if (min_neighbours < 0 || min_neighbours > 26)
    throw Error("outlier filter: min_neighbours must be in [0, 26], got " +
                std::to_string(min_neighbours));
  if (min_neighbours == 0) return 0;
  std::vector<std::pair<std::size_t, Cell>> drop;
  for (std::size_t idx = 0; idx < grid.size(); ++idx) {
    if (grid.at(idx) != Cell::kOccupied) continue;
    const Index3 c = grid.Unindex(idx);
    int occupied = 0;
    bool observed_free = true;  // every neighbour in the grid and none unknown
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx | dy | dz) == 0) continue;
          const int i = c.x() + dx;
          const int j = c.y() + dy;
          const int k = c.z() + dz;
          if (!grid.InBounds(i, j, k)) {
            observed_free = false;
            continue;
          }
          const Cell n = grid.at(i, j, k);
          occupied += n == Cell::kOccupied ? 1 : 0;
          observed_free = observed_free && n != Cell::kUnknown;
        }
    if (occupied < min_neighbours) drop.emplace_back(idx, observed_free ? Cell::kFree : unobserved);
  }
  for (const auto& [idx, cell] : drop) grid.set(idx, cell);
  return drop.size();
}

std::size_t AddGroundSlab(OccupancyGrid& grid, double z, const std::string& where) {
  CheckSlabHeight(grid, z, "ground", where);
  const double layers = (z - grid.origin().z()) / grid.resolution();
  // Layers whose bottom face (origin + k res) is below z, with a little slack for a z given on
  // a voxel face.
  const int top = static_cast<int>(std::ceil(layers - 1e-9)) - 1;
  return FillLayers(grid, 0, std::clamp(top, 0, grid.dims().z() - 1));
}

std::size_t AddCeilingSlab(OccupancyGrid& grid, double z, const std::string& where) {
  CheckSlabHeight(grid, z, "ceiling", where);
  const double layers = (z - grid.origin().z()) / grid.resolution();
  // Layers whose top face (origin + (k+1) res) is above z.
  const int bottom = static_cast<int>(std::floor(layers + 1e-9));
  return FillLayers(grid, std::clamp(bottom, 0, grid.dims().z() - 1), grid.dims().z() - 1);
}

}  // namespace dfsr::datasets
