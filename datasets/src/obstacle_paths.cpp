// Waypoint picking by rejection sampling against the occupancy grid.
#include "obstacle_paths.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>

namespace dfsr::datasets {
namespace {

class PathPicker {
 public:
  PathPicker(const OccupancyGrid& map, const PathSpec& spec, Rng& rng)
      : map_(map), spec_(spec), rng_(rng) {
    const double r = std::sqrt(spec.half.x() * spec.half.x() + spec.half.y() * spec.half.y());
    extent_ = Vec3(r, r, spec.half.z());
  }

  std::vector<Vec3> Pick() {
    if (!spec_.on_ground) {
      if (auto wp = PickHere()) return *wp;
      Refuse("");
    }
    // The most common floor level first (the only one the built-in scenarios ever need), then
    // the others: a map whose dominant level is too low for the box (a mezzanine, a table top)
    // still has room where its floor has.
    const std::vector<int> levels = FloorLevels();
    for (const int k : levels) {
      ground_z_ = map_.origin().z() + map_.resolution() * k + spec_.half.z();
      if (ground_z_ + extent_.z() > map_.bounds().hi.z()) continue;  // the box sticks out
      if (auto wp = PickHere()) return *wp;
    }
    std::ostringstream s;
    s << " standing on any of its " << levels.size() << " floor levels";
    Refuse(s.str());
  }

 private:
  [[noreturn]] void Refuse(const std::string& how) const {
    std::ostringstream s;
    s << "dynamic obstacle: no free " << (found_place_ ? "path" : "place") << " for a box of "
      << "half-extents (" << spec_.half.x() << ", " << spec_.half.y() << ", " << spec_.half.z()
      << ") m in " << spec_.where << how;
    if (found_place_) {
      s << ": the box fits, but no leg of " << spec_.min_leg << " m or more is free of "
        << "occupied and unknown voxels after " << attempts_ << " candidates";
    } else if (attempts_ > 0) {
      s << " after " << attempts_ << " tries";
    } else {
      s << " (it is taller than the map above each of them)";
    }
    s << " (a smaller or fewer obstacles, flying ones, or a larger map may fit)";
    throw Error(s.str());
  }

  /// The waypoints at the current level (ground_z_), or none if the box finds no place.
  std::optional<std::vector<Vec3>> PickHere() {
    return spec_.free_legs ? PickFreeLoop() : PickFreestLoop();
  }

