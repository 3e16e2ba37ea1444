// One scenario run: polyhedronization, the initial graph, then the timed event loop
// (restoration, decomposition and graph update per obstacle per tick) with oracle checks
// outside the timed regions. The product is a RunRecord (a row of results.jsonl).
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>

#include "dfsr/datasets/scenario.hpp"
#include "dfsr/reports/run_record.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/polyhedronization.hpp"
#include "dfsr/variants/seams.hpp"

namespace dfsr::bench {

/// The variants of the named `default` configuration (NamedConfig("default").variants).
const variants::SeamSpecs& DefaultVariants();

/// The clock of the timed regions (t_d, t_r, t_g, tick; RunConfig::cpu_clock), in seconds
/// from an arbitrary origin: wall time (steady_clock), or the CPU time of the whole process
/// (user + sys of all its threads, CLOCK_PROCESS_CPUTIME_ID), which leaves out the time other
/// processes held the cores of a shared machine.
double TimedRegionNow(bool cpu);

struct RunConfig {
  std::string config = "default";  ///< Name of the configuration in reports.
  /// One canonical spec per seam (variants/seams.hpp); the default is the named `default`
  /// configuration's (bench/named_configs.hpp), the one meaning of "default".
  variants::SeamSpecs variants = DefaultVariants();
  PolyhedronizationOptions polyhedronization;
  /// An explicit target coverage (the command line's --coverage, a matrix's `coverage`): beats
  /// both polyhedronization.target_coverage and the scenario's own (Scenario::roadmap).
  std::optional<double> coverage;
  /// Worker threads of the polyhedronization and of the graph updates' door LPs (0 = all
  /// cores); overrides polyhedronization.threads and roadmap.doors.threads and is recorded in
  /// the run's context. The results are the same for any count.
  int threads = 1;
  RoadmapOptions roadmap;
  /// Move all of a tick's obstacles at once: one Restore of every mover, their Place calls,
  /// one graph update (DynamicRoadmap::Restore(span)). The event statistics are then per
  /// tick phase; off: the paper's protocol, one restoration/decomposition/update per obstacle.
  bool batch_ticks = false;
  /// Time t_d, t_r, t_g and the tick by the process's CPU time (user + sys of all its threads,
  /// CLOCK_PROCESS_CPUTIME_ID) instead of wall time: on a shared machine, wall time includes
  /// the time other processes held the cores, and a comparison of configurations that ran at
  /// different loads measures the load (dfsr's, for benchmarking; the paper reports wall
  /// time). With threads > 1 it is the work of all threads, not the latency. Recorded as the
  /// run's parameter cpu_clock=1, so such runs are never paired with wall-clock ones.
  bool cpu_clock = false;
  /// Real-time memory (bench/realtime_memory.hpp, PrepareRealtimeMemory): once the roadmap
  /// and its graph are built, before the first timed event, glibc is set to keep freed memory,
  /// the pages already mapped are backed and this many MiB of heap pre-faulted, so that the
  /// events' allocations take no first-touch page faults (the first event stays timed and in
  /// every mean). 0: off. The run's environment, the same for every named configuration (no
  /// answer depends on it); recorded as the run's parameter prefault_mib, so runs with
  /// different settings are never paired. In [0, kMaxPrefaultMib]. 16: the smallest power of
  /// two that leaves cluster_paper's 84 graph updates without a fault (MEASUREMENTS, session 24).
  int prefault_mib = 16;
  /// One graph update per event, after its restoration and decomposition (dfsr's); false: the
  /// paper's protocol, an update after the restoration and another after the decomposition,
  /// each timed, their sum the event's t_g (switch merged_updates, bench/switches.hpp).
  bool merged_updates = true;
  /// Decompose by the scenario's true obstacle boxes (dfsr's); false: by the OBB fitted by PCA
  /// to a cloud of each box's surface, the paper's (FitObbPca of SurfaceCloud(box inflated by
  /// the robot radius, obstacle_cloud_spacing), deflated by the radius so that the roadmap's
  /// inflation gives the fit back: it contains the inflated true box). The fit is not timed: a
  /// sensor front end. The safety oracle always checks against the inflated true boxes.
  bool true_obb = true;
  /// Point spacing of the obstacle's surface cloud for the PCA fit (m): a depth image's
  /// footprint at a few metres.
  double obstacle_cloud_spacing = 0.1;
  /// Check the oracles after every k-th event (0: never; 1: every event). Events are counted
  /// per obstacle move. The first and last events are always checked when k > 0.
  int check_every = 25;
  /// Check every root against every blocked c-space voxel in its AABB (exact, once).
  bool check_static = true;
  /// Called with one line of progress at a time; may be empty.
  std::function<void(const std::string&)> progress;
  /// Called after each tick (outside the timed regions) with the tick index, its time (s), the
  /// roadmap and the obstacles as the scenario placed them (nullopt: not placed); may be
  /// empty. Exports (`dfsr run --export-vtk`) record the run through it; it must not change
  /// the roadmap.
  std::function<void(int tick, double time, const DynamicRoadmap& roadmap,
                     std::span<const std::optional<Obb>> placed)>
      on_tick;
};

/// The polyhedronization options of a run of a scenario with `own` roadmap settings under
/// `cfg`: the configuration's, then the scenario's coverage and local box where it has them,
/// then cfg.coverage where set. Seed and threads are left as the configuration's.
PolyhedronizationOptions PolyhedronizationFor(const RunConfig& cfg,
                                              const datasets::ScenarioRoadmap& own);

/// Throws dfsr::Error for unknown variants, bad parameters, a seam without a spec, or a
/// combination a declared capability rules out (variants::RequireCompatible), before any work.
reports::RunRecord RunScenario(const datasets::Scenario& sc, const RunConfig& cfg);

}  // namespace dfsr::bench
