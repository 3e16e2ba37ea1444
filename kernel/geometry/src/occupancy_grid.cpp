// Dense occupancy grid, its c-space dilation, surface voxels and free components.
#include "dfsr/geometry/occupancy_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>

#include "dfsr/geometry/fnv1a.hpp"

namespace dfsr {
namespace {

using Mask = std::vector<std::uint8_t>;

/// Dilates a 0/1 mask along one axis by `radius` voxels (a voxel becomes 1 if a 1 lies within
/// `radius` steps along that axis). Two passes per line that track the distance to the
/// nearest 1, so the cost is O(cells) whatever the radius.
Mask DilateAxis(const Mask& in, const Index3& dims, int axis, int radius) {
  if (radius <= 0) return in;
  const std::size_t nx = static_cast<std::size_t>(dims.x());
  const std::size_t ny = static_cast<std::size_t>(dims.y());
  const std::size_t stride = axis == 0 ? 1 : (axis == 1 ? nx : nx * ny);
  const int len = dims[axis];
  Mask out(in.size(), 0);
  // Visit the first cell of every line along `axis`.
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        const Index3 ijk(i, j, k);
        if (ijk[axis] != 0) continue;
        const std::size_t base = static_cast<std::size_t>(i) + nx * (j + ny * k);
        int since = std::numeric_limits<int>::max() / 2;  // steps since the last 1
        for (int s = 0; s < len; ++s) {
          const std::size_t idx = base + stride * s;
          since = in[idx] ? 0 : since + 1;
          if (since <= radius) out[idx] = 1;
        }
        since = std::numeric_limits<int>::max() / 2;
        for (int s = len - 1; s >= 0; --s) {
          const std::size_t idx = base + stride * s;
          since = in[idx] ? 0 : since + 1;
          if (since <= radius) out[idx] = 1;
        }
      }
    }
  }
  return out;
}

/// 3x3x3 box dilation, separable into three axis passes.
Mask DilateBox1(const Mask& in, const Index3& dims) {
  return DilateAxis(DilateAxis(DilateAxis(in, dims, 0, 1), dims, 1, 1), dims, 2, 1);
}

/// out |= in shifted by (dx, dy) in the xy plane (cells shifted in from outside are 0).
void OrShiftedXy(const Mask& in, const Index3& dims, int dx, int dy, Mask& out) {
  const int nx = dims.x();
  const int ny = dims.y();
  const int i0 = std::max(0, dx);
  const int i1 = std::min(nx, nx + dx);
  const int j0 = std::max(0, dy);
  const int j1 = std::min(ny, ny + dy);
  if (i0 >= i1 || j0 >= j1) return;
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = j0; j < j1; ++j) {
      const std::size_t row = static_cast<std::size_t>(nx) * (j + static_cast<std::size_t>(ny) * k);
      const std::size_t src_row =
          static_cast<std::size_t>(nx) * ((j - dy) + static_cast<std::size_t>(ny) * k);
      std::uint8_t* o = out.data() + row;
      const std::uint8_t* s = in.data() + src_row - dx;
      for (int i = i0; i < i1; ++i) o[i] |= s[i];
    }
  }
}

}  // namespace

OccupancyGrid::OccupancyGrid(const Index3& dims, const Vec3& origin, double resolution, Cell fill)
    : dims_(dims), origin_(origin), res_(resolution) {
  if ((dims.array() <= 0).any()) {
    throw Error("OccupancyGrid: dims must be positive, got " + std::to_string(dims.x()) + "x" +
                std::to_string(dims.y()) + "x" + std::to_string(dims.z()));
  }
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    throw Error("OccupancyGrid: resolution must be positive and finite, got " +
                std::to_string(resolution));
  }
  if (!AllFinite(origin)) throw Error("OccupancyGrid: origin must be finite");
  const std::uint64_t cells = static_cast<std::uint64_t>(dims.x()) *
                              static_cast<std::uint64_t>(dims.y()) *
                              static_cast<std::uint64_t>(dims.z());
  // Voxel indices are stored as uint32 / int32 (surface voxels, component labels).
  if (cells > (std::uint64_t{1} << 31U)) {
    throw Error("OccupancyGrid: " + std::to_string(cells) + " cells exceed the limit of 2^31");
  }
  cells_.assign(static_cast<std::size_t>(cells), static_cast<std::uint8_t>(fill));
}

Aabb OccupancyGrid::bounds() const {
  return Aabb::FromCorners(origin_, origin_ + res_ * dims_.cast<double>());
}

Index3 OccupancyGrid::Unindex(std::size_t idx) const {
  const std::size_t nx = static_cast<std::size_t>(dims_.x());
  const std::size_t ny = static_cast<std::size_t>(dims_.y());
  return {static_cast<int>(idx % nx), static_cast<int>((idx / nx) % ny),
          static_cast<int>(idx / (nx * ny))};
}