  /// The built-in scenarios' loop: the freest candidate leg per waypoint.
  std::optional<std::vector<Vec3>> PickFreestLoop() {
    const std::optional<Vec3> first = First();
    if (!first) return std::nullopt;
    std::vector<Vec3> wp{*first};
    for (int w = 1; w < spec_.waypoints; ++w) {
      const bool closing = w + 1 == spec_.waypoints;
      Vec3 best = wp.back();
      long best_cost = std::numeric_limits<long>::max();
      for (int t = 0; t < spec_.tries && best_cost > 0; ++t) {
        // Alternate local and map-wide candidates: local legs keep loops compact; map-wide
        // ones find the free space of narrow maps (a corridor) where most directions fail.
        const Vec3 c = Candidate(t, wp.back());
        if ((c - wp.back()).head<2>().norm() < spec_.min_leg || !BoxFree(c, extent_)) continue;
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

  /// A loop whose every leg sweeps free voxels only; none if no first waypoint of
  /// spec_.restarts has a free leg.
  std::optional<std::vector<Vec3>> PickFreeLoop() {
    for (int r = 0; r < spec_.restarts; ++r) {
      const std::optional<Vec3> first = First();
      if (!first) return std::nullopt;
      found_place_ = true;
      std::vector<Vec3> wp{*first};
      for (int w = 1; w < spec_.waypoints; ++w) {
        for (int t = 0; t < spec_.tries; ++t) {
          ++attempts_;
          // Towards the candidate as far as the sweep stays free: cluttered maps (a scan with
          // unknown gaps) have few long free legs, but many that end short of a target.
          const Vec3 c = Reach(wp.back(), Candidate(t, wp.back()));
          if ((c - wp.back()).head<2>().norm() < spec_.min_leg) continue;
          wp.push_back(c);
          break;
        }
      }
      // Close the loop: drop the last waypoints until the way back is free (A -> B -> A is,
      // since A -> B is).
      while (wp.size() > 2 && !LegFree(wp.back(), wp.front())) wp.pop_back();
      if (wp.size() >= 2) return wp;
    }
    return std::nullopt;
  }

  Vec3 Candidate(int t, const Vec3& from) { return t % 2 == 0 ? Near(from) : Anywhere(); }

  /// Levels k whose bottom is the lowest free layer of some column, the most common first
  /// (ties: the lower first).
  std::vector<int> FloorLevels() const {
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
    std::vector<int> levels(hist.size());
    std::iota(levels.begin(), levels.end(), 0);
    std::stable_sort(levels.begin(), levels.end(), [&hist](int a, int b) {
      return hist[static_cast<std::size_t>(a)] > hist[static_cast<std::size_t>(b)];
    });
    while (!levels.empty() && hist[static_cast<std::size_t>(levels.back())] == 0) levels.pop_back();
    return levels;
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

  std::optional<Vec3> First() {
    for (int t = 0; t < 100 * spec_.tries; ++t) {
      ++attempts_;
      const Vec3 c = Anywhere();
      if (BoxFree(c, extent_)) return c;
    }
    return std::nullopt;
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

  /// Every voxel meeting the (slightly shrunk) box c +- extent is free and inside the map.
  bool BoxFree(const Vec3& c, const Vec3& extent) const {
    const Vec3 shrink = Vec3::Constant(1e-6);
    const Index3 lo = map_.VoxelOf(c - extent + shrink);
    const Index3 hi = map_.VoxelOf(c + extent - shrink);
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

  int Steps(const Vec3& a, const Vec3& b) const {
    return std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * map_.resolution()))));
  }

  /// Blocked samples along a -> b (every half voxel), stopping once `limit` is reached.
  long LegCost(const Vec3& a, const Vec3& b, long limit) const {
    const int steps = Steps(a, b);
    long cost = 0;
    for (int s = 1; s < steps && cost < limit; ++s) {
      if (!BoxFree(a + (b - a) * (static_cast<double>(s) / steps), extent_)) ++cost;
    }
    return cost;
  }

  /// The farthest of the half-voxel samples along a -> b that the box reaches from a through
  /// free voxels only (LegFree's hulls); a itself if the first step is blocked.
  Vec3 Reach(const Vec3& a, const Vec3& b) const {
    const int steps = Steps(a, b);
    const Vec3 step = (b - a) / steps;
    const Vec3 extent = extent_ + step.cwiseAbs() / 2;
    for (int s = 0; s < steps; ++s) {
      if (!BoxFree(a + step * (s + 0.5), extent)) return a + step * s;
    }
    return b;
  }

  /// The whole sweep of the box along a -> b is free: per half-voxel step, the box hull of the
  /// step's two end boxes (which contains every box between them) meets free voxels only.
  bool LegFree(const Vec3& a, const Vec3& b) const {
    const int steps = Steps(a, b);
    const Vec3 step = (b - a) / steps;
    const Vec3 extent = extent_ + step.cwiseAbs() / 2;
    for (int s = 0; s < steps; ++s) {
      if (!BoxFree(a + step * (s + 0.5), extent)) return false;
    }
    return true;
  }

  const OccupancyGrid& map_;
  const PathSpec& spec_;
  Rng& rng_;
  Vec3 extent_;
  double ground_z_ = 0.0;
  bool found_place_ = false;  ///< Some first waypoint fitted (the refusal says which failed).
  long attempts_ = 0;         ///< Candidate positions drawn, for the refusal.
};

}  // namespace

std::vector<Vec3> PickWaypoints(const OccupancyGrid& map, const PathSpec& spec, Rng& rng) {
  if (spec.waypoints < 1 || spec.tries < 1 || spec.restarts < 1 || !(spec.min_leg > 0.0) ||
      !(spec.max_leg >= spec.min_leg) || !AllFinite(spec.half) ||
      (spec.half.array() <= 0.0).any()) {
    throw Error("dynamic obstacle: bad path spec");
  }
  return PathPicker(map, spec, rng).Pick();
}

}  // namespace dfsr::datasets
