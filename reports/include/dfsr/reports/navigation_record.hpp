// The record of one navigation trial (`dfsr navigate`): one line of navigation.jsonl and one
// row of the results database's navigation tables (reports/schema.sql), with its cell (the
// keys that select what was flown, the navigation seams among them) and its build context.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dfsr/reports/run_record.hpp"

namespace dfsr::reports {

/// One replan of a flight: the roadmap update of its tick, search and trajectory (ms) and its
/// QP's work.
struct NavigationReplan {
  double update_ms = 0.0, search_ms = 0.0, trajectory_ms = 0.0;
  long long qp_iterations = 0, qp_attempts = 0;
  double latency_ms() const { return update_ms + search_ms + trajectory_ms; }
};

using Point3 = std::array<double, 3>;

/// An oriented box: centre, half extents, rotation (row-major; columns are the box axes).
struct SnapshotBox {
  Point3 center{}, half{};
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

/// One snapshot of a flight's plan (bench/flight_pictures.hpp's FlightSnapshot): the
/// corridor's polytopes as rows (n_x, n_y, n_z, d: n·x <= d), the trajectory sampled, the door
/// polyline, the robot and the obstacles (true and as placed, inflated) at that time.
struct NavigationSnapshot {
  int event = 0;
  std::string role;    ///< "plan", "before" or "after".
  std::string reason;  ///< Why its event was kept.
  double time_s = 0.0;
  Point3 robot{};
  std::vector<std::vector<std::array<double, 4>>> corridor;
  std::vector<Point3> trajectory, doors;
  std::vector<SnapshotBox> obstacles, inflated;
};

/// Occupied map voxels near flight height, projected onto x-y (FlightMapSlice).
struct NavigationMapSlice {
  double x0 = 0.0, y0 = 0.0, resolution = 0.1, z_lo = 0.0, z_hi = 0.0;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> occupied;  ///< nx * ny, row-major from y0 up.
};

/// What a trial keeps for its pictures (empty: none kept).
struct NavigationPictures {
  std::vector<Point3> track;  ///< Flown positions at 10 Hz.
  NavigationMapSlice map;
  std::vector<NavigationSnapshot> snapshots;
  bool empty() const { return snapshots.empty(); }
};

/// The pictures as JSON text ({"track", "map", "snapshots"}), coordinates rounded to 0.1 mm
/// and row coefficients to 1e-7 (pictures need no more); the map's cells run-length coded.
std::string PicturesToJson(const NavigationPictures& pictures);
/// Inverse of PicturesToJson. Throws dfsr::Error naming the bad key or value.
NavigationPictures PicturesFromJson(const std::string& text);
/// The parts of PicturesToJson, as the results database stores them (one row per snapshot).
std::string SnapshotToJson(const NavigationSnapshot& snapshot);
NavigationSnapshot SnapshotFromJson(const std::string& text);
std::string TrackToJson(const std::vector<Point3>& track);
std::vector<Point3> TrackFromJson(const std::string& text);
std::string MapSliceToJson(const NavigationMapSlice& map);
NavigationMapSlice MapSliceFromJson(const std::string& text);

/// One collision episode of a flight at its first sample (bench/collision_cause.hpp).
struct NavigationCollision {
  double t = 0.0;
  std::string cause;
  int obstacle = -1;  ///< -1: the static map.
  std::array<double, 3> position{}, velocity{};
  double since_tick_s = 0.0, since_replan_s = 0.0;  ///< since_replan_s NaN: no plan yet.
  double closing_speed = 0.0, obstacle_normal_speed = 0.0, robot_normal_speed = 0.0;
  bool in_roadmap_leaf = false, in_corridor = false, holding = false, covered_at_tick = false;
  /// s: certified unavoidable from this far back (bench/unavoidable_collision.hpp); 0: not
  /// certified; NaN: not computed (records and databases written before session 19).
  double unavoidable_from_s = 0.0;
};

/// True for every collision cause (bench/collision_cause.hpp's names) but the obstacle's
/// ("obstacle_overtook_robot") and the trial's ("start_in_collision"): the one rule of what
/// counts against the navigation stack (bench::CausedByNavigation reads it).
bool CausedByNavigation(const std::string& cause);

struct NavigationTrialRecord {
  std::string cell = "{}";  ///< The cell as canonical JSON.
  std::string cell_key;     ///< CellKeyOf(cell).
  RunContext context;
  // The cell's keys, as columns.
  std::string scenario, config, experiment, search, linear_solver;
  long long seed = 0;
  double prediction_s = 0.0;
  bool warm_start = true;
  std::string replan_trigger = "corridor_changed";  ///< Cell key only when not this.
  bool tick_margin = false;                         ///< Cell key only when on.
  bool evade = false;                               ///< Cell key only when on.
  bool evade_sweep = false;      ///< Exits against the sweep; cell key only when on.
  bool evade_predicted = false;  ///< Predictive evasion; cell key only when on.
  // The trial.
  int index = 0;
  std::array<double, 3> start{}, goal{};
  bool reached = false, success = false;
  long long collisions = 0, static_collisions = 0, obstacle_collisions = 0;
  double time_s = 0.0, flown_m = 0.0;
  double shortest_m = 0.0;  ///< NaN: no free path.
  double initial_corridor_m = 0.0;
  long long replans = 0, replan_failures = 0, stops = 0, fallbacks = 0;
  std::string failure;
  std::vector<NavigationReplan> replan_samples;
  NavigationPictures pictures;  ///< The "pictures" key of its line, if any.
  /// Absent from records written before the collisions were classified (then empty).
  std::vector<NavigationCollision> collision_episodes;
};

/// Parses a navigation.jsonl line (its "pictures" key is optional). Throws dfsr::Error naming
/// the missing or bad key.
NavigationTrialRecord NavigationTrialFromJson(const std::string& line);

}  // namespace dfsr::reports
