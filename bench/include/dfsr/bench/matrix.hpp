// A benchmark matrix (bench/configs/README.md): scenarios x configurations (variant specs) x
// swept parameters x seeds, expanded into cells. Each cell is one independent, idempotent run
// identified by the hash of its canonical JSON (its cell_key), so the same matrix runs
// locally, under GNU parallel or as a Slurm array and the results merge.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/datasets/map_scenario.hpp"
#include "dfsr/datasets/scenario.hpp"

namespace dfsr::bench {

/// One cell: everything a run needs, plus its identity.
struct MatrixCell {
  std::size_t index = 0;  ///< Position in the matrix's deterministic order.
  std::string scenario;   ///< A built-in scenario's name, or "map:<name>" for a map file.
  /// The map file's run (paths resolved against the matrix file's folder); none: built-in.
  std::optional<datasets::MapScenarioSpec> map;
  std::uint64_t seed = 0;
  std::string config = "default";  ///< Configuration label (not part of the identity).
  /// Canonical variant specs (every parameter filled in), one per seam.
  variants::SeamSpecs variants;
  datasets::ScenarioOptions scenario_options;
  double coverage = 0.9;     ///< Polyhedronization target coverage.
  bool batch_ticks = false;  ///< RunConfig::batch_ticks (parameter batch_ticks: 0 or 1).
  bool cpu_clock = false;    ///< RunConfig::cpu_clock (parameter cpu_clock: 0 or 1).
  /// RunConfig::prefault_mib (parameter prefault_mib: 0 to kMaxPrefaultMib MiB).
  int prefault_mib = RunConfig{}.prefault_mib;
  /// Every switch's value (bench/switches.hpp; parameter NAME: 0 or 1, default its fallback).
  std::map<std::string, bool> switches;
  int check_every = 25;
  int threads = 1;
  /// The cell as canonical JSON (sorted keys): scenario, seed, variants, parameters
  /// (scale, obstacles, ticks, robot_radius, obstacle_speed, coverage, batch_ticks, cpu_clock,
  /// prefault_mib and the switches; the last four only when not at their default),
  /// check_every, threads
  /// and real_map when given; for a map scenario, "map": the file's content hash (not its
  /// path), how it is read and its obstacles (or the CSV's hash). Everything that determines
  /// the run, nothing else.
  std::string json;
  std::string key;  ///< reports::CellKeyOf(json).
  /// Key of the cell's seed group: the same JSON without the seed. Cells of one group are
  /// the repeated seeds that per-cell statistics summarise.
  std::string group;

  /// The scenario-runner configuration of this cell (no progress callback).
  RunConfig ToRunConfig() const;
  /// The cell's scenario: datasets::MakeScenario, or MakeMapScenario for a map.
  datasets::Scenario MakeScenario() const;
  /// The value of switch `name` in this cell (its fallback if the cell does not set it).
  bool Switch(const std::string& name) const;
};

struct Matrix {
  std::string name;         ///< Its "name": the experiment name and default database folder.
  std::string description;  ///< Optional free text.
  std::string json;         ///< The matrix as canonical JSON (experiments.matrix).
  std::vector<MatrixCell> cells;
};

/// Parses a matrix from JSON text; `origin` (a file name) prefixes every error, and relative map
/// and obstacle-CSV paths of map scenarios are resolved against its folder. Throws
/// dfsr::Error naming the key path ("variants.stabbing[1]") for an unknown key, a wrong type,
/// an empty list, a bad range, an unknown scenario, variant or variant parameter, a map
/// scenario whose file cannot be read or that repeats another's name, or a
/// parameter value out of range, or a combination of variants a declared capability rules out
/// (naming the configuration's path and the reason), or an unknown "order". Cells that are the same
/// run (the same key) are kept once, at their first position in the "configs" order; "order":
/// "rounds" then reorders them seed-major (bench/configs/README.md, "Cells").
Matrix ParseMatrix(const std::string& text, const std::string& origin = "matrix");

/// Reads and parses a matrix file.
Matrix LoadMatrix(const std::string& path);

/// The cells of shard k of n (0 <= k < n): the indexes i with i % n == k, so every shard gets
/// a mix of scenarios and the shards partition the matrix exactly.
std::vector<std::size_t> ShardCells(std::size_t cell_count, std::size_t k, std::size_t n);

}  // namespace dfsr::bench
