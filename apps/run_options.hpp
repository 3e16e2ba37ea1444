// Options of the commands that run scenarios (paper, run, compare-seeds): the scenario and its
// options, and what the command line overrides in a named configuration. The seam options are
// generated from the seam table (variants::Seams()); their help shows the named configuration
// `default`'s choices.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "dfsr/variants/seams.hpp"

namespace dfsr::apps {

/// Variants named on the command line, in the order given; each replaces the configuration's
/// choice for its seam.
using SeamOverrides = std::vector<std::pair<variants::Seam, std::string>>;

/// Sets the overridden seams' specs in `cfg`: the one place that writes a command line's
/// variants into a RunConfig.
void ApplySeamOverrides(bench::RunConfig& cfg, const SeamOverrides& overrides);

/// The seam's spec in the named configuration `default`: the help text's default.
std::string DefaultSeamSpec(variants::Seam seam);

/// What the command line changes in a named configuration; unset: the configuration's value.
struct RunOverrides {
  SeamOverrides seams;
  std::optional<int> check_every;
  std::optional<double> coverage;  ///< Polyhedronization target coverage.
  std::optional<int> threads;
  /// Switches set on the command line (bench/switches.hpp): name -> value.
  std::map<std::string, bool> switches;
  bool batch_ticks = false;         ///< Turns batching on; off keeps the configuration's.
  bool cpu_clock = false;           ///< Times by CPU time (RunConfig::cpu_clock).
  std::optional<int> prefault_mib;  ///< Real-time memory budget (RunConfig::prefault_mib).
};

/// The named configuration `name` (bench::NamedConfig) with the overrides applied.
bench::RunConfig ConfigFor(const std::string& name, const RunOverrides& overrides);

/// Adds the option of one seam (--FLAG SPEC, from its row of variants::Seams()), writing into
/// `overrides.seams`.
void AddSeamOption(CLI::App& command, RunOverrides& overrides, variants::Seam seam);

/// Adds the polyhedronization settings --coverage and --threads, writing into `overrides`.
void AddBuildOptions(CLI::App& command, RunOverrides& overrides);

/// Adds the seam options (one per row of variants::Seams()), the switches (one --FLAG BOOL per
/// row of bench::Switches(), --root-graph among them), --check-every,
/// --coverage, --threads, --batch-ticks, --cpu-clock and --prefault-mib, writing into
/// `overrides`.
void AddRunOptions(CLI::App& command, RunOverrides& overrides);

/// Adds --configs (alias --config): named configurations, validated, into `configs`, whose
/// value on entry is the default.
void AddConfigsOption(CLI::App& command, std::vector<std::string>& configs);

/// The scenario's seed and options (datasets::MakeScenario).
struct ScenarioChoice {
  std::uint64_t seed = 1;
  datasets::ScenarioOptions options;
};

/// Adds --seed, --scale, --ticks, --obstacles and --real-map, writing into `choice`.
void AddScenarioOptions(CLI::App& command, ScenarioChoice& choice);

/// A CLI11 check of scenario names (datasets::ScenarioNames()).
CLI::Validator ScenarioName();

/// A CLI11 check of a seam's variant specs (variants::CanonicalSpec: name and parameters).
CLI::Validator SeamSpec(variants::Seam seam);

}  // namespace dfsr::apps
