// The navigation experiments: the paper's blocked-path case (an obstacle driven onto the
// corridor; the planner must find another way) and random start-goal trials with the
// scenario's own moving obstacles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dfsr/bench/navigation.hpp"

namespace dfsr::bench {

struct Trial {
  std::string experiment;  ///< "blocked" or "random".
  int index = 0;
  Vec3 start = Vec3::Zero(), goal = Vec3::Zero();
  FlightResult flight;
};

/// The blocked-path case: a start and goal at least `min_distance` m apart with a corridor
/// between them (drawn from `seed`), the first plan made without obstacles, then a box (half
/// extents `half`) driven at 1 m/s from 3 m beside the middle of the planned trajectory onto it,
/// where it stays; the scenario's own obstacles are left out. Throws dfsr::Error if no such
/// pair is found in 200 draws.
Trial RunBlockedPath(NavigationWorld& world, std::uint64_t seed, double min_distance = 8.0,
                     const Vec3& half = Vec3(0.6, 0.6, 1.5), bool keep_track = false);

/// A random trial's draw: start, goal and the obstacles' time offset (s).
struct RandomPair {
  int index = 0;
  Vec3 start = Vec3::Zero(), goal = Vec3::Zero();
  double t0 = 0.0;
};

/// A random pair's start and goal lie farther than the robot radius from every moving obstacle
/// of the scenario (its true box) over this long from the flight's start (s): a robot drawn
/// into a box's path at take-off could not avoid it, whatever the planner (2 s: the longest
/// prediction horizon measured, 1 s, and a second to leave).
inline constexpr double kPairClearanceS = 2.0;

/// The pairs RunRandomTrials flies, drawn as it describes (the same for every navigation
/// variant on one roadmap: the roadmap is back in its initial state after every flight).
std::vector<RandomPair> DrawRandomPairs(NavigationWorld& world, int count, std::uint64_t seed,
                                        double min_distance = 5.0);
/// One random trial: the pair flown with the scenario's obstacles from its time offset.
Trial FlyRandomPair(NavigationWorld& world, const RandomPair& pair, bool keep_track = false);

/// `count` random trials: start and goal free c-space voxel centres in leaves, at least
/// `min_distance` m apart, clear of the moving obstacles over the first kPairClearanceS, joined by
/// a free voxel path and by a corridor of the obstacle-free roadmap, the scenario's obstacles
/// moving from a random time offset.
std::vector<Trial> RunRandomTrials(NavigationWorld& world, int count, std::uint64_t seed,
                                   double min_distance = 5.0);

}  // namespace dfsr::bench
