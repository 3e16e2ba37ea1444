// The record of one scenario run: what the paper's tables and results.jsonl are made from.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace dfsr::reports {

/// Timing summary of one event kind (decomposition, restoration or graph update).
struct EventStats {
  std::size_t count = 0;
  double total_s = 0.0;
  double mean_ms = 0.0;
  double median_ms = 0.0;
  double p95_ms = 0.0;
  double max_ms = 0.0;

  /// Summary of per-event durations in seconds (empty input gives all zeros).
  static EventStats FromSeconds(std::vector<double> seconds);
};

struct RoadmapStats {
  std::size_t polytopes = 0;
  std::size_t edges = 0;
  double coverage = 0.0;       ///< rho: covered free c-space voxels / free c-space voxels.
  double build_s = 0.0;        ///< Polyhedronization wall time (s).
  std::size_t samples = 0;     ///< Seeds tried.
  std::size_t rejected = 0;    ///< Seeds whose polytope was not good.
  double graph_build_s = 0.0;  ///< Initial navigation graph (s).
};

struct Checks {
  std::size_t checked_events = 0;
  /// Every unsafe (leaf, voxel-or-box) pair found, known misses included.
  std::size_t safety_violations = 0;
  std::size_t graph_mismatches = 0;
  std::size_t restore_mismatches = 0;
  /// Of the safety violations, the inexact point query's misses, each a checked claim (the
  /// exact box query finds the leaf's root and no sample of the points lies in it;
  /// exact_safety.hpp). Last, so that aggregate initialisers of the older fields still hold.
  std::size_t known_misses = 0;
  /// Safety violations that no known miss explains: a bug.
  std::size_t unexplained_violations() const { return safety_violations - known_misses; }
  /// Every check zero (known misses included).
  bool ok() const {
    return safety_violations == 0 && graph_mismatches == 0 && restore_mismatches == 0;
  }
  /// The run passes: nothing but known misses (a finding, not a failure).
  bool passed() const {
    return unexplained_violations() == 0 && graph_mismatches == 0 && restore_mismatches == 0;
  }
};

/// Build and machine facts: every result file records them.
struct RunContext {
  std::string commit;
  std::string compiler;
  std::string flags;
  std::string cpu;
  int threads = 1;
  std::string date;  ///< ISO 8601, UTC.
  std::string host;
};

/// Paper's figures for a scenario (DESIGN.md section 10), printed beside ours.
struct PaperFigures {
  std::size_t polytopes = 0;  ///< 0 = not reported.
  std::size_t edges = 0;
  EventStats decomposition, restoration, graph_update;  ///< count, total_s, mean_ms only.
};

/// One point of the polyhedronization's coverage over time (for coverage plots).
struct CoveragePoint {
  std::size_t polytopes = 0;
  double seconds = 0.0;  ///< Since the polyhedronization started.
  double coverage = 0.0;
};

/// The host probe's times around a run's events (bench/host_probe.hpp): how fast the host ran
/// a fixed workload then, in the events' clock. version 0: not measured (older records).
struct HostProbeTimes {
  int version = 0;
  double before_ms = 0.0;
  double after_ms = 0.0;
  /// "host probe v1 7.25 / 3.50 ms before / after the events" (run.md's footer, the log).
  std::string Describe() const;
};

struct RunRecord {
  std::string scenario;
  std::string config = "default";
  std::uint64_t seed = 0;
  std::map<std::string, std::string> variants;  ///< seam -> spec string.
  std::string map_description;
  std::size_t dynamic_obstacles = 0;
  std::size_t ticks = 0;
  RoadmapStats roadmap;
  EventStats decomposition, restoration, graph_update;
  /// A whole tick: every obstacle's restoration, decomposition and graph update.
  EventStats tick;
  /// Per-event durations (ms) by kind: decomposition, restoration, graph_update, tick.
  std::map<std::string, std::vector<double>> samples_ms;
  /// Polyhedronization coverage after every accepted polytope (thinned to <= 512 points).
  std::vector<CoveragePoint> coverage_trace;
  /// Work counters of the event loop (door pairs, door LPs, doors, leaves decomposed, pieces
  /// kept and dropped, nodes restored): what explains an event's time as a sum of kernels.
  std::map<std::string, std::uint64_t> counters;
  /// Scenario parameters of the run (scale, obstacles, ticks, ...), as strings, for sweeps.
  std::map<std::string, std::string> parameters;
  Checks checks;
  RunContext context;
  HostProbeTimes host_probe;
  double wall_s = 0.0;  ///< Whole run including checks (s).
};

}  // namespace dfsr::reports
