// A scenario: map, robot radius, dynamic obstacles and their motion, tick rate, duration.
// Everything is generated deterministically from the seed with dfsr::Rng.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/occupancy_grid.hpp"

namespace dfsr::datasets {

/// One pose of a replayed track (a row of an obstacle CSV, docs/FORMATS.md), in the grid frame.
struct TrackPose {
  double t = 0.0;  ///< s from the start of the run.
  Vec3 center = Vec3::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< Unit.
  Vec3 half = Vec3::Constant(0.5);                               ///< Half-extents (m), > 0.
};

/// One dynamic obstacle: a box that moves between waypoints at constant speed, yaw along the
/// motion, or (when `track` is given) replays timed poses. PoseAt(t) is a pure function of
/// time, so motion is reproducible.
struct DynamicObstacle {
  std::string kind;  ///< "pillar", "vehicle", "person", "box" (map runs), "track" (replayed).
  Vec3 half = Vec3::Constant(0.5);
  std::vector<Vec3> waypoints;  ///< Visited in order, then looped back to the first.
  double speed = 1.0;           ///< m/s.
  /// Replayed motion, in time order (strictly increasing t, at least two poses): the obstacle
  /// is in the scene from the first pose's time to the last's, its centre and half-extents
  /// interpolated linearly and its rotation by normalised linear interpolation of the
  /// quaternions (no trig, so every platform gets the same poses). Empty: waypoints.
  std::vector<TrackPose> track;
  /// Pose at time t >= 0 (s), not inflated; a track holds its first / last pose outside its
  /// time span.
  Obb PoseAt(double t) const;
  /// The pose at t, or none while the obstacle is not in the scene (a track outside its time
  /// span); waypoint obstacles are always in it.
  std::optional<Obb> PlacedAt(double t) const;
};

/// Roadmap settings that belong to a scenario rather than to a configuration: a paper-scale
/// variant meets the paper's polytope and edge counts with them. Unset: the run's own.
struct ScenarioRoadmap {
  /// Polyhedronization target coverage rho_e (PolyhedronizationOptions::target_coverage).
  std::optional<double> target_coverage;
  /// Half-sizes of the local box around each seed (PolyhedronizationOptions::box_half), m.
  std::optional<Vec3> box_half;
};

struct Scenario {
  std::string name;
  std::uint64_t seed = 0;
  OccupancyGrid map;          ///< Occupied / free / unknown, before robot dilation.
  double robot_radius = 0.2;  ///< m.
  double tick_hz = 10.0;
  int ticks = 0;  ///< Duration in ticks.
  std::vector<DynamicObstacle> obstacles;
  std::string description;  ///< One line for reports.
  /// Coverage and local box of this scenario, where it has its own (the paper-scale ones).
  ScenarioRoadmap roadmap;
  /// The options it was made with, as strings (scale, obstacles, ticks, robot_radius, ...):
  /// recorded with every run so sweeps can be grouped by them.
  std::map<std::string, std::string> parameters;
};

struct ScenarioOptions {
  /// Scales the map footprint (x and y) by this factor, < 1 for reduced test maps. 1 = paper.
  /// Must be finite and in (0, 4]. For "real", scale < 1 keeps the central part of the scan
  /// and scale > 1 the whole scan (a scan cannot grow).
  double scale = 1.0;
  /// Overrides the number of ticks if > 0.
  int ticks = 0;
  /// Overrides the number of dynamic obstacles if >= 0.
  int obstacles = -1;
  /// Overrides the robot radius (m) if > 0; must be finite and at most 2 m. 0 = the
  /// scenario's own (0.2 m).
  double robot_radius = 0.0;
  /// Multiplies every dynamic obstacle's speed; finite, in (0, 10]. The waypoints and the
  /// drawn base speeds do not change, so a speed sweep moves the same obstacles faster.
  double obstacle_speed = 1.0;
  /// Path of geb079.bt for "real" (default: Debian's liboctomap-dev location).
  std::string real_map_path;
};

/// Names of the built-in scenarios: "cluster", "sparse", "real", then the paper-scale variants
/// "cluster_paper" and "sparse_paper".
std::vector<std::string> ScenarioNames();

/// The one-line description of a built-in scenario (what `dfsr list-scenarios` prints).
/// Throws dfsr::Error for an unknown name.
std::string ScenarioDescription(const std::string& name);

/// A built-in scenario's own roadmap settings (Scenario::roadmap) without building its map.
/// Throws dfsr::Error for an unknown name.
ScenarioRoadmap ScenarioRoadmapOf(const std::string& name);

/// Builds a built-in scenario. Throws dfsr::Error for an unknown name (listing the valid ones),
/// a bad option, or a missing / malformed map file.
Scenario MakeScenario(const std::string& name, std::uint64_t seed,
                      const ScenarioOptions& options = {});

}  // namespace dfsr::datasets
