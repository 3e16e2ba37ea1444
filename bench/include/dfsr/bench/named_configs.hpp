// Named configurations: the variant combinations reports compare by name.
//   default  - the project's recommendation: the fastest combination that passes every check
//              (measured; see docs/DESIGN.md "Configurations").
//   paper    - the paper's own choices: IRIS seeds, a segment tree asked with the obstacle's
//              sampled points, vertex-based redundancy, the prior-knowledge updater.
//   baseline - a paper-faithful baseline for speed-ups: brute-force stabbing asked with
//              points, vertex redundancy, the `local` updater without prior knowledge, every
//              door by its own LP; rils seeds (compare with default on the same seeds by
//              overriding --seed-generator).
#pragma once

#include <string>
#include <vector>

#include "dfsr/bench/scenario_runner.hpp"

namespace dfsr::bench {

std::vector<std::string> NamedConfigNames();

/// The variants of a named configuration, one canonical spec per seam. Throws dfsr::Error for
/// an unknown name, listing the valid ones.
variants::SeamSpecs NamedVariants(const std::string& name);

/// The named configuration (its `config` field set to the name). Throws dfsr::Error for an
/// unknown name, listing the valid ones.
RunConfig NamedConfig(const std::string& name);

/// True if the configuration's checks must all be zero: configurations with an inexact
/// stabbing query (one not declared Capability::kExactQuery: points) may report safety
/// violations, which are a finding, not a failure.
bool ExpectsExactSafety(const RunConfig& cfg);

}  // namespace dfsr::bench
