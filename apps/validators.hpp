// CLI11 validators of dfsr's option values. Each failure message says what was expected and
// what was given; CLI11 puts the option's name in front ("--coverage: expected ...").
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dfsr::apps {

/// Integers in [lo, hi] (CLI11's own number parsing).
CLI::Validator IntegerIn(long long lo, long long hi);

/// Finite numbers in (lo, hi] when `open_low`, else in [lo, hi].
CLI::Validator NumberIn(double lo, double hi, bool open_low);

/// One of `names`; a failure lists them ("unknown scenario 'x'; valid: cluster, sparse").
CLI::Validator OneOf(const std::string& what, const std::vector<std::string>& names);

/// Values that `check` accepts without throwing dfsr::Error; a failure is that error's message,
/// so the library that owns a name (the registry, the named configurations) words it.
CLI::Validator AcceptedBy(const std::string& description,
                          std::function<void(const std::string&)> check);

/// "a, b, c".
std::string JoinComma(const std::vector<std::string>& items);

}  // namespace dfsr::apps
