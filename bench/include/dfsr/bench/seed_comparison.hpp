// Seed-generator comparison: every generator gets the SAME free c-space seeds and local boxes,
// so time, size and safety differences are the generators', not the draws'. Reports per-seed
// samples, their summaries, and one whole-map polyhedronization per generator.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dfsr/datasets/scenario.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/run_record.hpp"

namespace dfsr::bench {

struct SeedComparisonOptions {
  /// Generator specs; empty = every registered name with default parameters.
  std::vector<std::string> generators;
  std::size_t seeds = 500;
  Vec3 box_half = Vec3::Constant(2.5);  ///< Local box half-sizes (m), clipped to the map.
  std::uint64_t rng_seed = 1;           ///< Seed draws and the generators' Rng states.
  /// Whole-map dfsr::Polyhedronize per generator (default options but the thread count), once
  /// per entry of polyhedronize_threads.
  bool polyhedronize = true;
  /// Worker threads of each whole-map run (1 and 2: the machine's cores; results must agree).
  std::vector<int> polyhedronize_threads = {1, 2};
  /// Called with one line of progress at a time; may be empty.
  std::function<void(const std::string&)> progress;
};

/// One generator on one seed.
struct SeedSample {
  Vec3 seed = Vec3::Zero();
  bool produced = false;  ///< Generate returned a polytope.
  double seconds = 0.0;   ///< Generate only (steady_clock).
  std::size_t faces = 0;  ///< Irredundant rows (Piece::FromPolytope).
  double volume = 0.0;    ///< m^3.
  bool contains_seed = false;
  std::size_t violations = 0;  ///< oracle::ExactStaticViolations of the output.
  /// The same count for the same spec with repair=false; -1 if it has no repair parameter.
  long violations_before_repair = -1;
};

struct GeneratorComparison {
  std::string spec;  ///< Canonical (every parameter).
  bool has_repair = false;
  std::vector<SeedSample> samples;  ///< One per seed, in seed order.
  // Summaries of `samples`.
  double median_ms = 0.0;
  double p95_ms = 0.0;
  double median_faces = 0.0;
  double median_volume = 0.0;
  double contained_fraction = 0.0;
  std::size_t seeds_with_violations = 0;
  long seeds_with_violations_before_repair = -1;  ///< -1 without a repair parameter.
  double volume_ge_rils_fraction = 0.0;           ///< NaN when rils is not compared.
  // Whole-map polyhedronization (of the first thread count; the others must agree).
  std::size_t polytopes = 0;
  double coverage = 0.0;
  std::size_t polyhedronize_samples = 0;  ///< Seeds drawn (Algorithm 1's sample count).
  double polyhedronize_s = 0.0;           ///< Wall time of the first run.
  struct WholeMapRun {
    int threads = 1;
    double seconds = 0.0;  ///< Polyhedronize's own wall time.
    std::size_t polytopes = 0;
    double coverage = 0.0;
  };
  std::vector<WholeMapRun> whole_map;  ///< One per polyhedronize_threads entry.
  /// Every run gave the same polytope count and coverage (the thread-count invariance).
  bool whole_map_identical = true;
};

struct SeedComparisonResult {
  std::string scenario;
  std::size_t free_voxels = 0;
  Vec3 box_half = Vec3::Zero();
  std::uint64_t rng_seed = 0;
  std::vector<Vec3> seeds;
  std::vector<GeneratorComparison> generators;
  reports::RunContext context;
};

/// Throws dfsr::Error for an unknown generator or bad parameter (before any work), zero
/// seeds, a bad box, or a map with no free c-space voxel.
SeedComparisonResult CompareSeedGenerators(const datasets::Scenario& sc,
                                           const SeedComparisonOptions& options);

/// One JSON document: scenario, free_voxels, box_half, rng_seed, seeds, context{commit,
/// compiler, flags, cpu, threads, date, host}, generators[{spec, has_repair, summary{...},
/// polyhedronization{polytopes, coverage, samples, seconds, identical_across_threads,
/// runs[{threads, seconds, polytopes, coverage}]}, samples{...}}]. NaN is written as null.
std::string SeedComparisonJson(const SeedComparisonResult& result);

/// Markdown: the per-seed table (one row per generator), then the whole-map table.
std::string SeedComparisonMarkdown(const SeedComparisonResult& result);

}  // namespace dfsr::bench
