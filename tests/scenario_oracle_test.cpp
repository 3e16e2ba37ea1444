// The whole pipeline on the three built-in scenarios (reduced footprints so the suite stays
// fast), with the oracles checked after every event: prior == rebuild, exact static and
// dynamic safety, and the initial roadmap back once every obstacle has left.
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/realtime_memory.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/reports/paper_table.hpp"
#include "dfsr/variants/brute_stabbing.hpp"
#include "dfsr/variants/registry.hpp"
#include "support/expect_error.hpp"

namespace dfsr {
namespace {

// Built-in scenario `name` (seed 1) at `scale` of its footprint, `ticks` ticks long: the
// reduced maps the tests run.
datasets::Scenario Reduced(const std::string& name, double scale, int ticks) {
  datasets::ScenarioOptions so;
  so.scale = scale;
  so.ticks = ticks;
  return datasets::MakeScenario(name, 1, so);
}

// The defaults with no oracle (check_every 0): for the tests of what a run records and how it
// is timed, not of what it checks.
bench::RunConfig Unchecked() {
  bench::RunConfig cfg;
  cfg.check_every = 0;
  return cfg;
}

struct Case {
  std::string scenario;
  double scale;
  int ticks;
  std::string generator = "rils";
  int obstacles = -1;        ///< -1: the scenario's own.
  bool batch_ticks = false;  ///< A tick at a time (RunConfig::batch_ticks).
  int threads = 1;
  friend void PrintTo(const Case& c, std::ostream* os) {
    *os << c.scenario << " (" << c.generator << ", scale " << c.scale << ", " << c.ticks << " ticks"
        << (c.batch_ticks ? ", batched" : "") << ", " << c.threads << " threads)";
  }
};

class ScenarioOracle : public ::testing::TestWithParam<Case> {};

TEST_P(ScenarioOracle, EveryEventPassesTheOracles) {
  const Case c = GetParam();
  datasets::ScenarioOptions so;
  so.scale = c.scale;
  so.ticks = c.ticks;
  so.obstacles = c.obstacles;
  const datasets::Scenario sc = datasets::MakeScenario(c.scenario, 1, so);
  bench::RunConfig cfg;
  cfg.check_every = 1;
  // The reference index (brute) under every generator; the other seams are the defaults.
  cfg.variants.Set(variants::Seam::kGraphUpdate, "prior")
      .Set(variants::Seam::kStabbing, "brute")
      .Set(variants::Seam::kSeedGenerator, c.generator);
  cfg.batch_ticks = c.batch_ticks;
  cfg.threads = c.threads;
  const reports::RunRecord r = bench::RunScenario(sc, cfg);
  EXPECT_GT(r.roadmap.polytopes, 5U);
  EXPECT_GT(r.roadmap.edges, 5U);
  EXPECT_GT(r.decomposition.count, 50U) << "too few events to mean anything";
  EXPECT_GT(r.restoration.count, 50U);
  EXPECT_GT(r.graph_update.count, 50U);
  EXPECT_GE(r.checks.checked_events, r.graph_update.count / 2);
  EXPECT_EQ(r.checks.safety_violations, 0U);
  EXPECT_EQ(r.checks.graph_mismatches, 0U);
  EXPECT_EQ(r.checks.restore_mismatches, 0U);
}

INSTANTIATE_TEST_SUITE_P(
    BuiltIn, ScenarioOracle,
    ::testing::Values(Case{"cluster", 0.5, 60}, Case{"sparse", 0.5, 60}, Case{"real", 0.5, 200},
                      // Other roots, other LPs: IRIS's few large faces
                      // once exposed an active-set LP stopping short.
                      Case{"real", 0.5, 200, "iris"}, Case{"cluster", 0.5, 60, "firi"},
                      // Many obstacles sharing roots, moved a tick at a
                      // time, door LPs on two threads.
                      Case{"cluster", 0.5, 60, "iris", 16, true, 2},
                      // The paper-scale variants, reduced, with their own coverage and box.
                      Case{"cluster_paper", 0.2, 60}, Case{"sparse_paper", 0.3, 60}),
    [](const auto& param_info) {
      const Case& c = param_info.param;
      return c.scenario + "_" + c.generator + (c.batch_ticks ? "_batched" : "");
    });

// Every named configuration (whatever NamedConfigNames() holds, so one added later is covered
// the moment it is named) on reduced maps, every event checked: the run passes (only checked
// known misses, under an inexact query), and with an exact query no violation at all.
class NamedConfigOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(NamedConfigOracle, EveryEventPassesTheOracles) {
  for (const char* scenario : {"cluster", "real"}) {
    SCOPED_TRACE(scenario);
    const datasets::Scenario sc =
        Reduced(scenario, 0.4, std::string(scenario) == "real" ? 120 : 40);
    bench::RunConfig cfg = bench::NamedConfig(GetParam());
    cfg.check_every = 1;
    const reports::RunRecord r = bench::RunScenario(sc, cfg);
    EXPECT_GT(r.graph_update.count, 30U) << "too few events to mean anything";
    EXPECT_GE(r.checks.checked_events, r.graph_update.count / 2);
    EXPECT_TRUE(r.checks.passed())
        << r.checks.unexplained_violations() << " unexplained violations, "
        << r.checks.graph_mismatches << " graph, " << r.checks.restore_mismatches << " restore";
    if (bench::ExpectsExactSafety(cfg)) {
      EXPECT_EQ(r.checks.safety_violations, 0U);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Named, NamedConfigOracle, ::testing::ValuesIn(bench::NamedConfigNames()),
                         [](const auto& p) { return p.param; });

// A planted bug under the paper's points query: an index that loses every other root. The
// leaves of a lost root that the points do reach stay unsafe; the oracle must not label them
// the query's misses, and the run must fail.
class LossyStabbing final : public StabbingIndex {
 protected:
  void DoBuild(std::span<const Aabb> boxes) override { boxes_.assign(boxes.begin(), boxes.end()); }
  void DoQueryPoint(const Vec3& p, std::vector<int>& out) const override {
    for (std::size_t i = 1; i < boxes_.size(); i += 2)
      if (boxes_[i].Contains(p)) out.push_back(static_cast<int>(i));
  }
  void DoQueryBox(const Aabb& q, std::vector<int>& out) const override {
    for (std::size_t i = 1; i < boxes_.size(); i += 2)
      if (boxes_[i].Overlaps(q)) out.push_back(static_cast<int>(i));
  }

 private:
  std::vector<Aabb> boxes_;
};

TEST(ScenarioRunner, APlantedBugUnderPointsFailsTheRunRatherThanCountingAsAMiss) {
  variants::RegisterBuiltinVariants();
  static const bool registered = [] {
    variants::StabbingIndexes().Register(
        {"test_lossy",
         "a planted bug: loses every other root (tests only)",
         {},
         [](const variants::ParamValues&) -> std::unique_ptr<StabbingIndex> {
           return std::make_unique<LossyStabbing>();
         },
         variants::Declares(
             {{variants::Capability::kPointQueries, variants::Capability::kBoxQueries}, {}})});
    return true;
  }();
  ASSERT_TRUE(registered);
  const datasets::Scenario sc = Reduced("cluster", 0.4, 40);
  bench::RunConfig cfg = bench::NamedConfig("paper");
  cfg.check_every = 1;
  const reports::RunRecord good = bench::RunScenario(sc, cfg);
  EXPECT_TRUE(good.checks.passed());
  cfg.variants.Set(variants::Seam::kStabbing, "test_lossy");
  const reports::RunRecord bad = bench::RunScenario(sc, cfg);
  EXPECT_GT(bad.checks.unexplained_violations(), 0U);
  EXPECT_FALSE(bad.checks.passed());
}

// A paper-scale scenario's own coverage and local box are what runs (and are recorded); an
// explicit coverage (the command line's, a matrix's) beats the scenario's.
TEST(ScenarioRunner, AScenariosOwnCoverageAndBoxApplyUnlessTheRunSetsCoverage) {
  const datasets::Scenario sc = Reduced("cluster_paper", 0.15, 1);
  ASSERT_TRUE(sc.roadmap.target_coverage.has_value());
  ASSERT_TRUE(sc.roadmap.box_half.has_value());
  bench::RunConfig cfg = Unchecked();
  cfg.variants.Set(variants::Seam::kSeedGenerator, "rils");
  const PolyhedronizationOptions own = bench::PolyhedronizationFor(cfg, sc.roadmap);
  EXPECT_EQ(own.target_coverage, *sc.roadmap.target_coverage);
  EXPECT_EQ(own.box_half, *sc.roadmap.box_half);
  const reports::RunRecord r = bench::RunScenario(sc, cfg);
  EXPECT_GE(r.roadmap.coverage, *sc.roadmap.target_coverage);
  std::ostringstream want;
  want << *sc.roadmap.target_coverage;
  EXPECT_EQ(r.parameters.at("coverage"), want.str());
  EXPECT_EQ(r.parameters.count("box_half"), 1U);
  cfg.coverage = 0.5;
  EXPECT_EQ(bench::PolyhedronizationFor(cfg, sc.roadmap).target_coverage, 0.5);
  const reports::RunRecord low = bench::RunScenario(sc, cfg);
  EXPECT_EQ(low.parameters.at("coverage"), "0.5");
  EXPECT_LT(low.roadmap.polytopes, r.roadmap.polytopes);
  // Today's scenarios have none: the configuration's settings, and no new record keys.
  const datasets::Scenario cluster = Reduced("cluster", 0.15, 1);
  EXPECT_FALSE(cluster.roadmap.target_coverage || cluster.roadmap.box_half);
  cfg.coverage.reset();
  EXPECT_EQ(bench::PolyhedronizationFor(cfg, cluster.roadmap).target_coverage,
            cfg.polyhedronization.target_coverage);
}

TEST(ScenarioRunner, UnknownVariantIsAClearErrorBeforeAnyWork) {
  using variants::Seam;
  bench::RunConfig cfg;
  try {
    cfg.variants.Set(Seam::kStabbing, "no_such_index");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("brute"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cfg.variants.Set(Seam::kStabbing, "brute(leaf=3)"), Error);
  EXPECT_THROW(cfg.variants.Set(Seam::kGraphUpdate, "prior(skip_opposite=maybe)"), Error);
}

// A combination a declared capability rules out, or a seam without a spec, is refused with
// the reason before any work (no progress line: not even the c-space is built).
TEST(ScenarioRunner, RefusesAnIncompatibleCombinationBeforeAnyWork) {
  using variants::Seam;
  const datasets::Scenario sc = Reduced("cluster", 0.2, 1);
  std::vector<std::string> progress;
  bench::RunConfig cfg;
  cfg.progress = [&](const std::string& line) { progress.push_back(line); };
  cfg.variants.Set(Seam::kDoor, "centroid");
  try {
    bench::RunScenario(sc, cfg);
    FAIL() << "prior(reuse_doors=true) ran with centroid doors";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("graph updater 'prior(reuse_doors=true,skip_opposite=true)' reuses "
                        "largest-ball doors, which door point 'centroid' does "
                        "not give"),
              std::string::npos)
        << what;
  }
  cfg.variants = variants::SeamSpecs();
  cfg.variants.Set(Seam::kSeedGenerator, "rils");
  try {
    bench::RunScenario(sc, cfg);
    FAIL() << "a configuration without a redundancy check ran";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no redundancy check given"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(progress.empty()) << progress.front();
}

// The paper as written (every switch off, centroid doors, the cloud query, PCA boxes, an
// update after every restoration and decomposition) on reduced maps: every check passes but
// the cloud query's misses; and the paper's protocol ends on the initial roadmap as the merged
// one does.
TEST(ScenarioRunner, FaithfulPassesTheOraclesOnAReducedMap) {
  for (const char* name : {"cluster", "sparse"}) {
    const datasets::Scenario sc = Reduced(name, 0.4, 40);
    bench::RunConfig cfg = bench::NamedConfig("faithful");
    cfg.check_every = 1;
    const reports::RunRecord r = bench::RunScenario(sc, cfg);
    EXPECT_GT(r.decomposition.count, 20U) << name;
    EXPECT_GE(r.checks.checked_events, r.decomposition.count) << name;
    EXPECT_EQ(r.checks.graph_mismatches, 0U) << name;
    EXPECT_EQ(r.checks.restore_mismatches, 0U) << name;
    EXPECT_EQ(r.parameters.at("merged_updates"), "0") << name;
    EXPECT_EQ(r.parameters.at("true_obb"), "0") << name;
    EXPECT_EQ(r.parameters.at("opposite_any_parent"), "0") << name;  // Siblings only.
    EXPECT_EQ(r.parameters.at("inexact_query"), "1") << name;
    // The same run with box queries (PCA boxes kept): exactly safe, so any violation above is
    // the cloud query's, and the fitted box contains the true one.
    cfg.variants.Set(variants::Seam::kQuery, "box");
    const reports::RunRecord exact = bench::RunScenario(sc, cfg);
    EXPECT_EQ(exact.checks.safety_violations, 0U) << name;
    EXPECT_EQ(exact.checks.graph_mismatches, 0U) << name;
    EXPECT_EQ(exact.checks.restore_mismatches, 0U) << name;
  }
}

// The timed regions' two clocks: a sleep (another process holding the core, as far as this one
// can tell) advances wall time by its length and the CPU clock by next to nothing.
TEST(ScenarioRunner, TheCpuClockLeavesOutTimeTheProcessDidNotRun) {
  const double wall0 = bench::TimedRegionNow(false), cpu0 = bench::TimedRegionNow(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const double wall = bench::TimedRegionNow(false) - wall0;
  const double cpu = bench::TimedRegionNow(true) - cpu0;
  EXPECT_GE(wall, 0.199);
  EXPECT_LT(cpu, 0.05);
  EXPECT_GE(cpu, 0.0);
}

// The CPU clock (RunConfig::cpu_clock) times the same regions by the process's CPU time: the
// event times add up to no more than the CPU the process spent in the run, and the run says
// which clock it used (a wall-clock run does not).
TEST(ScenarioRunner, CpuClockTimesTheEventsByTheProcessCpuTime) {
  const datasets::Scenario sc = Reduced("cluster", 0.4, 20);
  bench::RunConfig cfg = Unchecked();
  cfg.cpu_clock = true;
  auto cpu_now = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  const double cpu0 = cpu_now();
  const reports::RunRecord r = bench::RunScenario(sc, cfg);
  const double cpu_run = cpu_now() - cpu0;
  EXPECT_EQ(r.parameters.at("cpu_clock"), "1");
  EXPECT_GT(r.graph_update.count, 10U);
  EXPECT_GT(r.graph_update.total_s, 0.0);
  EXPECT_LE(r.decomposition.total_s + r.restoration.total_s + r.graph_update.total_s, cpu_run);
  EXPECT_EQ(bench::RunScenario(sc, bench::RunConfig{}).parameters.count("cpu_clock"), 0U);
}

// The real-time memory (RunConfig::prefault_mib) changes no answer: the same run with it off
// and on has the same counters, events, roadmap and checks; each record says its setting (and
// run.md's footer too), and a setting out of range is refused naming it.
TEST(ScenarioRunner, PrefaultMibIsRecordedAndChangesNoResult) {
  const datasets::Scenario sc = Reduced("cluster", 0.4, 10);
  bench::RunConfig cfg = Unchecked();
  cfg.check_static = false;
  cfg.prefault_mib = 0;
  const reports::RunRecord off = bench::RunScenario(sc, cfg);
  cfg.prefault_mib = 4;
  const reports::RunRecord on = bench::RunScenario(sc, cfg);
  EXPECT_EQ(off.parameters.at("prefault_mib"), "0");
  EXPECT_EQ(on.parameters.at("prefault_mib"), "4");
  EXPECT_EQ(bench::RunConfig{}.prefault_mib, 16);
  EXPECT_EQ(off.counters, on.counters);
  EXPECT_EQ(off.roadmap.polytopes, on.roadmap.polytopes);
  EXPECT_EQ(off.roadmap.edges, on.roadmap.edges);
  EXPECT_EQ(off.decomposition.count, on.decomposition.count);
  EXPECT_EQ(off.graph_update.count, on.graph_update.count);
  EXPECT_GT(on.graph_update.count, 10U);
  EXPECT_EQ(reports::PaperMarkdown({off}).find("real-time memory: "), std::string::npos);
  EXPECT_NE(reports::PaperMarkdown({off}).find(", real-time memory off"), std::string::npos);
  const std::string footer = reports::PaperMarkdown({on});
  EXPECT_TRUE(footer.find("real-time memory: 4 MiB pre-faulted") != std::string::npos ||
              footer.find("real-time memory not applied") != std::string::npos)
      << footer;
  for (const int bad : {-1, bench::kMaxPrefaultMib + 1}) {
    cfg.prefault_mib = bad;
    EXPECT_TRUE(testing::ThrowsErrorWith(
        [&] { bench::RunScenario(sc, cfg); },
        "run setting prefault_mib must be in [0, 1024] MiB, got " + std::to_string(bad)));
  }
}

// "default" means one thing: RunConfig{}'s variants are the named default configuration's.
TEST(ScenarioRunner, DefaultRunConfigIsTheNamedDefaultConfiguration) {
  EXPECT_EQ(bench::RunConfig{}.variants, bench::NamedConfig("default").variants);
  EXPECT_EQ(bench::RunConfig{}.variants, bench::DefaultVariants());
  EXPECT_TRUE(bench::RunConfig{}.variants.complete());
  EXPECT_EQ(bench::RunConfig{}.variants[variants::Seam::kStabbing], "embree_bvh(quality=high)");
}

}  // namespace
}  // namespace dfsr
