// dfsr's shortcuts, in one table: every way in which dfsr's kernel or protocol departs from
// the paper's plain method (each one exact, or an explicit choice of ours) is a named on/off
// switch of a RunConfig. The CLI (--FLAG true|false), benchmark matrices (a "parameters" key,
// 0 or 1), the named configurations (bench/src/named_configs.cpp) and the results record (a
// run parameter) all loop over this table. On is dfsr's way (the `default` configuration); off
// is the paper's. Adding a switch is one row here and the code that reads its field.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "dfsr/bench/scenario_runner.hpp"

namespace dfsr::bench {

struct SwitchInfo {
  const char* name;  ///< Matrix key, record name and named-config name ("root_graph").
  const char* flag;  ///< CLI option without the dashes ("root-graph").
  bool fallback;     ///< Its value in RunConfig{} and the `default` configuration.
  /// One line: what it buys, and that it is dfsr's (with what the paper does instead).
  const char* help;
  /// Recorded in every run's parameters (root_graph, for the results stored before the
  /// table); the others only when not at their fallback, so older records keep their meaning.
  bool record_always;
  bool (*get)(const RunConfig&);
  void (*set)(RunConfig&, bool);
};

/// Every switch, in a fixed order (matrix expansion, --help, records).
const std::vector<SwitchInfo>& Switches();

/// The switch of this name; throws dfsr::Error naming it and listing the valid names.
const SwitchInfo& SwitchNamed(std::string_view name);

/// Parses a switch value as written on a command line or in a config: "true"/"1"/"on" or
/// "false"/"0"/"off"; throws dfsr::Error naming the switch and the value otherwise.
bool ParseSwitchValue(const SwitchInfo& s, std::string_view text);

}  // namespace dfsr::bench
