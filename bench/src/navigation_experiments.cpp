#include "dfsr/bench/navigation_experiments.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "dfsr/geometry/rng.hpp"

namespace dfsr::bench {
namespace {

// A free c-space voxel centre that a leaf of the (obstacle-free) roadmap holds.
Vec3 RandomFreePoint(NavigationWorld& world, Rng& rng) {
  const OccupancyGrid& g = world.cspace().grid;
  for (int tries = 0; tries < 100000; ++tries) {
    const int i = static_cast<int>(rng.Below(static_cast<std::uint64_t>(g.dims().x())));
    const int j = static_cast<int>(rng.Below(static_cast<std::uint64_t>(g.dims().y())));
    const int k = static_cast<int>(rng.Below(static_cast<std::uint64_t>(g.dims().z())));
    if (g.IsBlocked(i, j, k)) continue;
    const Vec3 p = g.VoxelCenter(i, j, k);
    if (planning::LocateLeaf(world.roadmap(), p) != kNoNode) return p;
  }
  throw Error("navigate: no free point found in the roadmap of '" + world.scenario().name + "'");
}

// p is farther than the robot radius and 5 cm (motion between the 10 ms samples: obstacles
// move at most 2 m/s) from every moving obstacle over the first kPairClearanceS of a flight
// whose obstacles start at time offset t0.
bool ClearOfMovingObstacles(const datasets::Scenario& sc, const Vec3& p, double t0) {
  const int samples = static_cast<int>(std::ceil(kPairClearanceS / 0.01));
  for (const datasets::DynamicObstacle& d : sc.obstacles)
    for (int k = 0; k <= samples; ++k)
      if (DistanceToBox(d.PoseAt(t0 + kPairClearanceS * k / samples), p) <= sc.robot_radius + 0.05)
        return false;
  return true;
}

}  // namespace

Trial RunBlockedPath(NavigationWorld& world, std::uint64_t seed, double min_distance,
                     const Vec3& half, bool keep_track) {
  Rng rng(HashCombine(seed, 0xB10CULL));
  for (int draw = 0; draw < 200; ++draw) {
    const Vec3 s = RandomFreePoint(world, rng), g = RandomFreePoint(world, rng);
    if ((g - s).norm() < min_distance) continue;
    const planning::Corridor c = world.PlanStatic(s, g);
    if (!c.ok() || c.waypoints.size() < 3) continue;
    // The middle of the door polyline, and a direction across it (horizontal).
    double half_len = 0.5 * c.length;
    Vec3 mid = c.waypoints.front(), along = Vec3::UnitX();
    for (std::size_t i = 0; i + 1 < c.waypoints.size(); ++i) {
      const Vec3 seg = c.waypoints[i + 1] - c.waypoints[i];
      if (seg.norm() >= half_len) {
        along = seg.normalized();
        mid = c.waypoints[i] + half_len * along;
        break;
      }
      half_len -= seg.norm();
    }
    Vec3 across = Vec3::UnitZ().cross(along);
    if (across.norm() < 1e-6) across = Vec3::UnitX();
    across.normalize();
    static thread_local datasets::DynamicObstacle blocker;
    blocker.kind = "blocker";
    blocker.half = half;
    blocker.waypoints = {mid + 3.0 * across, mid};
    blocker.speed = 1.0;
    FlightObstacle o;
    o.motion = &blocker;
    o.stop_after = 3.0;  // 3 m at 1 m/s: parked on the corridor after 3 s.
    Trial t;
    t.experiment = "blocked";
    t.start = s;
    t.goal = g;
    t.flight = world.Fly(s, g, {o}, keep_track);
    return t;
  }
  throw Error("navigate: no start-goal pair for the blocked-path case on '" +
              world.scenario().name + "'");
}

std::vector<RandomPair> DrawRandomPairs(NavigationWorld& world, int count, std::uint64_t seed,
                                        double min_distance) {
  Rng rng(HashCombine(seed, 0x7A1ULL));
  const datasets::Scenario& sc = world.scenario();
  std::vector<RandomPair> out;
  int draws = 0;
  while (static_cast<int>(out.size()) < count) {
    if (++draws > 100 * count + 100)
      throw Error("navigate: too few plannable start-goal pairs on '" + sc.name + "'");
    const Vec3 s = RandomFreePoint(world, rng), g = RandomFreePoint(world, rng);
    if ((g - s).norm() < min_distance) continue;
    if (!std::isfinite(world.ShortestFreePath(s, g, {}))) continue;
    // A pair the roadmap itself does not join (its coverage is not complete) tests the
    // roadmap's construction, not flying through it: drawn again, as the blocked case does.
    if (!world.PlanStatic(s, g).ok()) continue;
    RandomPair pair;
    pair.index = static_cast<int>(out.size());
    pair.start = s;
    pair.goal = g;
    pair.t0 = rng.Uniform(0.0, 60.0);
    // Drawn again (the offset too) when a moving obstacle covers the start or the goal at
    // take-off; pairs are accepted in draw order, so the first N do not depend on the count.
    if (!ClearOfMovingObstacles(sc, s, pair.t0) || !ClearOfMovingObstacles(sc, g, pair.t0))
      continue;
    out.push_back(pair);
  }
  return out;
}

Trial FlyRandomPair(NavigationWorld& world, const RandomPair& pair, bool keep_track) {
  std::vector<FlightObstacle> obs;
  for (const datasets::DynamicObstacle& d : world.scenario().obstacles) {
    FlightObstacle o;
    o.motion = &d;
    o.t0 = pair.t0;
    obs.push_back(o);
  }
  Trial t;
  t.experiment = "random";
  t.index = pair.index;
  t.start = pair.start;
  t.goal = pair.goal;
  t.flight = world.Fly(pair.start, pair.goal, obs, keep_track);
  return t;
}

std::vector<Trial> RunRandomTrials(NavigationWorld& world, int count, std::uint64_t seed,
                                   double min_distance) {
  std::vector<Trial> out;
  for (const RandomPair& pair : DrawRandomPairs(world, count, seed, min_distance))
    out.push_back(FlyRandomPair(world, pair));
  return out;
}

}  // namespace dfsr::bench
