#include "dfsr/bench/unavoidable_collision.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "dfsr/bench/navigation.hpp"
#include "dfsr/bench/straight_escape.hpp"

namespace dfsr::bench {
namespace {

// Distance from p to an axis-aligned box (0 inside).
double DistanceToAabb(const Aabb& b, const Vec3& p) {
  return (p - p.cwiseMax(b.lo).cwiseMin(b.hi)).norm();
}

// Index offsets (di, dj, dk) of the cells whose box-to-box distance from a cell of edge h is
// at most `reach`: the per-axis gap of an offset d is max(0, |d| - 1)·h.
std::vector<std::array<int, 3>> Offsets(double h, double reach) {
  const int n = 1 + static_cast<int>(std::floor(reach / h + 1e-9));
  std::vector<std::array<int, 3>> out;
  auto gap = [h](int d) { return std::max(0, std::abs(d) - 1) * h; };
  for (int k = -n; k <= n; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const double g = std::sqrt(gap(i) * gap(i) + gap(j) * gap(j) + gap(k) * gap(k));
        if (g <= reach * (1 + 1e-12) + 1e-12) out.push_back({i, j, k});  // Relaxing is sound.
      }
  return out;
}

}  // namespace

bool CertifyUnavoidable(const ContactGeometry& geometry, const Vec3& p0, double t0, double tc,
                        const UnavoidableCollisionOptions& o) {
  if (geometry.map == nullptr) throw Error("unavoidable collision: no map");
  if (!(geometry.robot_radius > 0) || !(geometry.max_speed > 0) ||
      !std::isfinite(geometry.max_speed))
    throw Error("unavoidable collision: robot radius and speed must be positive and finite");
  if (!(o.cell_m > 0) || !(o.step_s > 0) || o.anchor_every < 1 || !(o.margin_m >= 0) ||
      !(o.horizon_s >= 0) || !std::isfinite(o.horizon_s))
    throw Error(
        "unavoidable collision: cell_m, step_s, anchor_every must be positive, horizon_s and "
        "margin_m finite and >= 0");
  if (!std::isfinite(t0) || !std::isfinite(tc) || tc < t0)
    throw Error("unavoidable collision: need finite t0 <= tc");
  const double t_end = tc + o.horizon_s;
  const OccupancyGrid& map = *geometry.map;
  if (!map.bounds().Contains(p0)) return false;  // In contact already: no claim.
  const double r = geometry.robot_radius, v = geometry.max_speed, inside = r - o.margin_m;
  const int split = std::max(1, static_cast<int>(std::lround(map.resolution() / o.cell_m)));
  const double h = map.resolution() / split;
  const int steps = std::max(1, static_cast<int>(std::ceil((t_end - t0) / o.step_s - 1e-9)));
  const double dt = (t_end - t0) / steps;
  if (!(dt > 0)) return false;

  // The window: cells (map voxels split `split` ways) within v·(t_end - t0) + h of p0, in the
  // map (leaving it is contact).
  const Vec3 origin = map.origin();
  const double radius = v * (t_end - t0) + h;
  std::array<int, 3> lo{}, dims{};
  for (int a = 0; a < 3; ++a) {
    const int total = map.dims()[a] * split;
    const int l = std::max(0, static_cast<int>(std::floor((p0[a] - radius - origin[a]) / h)));
    const int u =
        std::min(total - 1, static_cast<int>(std::floor((p0[a] + radius - origin[a]) / h)));
    lo[static_cast<std::size_t>(a)] = l;
    dims[static_cast<std::size_t>(a)] = u - l + 1;
    if (u < l) return false;
  }
  const std::size_t cells = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  auto index = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
  };
  auto cell_box = [&](int i, int j, int k) {
    const Vec3 a = origin + Vec3(lo[0] + i, lo[1] + j, lo[2] + k) * h;
    return Aabb{a, a + Vec3::Constant(h)};
  };
  auto corners = [](const Aabb& b) {
    std::array<Vec3, 8> c;
    for (int q = 0; q < 8; ++q)
      c[static_cast<std::size_t>(q)] =
          Vec3((q & 1) ? b.hi.x() : b.lo.x(), (q & 2) ? b.hi.y() : b.lo.y(),
               (q & 4) ? b.hi.z() : b.lo.z());
    return c;
  };
  // Static contact per cell (cached: the map does not move). 0 unknown, 1 in contact, 2 not.
  std::vector<std::uint8_t> static_hit(cells, 0);
  auto in_static_contact = [&](int i, int j, int k) {
    std::uint8_t& s = static_hit[index(i, j, k)];
    if (s != 0) return s == 1;
    const Aabb b = cell_box(i, j, k);
    const std::array<Vec3, 8> c = corners(b);
    const Vec3 centre = 0.5 * (b.lo + b.hi);
    bool hit = false;
    // A blocked voxel whose neighbourhood holds all corners holds the centre (convexity).
    const Index3 vlo = map.VoxelOf(centre - Vec3::Constant(r));
    const Index3 vhi = map.VoxelOf(centre + Vec3::Constant(r));
    for (int z = std::max(vlo.z(), 0); z <= std::min(vhi.z(), map.dims().z() - 1) && !hit; ++z)
      for (int y = std::max(vlo.y(), 0); y <= std::min(vhi.y(), map.dims().y() - 1) && !hit; ++y)
        for (int x = std::max(vlo.x(), 0); x <= std::min(vhi.x(), map.dims().x() - 1) && !hit;
             ++x) {
          if (!map.IsBlocked(x, y, z)) continue;
          const Aabb vb = map.VoxelBox(x, y, z);
          hit = std::all_of(c.begin(), c.end(),
                            [&](const Vec3& p) { return DistanceToAabb(vb, p) < inside; });
        }
    s = hit ? 1 : 2;
    return hit;
  };
  std::vector<Obb> boxes;
  auto in_box_contact = [&](int i, int j, int k) {
    const Aabb b = cell_box(i, j, k);
    const Vec3 centre = 0.5 * (b.lo + b.hi);
    for (const Obb& box : boxes) {
      if (DistanceToBox(box, centre) >= inside) continue;  // Not all corners (convexity).
      const std::array<Vec3, 8> c = corners(b);
      if (std::all_of(c.begin(), c.end(),
                      [&](const Vec3& p) { return DistanceToBox(box, p) < inside; }))
        return true;
    }
    return false;
  };

