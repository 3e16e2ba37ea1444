// One scenario run: polyhedronization, the initial graph, then the timed event loop
// (restoration, decomposition and graph update per obstacle per tick) with oracle checks
// outside the timed regions. The product is a RunRecord (a row of results.jsonl).
#pragma once

#include <functional>
#include <string>

#include "dfsr/datasets/scenario.hpp"
#include "dfsr/reports/run_record.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/polyhedronization.hpp"

namespace dfsr::bench {

struct RunConfig {
  std::string config = "default";  ///< Name of the configuration in reports.
  std::string seed_generator = "rils";
  std::string redundancy = "vertex";
  std::string stabbing = "brute";
  std::string graph_update = "prior";
  std::string query = "box";       ///< How the stabbing index is asked (`query` seam).
  std::string door = "chebyshev";  ///< Where doors go (`door` seam).
  PolyhedronizationOptions polyhedronization;
  /// Worker threads of the polyhedronization and of the graph updates' door LPs (0 = all
  /// cores); overrides polyhedronization.threads and roadmap.doors.threads and is recorded in
  /// the run's context. The results are the same for any count.
  int threads = 1;
  RoadmapOptions roadmap;
  /// Move all of a tick's obstacles at once: one Restore of every mover, their Place calls,
  /// one graph update (DynamicRoadmap::Restore(span)). The event statistics are then per
  /// tick phase; off: the paper's protocol, one restoration/decomposition/update per obstacle.
  bool batch_ticks = false;
  /// Check the oracles after every k-th event (0: never; 1: every event). Events are counted
  /// per obstacle move. The first and last events are always checked when k > 0.
  int check_every = 25;
  /// Check every root against every blocked c-space voxel in its AABB (exact, once).
  bool check_static = true;
  /// Called with one line of progress at a time; may be empty.
  std::function<void(const std::string&)> progress;
};

/// Throws dfsr::Error for unknown variants or bad parameters (before any work is done).
reports::RunRecord RunScenario(const datasets::Scenario& sc, const RunConfig& cfg);

}  // namespace dfsr::bench
