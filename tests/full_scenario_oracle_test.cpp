// The built-in scenarios at full size under every named configuration, every event checked
// (`--check-every 1`): the strict oracles over the runs the paper's tables come from. Slow
// (minutes); labelled `slow`.
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/scenario_runner.hpp"

namespace dfsr {
namespace {

class FullScenarioOracle : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(FullScenarioOracle, EveryEventPassesTheOracles) {
  const auto& [scenario, config] = GetParam();
  const datasets::Scenario sc = datasets::MakeScenario(scenario, 1, {});
  bench::RunConfig cfg = bench::NamedConfig(config);
  cfg.check_every = 1;
  const reports::RunRecord r = bench::RunScenario(sc, cfg);
  EXPECT_GE(r.checks.checked_events, r.graph_update.count / 2);
  EXPECT_TRUE(r.checks.passed()) << r.checks.unexplained_violations() << " unexplained violations, "
                                 << r.checks.graph_mismatches << " graph, "
                                 << r.checks.restore_mismatches << " restore";
  if (bench::ExpectsExactSafety(cfg)) {
    EXPECT_EQ(r.checks.safety_violations, 0U);
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltIn, FullScenarioOracle,
                         ::testing::Combine(::testing::Values("cluster", "sparse", "real"),
                                            ::testing::ValuesIn(bench::NamedConfigNames())),
                         [](const auto& p) {
                           return std::get<0>(p.param) + "_" + std::get<1>(p.param);
                         });

}  // namespace
}  // namespace dfsr
