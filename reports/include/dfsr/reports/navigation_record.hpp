// The record of one navigation trial (`dfsr navigate`): one line of navigation.jsonl and one
// row of the results database's navigation tables (reports/schema.sql), with its cell (the
// keys that select what was flown, the navigation seams among them) and its build context.
#pragma once

#include <array>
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

/// One collision episode of a flight at its first sample (bench/collision_cause.hpp).
struct NavigationCollision {
  double t = 0.0;
  std::string cause;
  int obstacle = -1;  ///< -1: the static map.
  std::array<double, 3> position{}, velocity{};
  double since_tick_s = 0.0, since_replan_s = 0.0;  ///< since_replan_s NaN: no plan yet.
  double closing_speed = 0.0, obstacle_normal_speed = 0.0, robot_normal_speed = 0.0;
  bool in_roadmap_leaf = false, in_corridor = false, holding = false, covered_at_tick = false;
};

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
  /// Absent from records written before the collisions were classified (then empty).
  std::vector<NavigationCollision> collision_episodes;
};

/// Parses a navigation.jsonl line. Throws dfsr::Error naming the missing or bad key.
NavigationTrialRecord NavigationTrialFromJson(const std::string& line);

}  // namespace dfsr::reports