Vec3 OccupancyGrid::VoxelCenter(int i, int j, int k) const {
  return origin_ + res_ * Vec3(i + 0.5, j + 0.5, k + 0.5);
}

Vec3 OccupancyGrid::VoxelCenter(std::size_t idx) const {
  const Index3 v = Unindex(idx);
  return VoxelCenter(v.x(), v.y(), v.z());
}

Aabb OccupancyGrid::VoxelBox(int i, int j, int k) const {
  const Vec3 lo = origin_ + res_ * Vec3(i, j, k);
  return Aabb::FromCorners(lo, origin_ + res_ * Vec3(i + 1.0, j + 1.0, k + 1.0));
}

Index3 OccupancyGrid::VoxelOf(const Vec3& p) const {
  // Clamped to int's range so far-away (or NaN) points give out-of-bounds indices, not UB.
  Index3 v;
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor((p[a] - origin_[a]) / res_);
    constexpr double kMax = std::numeric_limits<int>::max();
    constexpr double kMin = std::numeric_limits<int>::min();
    v[a] = std::isnan(f) ? std::numeric_limits<int>::min()
                         : static_cast<int>(std::clamp(f, kMin, kMax));
  }
  return v;
}

void OccupancyGrid::FillBox(const Aabb& box, Cell c) {
  if (box.lo.hasNaN() || box.hi.hasNaN()) throw Error("OccupancyGrid::FillBox: NaN in box");
  if (box.IsEmpty() || cells_.empty()) return;
  // Per axis, the index range whose centres lie in [lo, hi]: estimate, then test each
  // candidate with VoxelCenter's own formula so the boundary rule is exact.
  int lo_idx[3];
  int hi_idx[3];
  for (int a = 0; a < 3; ++a) {
    const auto centre = [&](int i) { return origin_[a] + res_ * (i + 0.5); };
    const double flo = std::floor((box.lo[a] - origin_[a]) / res_ - 0.5);
    const double fhi = std::floor((box.hi[a] - origin_[a]) / res_ - 0.5) + 1.0;
    int lo = static_cast<int>(std::clamp(flo, -1.0, static_cast<double>(dims_[a])));
    int hi = static_cast<int>(std::clamp(fhi, -1.0, static_cast<double>(dims_[a])));
    lo = std::max(lo, 0);
    hi = std::min(hi, dims_[a] - 1);
    while (lo <= hi && centre(lo) < box.lo[a]) ++lo;
    while (lo > 0 && centre(lo - 1) >= box.lo[a]) --lo;
    while (hi >= lo && centre(hi) > box.hi[a]) --hi;
    while (hi + 1 < dims_[a] && centre(hi + 1) <= box.hi[a]) ++hi;
    if (lo > hi) return;
    lo_idx[a] = lo;
    hi_idx[a] = hi;
  }
  const auto value = static_cast<std::uint8_t>(c);
  for (int k = lo_idx[2]; k <= hi_idx[2]; ++k) {
    for (int j = lo_idx[1]; j <= hi_idx[1]; ++j) {
      std::uint8_t* row = cells_.data() + Index(0, j, k);
      std::fill(row + lo_idx[0], row + hi_idx[0] + 1, value);
    }
  }
}

std::size_t OccupancyGrid::Count(Cell c) const {
  const auto value = static_cast<std::uint8_t>(c);
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), value));
}

std::uint64_t OccupancyGrid::Checksum() const {
  // Little-endian byte order, so the checksum is the same on every platform.
  Fnv1a h;
  for (int a = 0; a < 3; ++a) h.AddLittleEndian(static_cast<std::uint32_t>(dims_[a]), 4);
  for (int a = 0; a < 3; ++a) h.AddLittleEndian(std::bit_cast<std::uint64_t>(origin_[a]), 8);
  h.AddLittleEndian(std::bit_cast<std::uint64_t>(res_), 8);
  for (const std::uint8_t c : cells_) h.AddByte(c);
  return h.value();
}

