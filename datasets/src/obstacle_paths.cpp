// Waypoint picking by rejection sampling against the occupancy grid.
#include "obstacle_paths.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace dfsr::datasets {
namespace {

class PathPicker {
 public:
  PathPicker(const OccupancyGrid& map, const PathSpec& spec, Rng& rng)
      : map_(map), spec_(spec), rng_(rng) {
    const double r = std::sqrt(spec.half.x() * spec.half.x() + spec.half.y() * spec.half.y());
    extent_ = Vec3(r, r, spec.half.z());
    if (spec.on_ground) ground_z_ = FloorLevel() + spec.half.z();
  }

  std::vector<Vec3> Pick() {
    std::vector<Vec3> wp{First()};
    for (int w = 1; w < spec_.waypoints; ++w) {
      const bool closing = w + 1 == spec_.waypoints;
      Vec3 best = wp.back();
      long best_cost = std::numeric_limits<long>::max();
      for (int t = 0; t < spec_.tries && best_cost > 0; ++t) {
        // Alternate local and map-wide candidates: local legs keep loops compact; map-wide
        // ones find the free space of narrow maps (a corridor) where most directions fail.
        const Vec3 c = t % 2 == 0 ? Near(wp.back()) : Anywhere();
        if ((c - wp.back()).head<2>().norm() < spec_.min_leg || !BoxFree(c)) continue;
        long cost = LegCost(wp.back(), c, best_cost);
        if (closing && cost < best_cost) cost += LegCost(c, wp.front(), best_cost - cost);
        if (cost < best_cost) {
          best_cost = cost;
          best = c;
        }
      }
      if (best_cost == std::numeric_limits<long>::max()) continue;  // no free candidate
      wp.push_back(best);
    }
    return wp;
  }

 private:
  /// Bottom of the most common lowest free layer over all columns (m).
  double FloorLevel() const {
    const Index3& d = map_.dims();
    std::vector<long> hist(static_cast<std::size_t>(d.z()), 0);
    for (int j = 0; j < d.y(); ++j) {
      for (int i = 0; i < d.x(); ++i) {
        for (int k = 0; k < d.z(); ++k) {
          if (!map_.IsBlocked(i, j, k)) {
            ++hist[static_cast<std::size_t>(k)];
            break;
          }
        }
      }
    }
    const auto k = std::max_element(hist.begin(), hist.end()) - hist.begin();
    return map_.origin().z() + map_.resolution() * static_cast<double>(k);
  }

  double Z() {
    if (spec_.on_ground) return ground_z_;
    const Aabb b = map_.bounds();
    const double margin = extent_.z() + map_.resolution();
    return b.Center().z() + (b.Size().z() / 2 - margin) * rng_.Uniform(-1.0, 1.0);
  }

  Vec3 Anywhere() {
    const Aabb b = map_.bounds();
    return {rng_.Uniform(b.lo.x(), b.hi.x()), rng_.Uniform(b.lo.y(), b.hi.y()), Z()};
  }

  Vec3 First() {
    for (int t = 0; t < 100 * spec_.tries; ++t) {
      const Vec3 c = Anywhere();
      if (BoxFree(c)) return c;
    }
    throw Error("dynamic obstacle: no free place for a box of half-extents (" +
                std::to_string(spec_.half.x()) + ", " + std::to_string(spec_.half.y()) + ", " +
                std::to_string(spec_.half.z()) + ") m in the map");
  }

  /// A point min_leg..max_leg away horizontally, in a uniform direction (rejection in the
  /// unit disc: no trig).
  Vec3 Near(const Vec3& from) {
    double u = 0.0;
    double v = 0.0;
    double n2 = 0.0;
    do {
      u = rng_.Uniform(-1.0, 1.0);
      v = rng_.Uniform(-1.0, 1.0);
      n2 = u * u + v * v;
    } while (n2 > 1.0 || n2 < 1e-4);
    const double len = rng_.Uniform(spec_.min_leg, spec_.max_leg) / std::sqrt(n2);
    return {from.x() + u * len, from.y() + v * len, Z()};
  }

  /// Every voxel meeting the (slightly shrunk) yaw-agnostic box is free and inside the map.
  bool BoxFree(const Vec3& c) const {
    const Vec3 shrink = Vec3::Constant(1e-6);
    const Index3 lo = map_.VoxelOf(c - extent_ + shrink);
    const Index3 hi = map_.VoxelOf(c + extent_ - shrink);
    if (!map_.InBounds(lo.x(), lo.y(), lo.z()) || !map_.InBounds(hi.x(), hi.y(), hi.z())) {
      return false;
    }
    for (int k = lo.z(); k <= hi.z(); ++k) {
      for (int j = lo.y(); j <= hi.y(); ++j) {
        for (int i = lo.x(); i <= hi.x(); ++i) {
          if (map_.IsBlocked(i, j, k)) return false;
        }
      }
    }
    return true;
  }

  /// Blocked samples along a -> b (every half voxel), stopping once `limit` is reached.
  long LegCost(const Vec3& a, const Vec3& b, long limit) const {
    const double len = (b - a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * map_.resolution()))));
    long cost = 0;
    for (int s = 1; s < steps && cost < limit; ++s) {
      if (!BoxFree(a + (b - a) * (static_cast<double>(s) / steps))) ++cost;
    }
    return cost;
  }

  const OccupancyGrid& map_;
  const PathSpec& spec_;
  Rng& rng_;
  Vec3 extent_;
  double ground_z_ = 0.0;
};

}  // namespace

std::vector<Vec3> PickWaypoints(const OccupancyGrid& map, const PathSpec& spec, Rng& rng) {
  if (spec.waypoints < 1 || spec.tries < 1 || !(spec.min_leg > 0.0) ||
      !(spec.max_leg >= spec.min_leg) || !AllFinite(spec.half) ||
      (spec.half.array() <= 0.0).any()) {
    throw Error("dynamic obstacle: bad path spec");
  }
  return PathPicker(map, spec, rng).Pick();
}

}  // namespace dfsr::datasets