  const std::vector<std::array<int, 3>> step_offsets = Offsets(h, v * dt);
  const std::vector<std::array<int, 3>> anchor_offsets = Offsets(h, v * dt * o.anchor_every);
  // Stamps instead of clearing: mark[c] == s means "c is in the set made at stamp s".
  std::vector<std::uint32_t> seen(cells, 0), anchor(cells, 0);
  std::uint32_t anchor_stamp = 0;
  std::vector<std::size_t> current, next;
  std::array<int, 3> start{};
  for (int a = 0; a < 3; ++a) {
    const int g = static_cast<int>(std::floor((p0[a] - origin[a]) / h));
    start[static_cast<std::size_t>(a)] =
        std::clamp(g - lo[static_cast<std::size_t>(a)], 0, dims[static_cast<std::size_t>(a)] - 1);
  }
  current.push_back(index(start[0], start[1], start[2]));
  std::size_t visits = 0;
  auto unindex = [&](std::size_t c) {
    const int i = static_cast<int>(c % static_cast<std::size_t>(dims[0]));
    const int j = static_cast<int>((c / static_cast<std::size_t>(dims[0])) % dims[1]);
    const int k = static_cast<int>(c / (static_cast<std::size_t>(dims[0]) * dims[1]));
    return std::array<int, 3>{i, j, k};
  };
  for (int step = 1; step <= steps; ++step) {
    if (step % o.anchor_every == 1 || o.anchor_every == 1) {
      // The long-reach bound for step + anchor_every - 1 from the set at step - 1.
      ++anchor_stamp;
      for (std::size_t c : current) {
        const std::array<int, 3> q = unindex(c);
        for (const std::array<int, 3>& d : anchor_offsets) {
          const int i = q[0] + d[0], j = q[1] + d[1], k = q[2] + d[2];
          if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2]) continue;
          anchor[index(i, j, k)] = anchor_stamp;
        }
        visits += anchor_offsets.size();
      }
    }
    const bool anchored = (step % o.anchor_every == 0);
    const double t = t0 + step * dt;
    const double ball = v * (t - t0) * (1 + 1e-12) + 1e-12;
    geometry.boxes_at(t, boxes);
    next.clear();
    for (std::size_t c : current) {
      const std::array<int, 3> q = unindex(c);
      for (const std::array<int, 3>& d : step_offsets) {
        const int i = q[0] + d[0], j = q[1] + d[1], k = q[2] + d[2];
        if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2]) continue;
        const std::size_t n = index(i, j, k);
        if (seen[n] == static_cast<std::uint32_t>(step)) continue;
        seen[n] = static_cast<std::uint32_t>(step);
        if (anchored && anchor[n] != anchor_stamp) continue;
        if (DistanceToAabb(cell_box(i, j, k), p0) > ball) continue;
        if (in_static_contact(i, j, k) || in_box_contact(i, j, k)) continue;
        next.push_back(n);
      }
      visits += step_offsets.size();
    }
    if (next.empty()) return true;
    if (visits > o.max_cell_visits) return false;
    std::swap(current, next);
  }
  return false;
}

double UnavoidableFrom(const ContactGeometry& geometry,
                       const std::function<Vec3(double t)>& robot_at, double tc,
                       const UnavoidableCollisionOptions& options) {
  double best = 0.0;
  for (double T : options.ladder_s) {
    if (T > tc + 1e-9) break;  // Before the flight's start.
    const double t0 = std::max(0.0, tc - T);
    if (!CertifyUnavoidable(geometry, robot_at(t0), t0, tc, options)) break;
    best = T;
  }
  return best;
}

double EscapableFrom(const std::function<bool(const Vec3& p, double t)>& in_contact,
                     double max_speed, double max_acceleration,
                     const std::function<RobotState(double t)>& robot_at, double tc,
                     const UnavoidableCollisionOptions& options, int directions) {
  if (!(max_speed > 0) || !(max_acceleration > 0))
    throw Error("escape search: speed and acceleration limits must be positive");
  const std::vector<Vec3> dirs = FibonacciDirections(directions);
  for (double T : options.ladder_s) {
    if (T > tc + 1e-9) break;
    const double t0 = std::max(0.0, tc - T), t_end = tc + options.horizon_s;
    const RobotState s0 = robot_at(t0);
    if (!s0.position.allFinite() || !s0.velocity.allFinite()) continue;
    const int steps =
        std::max(1, static_cast<int>(std::ceil((t_end - t0) / options.step_s - 1e-9)));
    for (const Vec3& d : dirs) {
      const StraightEscape e =
          StraightEscape::Toward(s0.position, s0.velocity, d, max_speed, max_acceleration);
      if (e.ClearSteps(in_contact, t0, t_end, steps) == steps) return T;
    }
  }
  return 0.0;
}

}  // namespace dfsr::bench