OccupancyGrid DilateForRobot(const OccupancyGrid& grid, double robot_radius) {
  if (!std::isfinite(robot_radius) || robot_radius < 0.0) {
    throw Error("DilateForRobot: robot radius must be finite and >= 0, got " +
                std::to_string(robot_radius));
  }
  OccupancyGrid out(grid.dims(), grid.origin(), grid.resolution(), Cell::kFree);
  const Index3& dims = grid.dims();
  Mask blocked(grid.size());
  for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = grid.IsBlocked(i) ? 1 : 0;

  // Rule: voxel v is blocked iff some blocked voxel u has cube distance < r - 1e-12, where the
  // per-axis gap for index offset d is max(0, |d| - 1) * res. The 1e-12 keeps cubes at exactly
  // distance r (float noise included) free: their points are all >= r from the obstacle.
  // With gaps g = max(0,|d|-1), the offset set is the 3x3x3 box (g = 0) Minkowski-summed with
  // the discrete ball B = {g : res*|g| < r'}. So: one separable box pass, then B as a union of
  // z-columns of half-height h(gx, gy), each an xy shift of a z-dilated mask.
  const double limit = robot_radius - 1e-12;
  const double res = grid.resolution();
  const auto in_ball = [&](int a, int b, int c) {
    return res * std::sqrt(static_cast<double>(a * a + b * b + c * c)) < limit;
  };
  Mask result;
  if (!in_ball(0, 0, 0)) {
    result = std::move(blocked);  // r ~ 0: only the obstacles themselves
  } else {
    const Mask box = DilateBox1(blocked, dims);
    const int reach = static_cast<int>(std::ceil(robot_radius / res)) + 1;
    // Half-height per xy gap (-1: column absent). B is downward closed, so scan c upwards.
    std::vector<int> height(static_cast<std::size_t>(reach) * reach, -1);
    for (int a = 0; a < reach; ++a) {
      for (int b = 0; b < reach; ++b) {
        int c = -1;
        while (c + 1 <= reach && in_ball(a, b, c + 1)) ++c;
        height[static_cast<std::size_t>(a) * reach + b] = c;
      }
    }
    result.assign(box.size(), 0);
    const int max_h = *std::max_element(height.begin(), height.end());
    for (int h = 0; h <= max_h; ++h) {
      bool used = false;
      for (const int v : height) used = used || v == h;
      if (!used) continue;
      const Mask column = DilateAxis(box, dims, 2, h);
      for (int a = 0; a < reach; ++a) {
        for (int b = 0; b < reach; ++b) {
          if (height[static_cast<std::size_t>(a) * reach + b] != h) continue;
          // The four sign combinations of (a, b), each once.
          for (const int sa : {1, -1}) {
            if (a == 0 && sa < 0) continue;
            for (const int sb : {1, -1}) {
              if (b == 0 && sb < 0) continue;
              OrShiftedXy(column, dims, sa * a, sb * b, result);
            }
          }
        }
      }
    }
  }
  for (std::size_t i = 0; i < result.size(); ++i) {
    if (result[i]) out.set(i, Cell::kOccupied);
  }
  return out;
}

std::vector<std::uint32_t> SurfaceVoxels(const OccupancyGrid& grid) {
  Mask free(grid.size());
  for (std::size_t i = 0; i < free.size(); ++i) free[i] = grid.IsBlocked(i) ? 0 : 1;
  // A blocked voxel is on the surface iff the 26-neighbourhood dilation of free reaches it.
  const Mask near_free = DilateBox1(free, grid.dims());
  std::vector<std::uint32_t> surface;
  for (std::size_t i = 0; i < free.size(); ++i) {
    if (!free[i] && near_free[i]) surface.push_back(static_cast<std::uint32_t>(i));
  }
  return surface;
}

FreeComponents ComputeFreeComponents(const OccupancyGrid& grid) {
  FreeComponents fc;
  fc.label.assign(grid.size(), -1);
  const Index3& dims = grid.dims();
  const std::ptrdiff_t nx = dims.x();
  const std::ptrdiff_t nxy = nx * dims.y();
  std::vector<std::uint32_t> queue;
  for (std::size_t seed = 0; seed < grid.size(); ++seed) {
    if (grid.IsBlocked(seed) || fc.label[seed] >= 0) continue;
    const auto id = static_cast<std::int32_t>(fc.sizes.size());
    queue.clear();
    queue.push_back(static_cast<std::uint32_t>(seed));
    fc.label[seed] = id;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t idx = queue[head];
      const Index3 v = grid.Unindex(idx);
      const auto visit = [&](bool inside, std::ptrdiff_t step) {
        if (!inside) return;
        const auto n = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(idx) + step);
        if (grid.IsBlocked(n) || fc.label[n] >= 0) return;
        fc.label[n] = id;
        queue.push_back(static_cast<std::uint32_t>(n));
      };
      visit(v.x() > 0, -1);
      visit(v.x() + 1 < dims.x(), 1);
      visit(v.y() > 0, -nx);
      visit(v.y() + 1 < dims.y(), nx);
      visit(v.z() > 0, -nxy);
      visit(v.z() + 1 < dims.z(), nxy);
    }
    fc.sizes.push_back(queue.size());
  }
  return fc;
}

}  // namespace dfsr
