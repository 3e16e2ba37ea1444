// Benchmark matrices: deterministic expansion, stable cell keys, named errors, shards, the
// shipped configs, per-cell statistics, and the scenario options the sweeps use.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dfsr/bench/matrix.hpp"
#include "dfsr/bench/matrix_stats.hpp"
#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/switches.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/variants/registry.hpp"
#include "support/expect_error.hpp"

namespace dfsr::bench {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigs = fs::path(DFSR_TEST_FIXTURES) / ".." / ".." / "bench" / "configs";

constexpr const char* kSmall = R"({
  "name": "small",
  "scenarios": ["cluster", "sparse"],
  "seeds": [1, 2],
  "variants": {"stabbing": ["embree_bvh", "rtree"]},
  "parameters": {"obstacles": [1, 2]}
})";

/// A cell of kSmall as scenario/stabbing/obstacles/seed.
std::string SmallCellName(const MatrixCell& c) {
  const std::string& stabbing = c.variants[variants::Seam::kStabbing];
  return c.scenario + "/" + stabbing.substr(0, stabbing.find('(')) + "/" +
         std::to_string(c.scenario_options.obstacles) + "/" + std::to_string(c.seed);
}

TEST(Matrix, ExpandsScenariosThenConfigsThenParametersThenSeeds) {
  const Matrix m = ParseMatrix(kSmall);
  ASSERT_EQ(m.cells.size(), 16U);
  for (std::size_t i = 0; i < m.cells.size(); ++i) EXPECT_EQ(m.cells[i].index, i);
  auto at = [&](std::size_t i) { return SmallCellName(m.cells[i]); };
  EXPECT_EQ(at(0), "cluster/embree_bvh/1/1");
  EXPECT_EQ(at(1), "cluster/embree_bvh/1/2");
  EXPECT_EQ(at(2), "cluster/embree_bvh/2/1");
  EXPECT_EQ(at(4), "cluster/rtree/1/1");
  EXPECT_EQ(at(8), "sparse/embree_bvh/1/1");
  EXPECT_EQ(at(15), "sparse/rtree/2/2");
  EXPECT_EQ(m.cells[0].config, "default");
  EXPECT_EQ(m.cells[4].config, "stabbing=rtree");
  // Seeds of one cell share a group; anything else separates groups.
  EXPECT_EQ(m.cells[0].group, m.cells[1].group);
  EXPECT_NE(m.cells[0].group, m.cells[2].group);
}

// "rounds": per scenario, every configuration with the first seed, then every one backward with
// the second, forward with the third; the same cells (keys) as the default order.
TEST(Matrix, RoundsOrderRunsEachSeedAcrossConfigurationsAlternatingDirection) {
  std::string text = kSmall;
  text.insert(text.rfind('}'), R"(, "seeds": [1, 2, 3], "order": "rounds")");
  text.erase(text.find(R"("seeds": [1, 2],)"), std::string(R"("seeds": [1, 2],)").size());
  const Matrix rounds = ParseMatrix(text);
  ASSERT_EQ(rounds.cells.size(), 24U);
  for (std::size_t i = 0; i < rounds.cells.size(); ++i) EXPECT_EQ(rounds.cells[i].index, i);
  auto at = [&](std::size_t i) { return SmallCellName(rounds.cells[i]); };
  const std::vector<std::string> cluster = {
      "cluster/embree_bvh/1/1", "cluster/embree_bvh/2/1", "cluster/rtree/1/1",
      "cluster/rtree/2/1",      "cluster/rtree/2/2",      "cluster/rtree/1/2",
      "cluster/embree_bvh/2/2", "cluster/embree_bvh/1/2", "cluster/embree_bvh/1/3",
      "cluster/embree_bvh/2/3", "cluster/rtree/1/3",      "cluster/rtree/2/3"};
  for (std::size_t i = 0; i < cluster.size(); ++i) EXPECT_EQ(at(i), cluster[i]) << i;
  EXPECT_EQ(at(12), "sparse/embree_bvh/1/1");
  EXPECT_EQ(at(23), "sparse/rtree/2/3");

  std::string by_configs = text;
  by_configs.replace(by_configs.find(R"("rounds")"), 8, R"("configs")");
  std::multiset<std::string> a, b;
  for (const MatrixCell& c : rounds.cells) a.insert(c.key);
  for (const MatrixCell& c : ParseMatrix(by_configs).cells) b.insert(c.key);
  EXPECT_EQ(a, b);
  EXPECT_EQ(ParseMatrix(by_configs).cells[1].seed, 2U) << "configs: a cell's seeds adjacent";
}

// A paper-scale scenario's own coverage is its cells' when the matrix gives none (so the cell
// says what runs); a matrix's coverage beats it; today's scenarios keep 0.9.
TEST(Matrix, APaperScaleScenarioCellTakesItsOwnCoverageUnlessGiven) {
  ASSERT_TRUE(datasets::ScenarioRoadmapOf("cluster_paper").target_coverage.has_value());
  const Matrix m = ParseMatrix(R"({"name": "t", "scenarios": ["cluster", "cluster_paper"]})");
  ASSERT_EQ(m.cells.size(), 2U);
  EXPECT_EQ(m.cells[0].coverage, 0.9);
  EXPECT_EQ(m.cells[1].coverage, *datasets::ScenarioRoadmapOf("cluster_paper").target_coverage);
  EXPECT_EQ(m.cells[1].ToRunConfig().coverage, m.cells[1].coverage);
  const Matrix given = ParseMatrix(
      R"({"name": "t", "scenarios": ["cluster_paper"], "parameters": {"coverage": 0.5}})");
  EXPECT_EQ(given.cells[0].coverage, 0.5);
  EXPECT_EQ(given.cells[0].ToRunConfig().coverage, 0.5);
}

TEST(Matrix, CanonicalCellJsonAndKeyArePinned) {
  const MatrixCell c = ParseMatrix(kSmall).cells[0];
  // Changing the cell's text or the hash orphans every stored result: only on purpose. (The
  // variant specs are the registry's canonical text, pinned by the registry's own tests.)
  const nlohmann::json j = nlohmann::json::parse(c.json);
  EXPECT_EQ(j.dump(), c.json) << "canonical: sorted keys, no spaces";
  nlohmann::json rest = j;
  rest.erase("variants");
  EXPECT_EQ(rest.dump(),
            R"({"check_every":25,"parameters":{"coverage":0.9,"obstacle_speed":1.0,)"
            R"("obstacles":1,"robot_radius":0.0,"scale":1.0,"ticks":0},"scenario":"cluster",)"
            R"("seed":1,"threads":1})");
  EXPECT_EQ(j["variants"]["stabbing"], "embree_bvh(quality=high)");
  EXPECT_EQ(j["variants"].size(), 6U);  // seed_generator ... graph_update, query, door.
  EXPECT_EQ(j["variants"]["query"], "box");
  EXPECT_EQ(c.key, reports::CellKeyOf(c.json));
  EXPECT_EQ(reports::CellKeyOf(R"({"scenario":"cluster"})"), "f976a9e0e0169f8b");
  EXPECT_EQ(reports::CellKeyOf(""), "cbf29ce484222325") << "FNV-1a 64 offset basis";
}

TEST(Matrix, KeyDependsOnTheRunNotOnTheMatrixAroundIt) {
  const Matrix a = ParseMatrix(kSmall);
  // Another name, order, label and spelling of the same run: the same key.
  const Matrix b = ParseMatrix(R"j({
    "name": "other", "scenarios": ["sparse", "cluster"], "seeds": [2],
    "configs": [{"name": "mine", "stabbing": "rtree", "graph_update": "prior()"}],
    "parameters": {"obstacles": 2, "scale": 1}
  })j");
  std::set<std::string> keys;
  for (const MatrixCell& c : a.cells) keys.insert(c.key);
  for (const MatrixCell& c : b.cells) EXPECT_EQ(keys.count(c.key), 1U) << c.json;
  EXPECT_EQ(b.cells[0].config, "mine");
  // Any change that changes the run changes the key.
  const Matrix c = ParseMatrix(R"({"name": "x", "scenarios": ["cluster"], "check_every": 5})");
  EXPECT_EQ(keys.count(c.cells[0].key), 0U);
}

TEST(Matrix, ParsingTwiceGivesTheSameCells) {
  const Matrix a = ParseMatrix(kSmall);
  const Matrix b = ParseMatrix(kSmall);
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_EQ(a.cells[i].json, b.cells[i].json);
    EXPECT_EQ(a.cells[i].key, b.cells[i].key);
  }
  EXPECT_EQ(a.json, b.json);
}

TEST(Matrix, RangesAndIdenticalCellsKeptOnce) {
  const Matrix m = ParseMatrix(R"({
    "name": "r", "scenarios": ["cluster"],
    "configs": [{"stabbing": ["embree_bvh", "rtree"]}, {"graph_update": ["prior", "local"]}],
    "parameters": {"obstacles": {"from": 1, "to": 64, "factor": 2},
                   "obstacle_speed": {"from": 0.1, "to": 0.3, "step": 0.1}}
  })");
  // 3 distinct configs (the default appears twice) x 7 obstacle counts x 3 speeds.
  EXPECT_EQ(m.cells.size(), 3U * 7U * 3U);
  std::vector<int> counts;
  std::vector<double> speeds;
  for (std::size_t i = 0; i < 21; i += 3) counts.push_back(m.cells[i].scenario_options.obstacles);
  for (std::size_t i = 0; i < 3; ++i) speeds.push_back(m.cells[i].scenario_options.obstacle_speed);
  EXPECT_EQ(counts, (std::vector<int>{1, 2, 4, 8, 16, 32, 64}));
  EXPECT_EQ(speeds, (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(m.cells.back().config, "graph_update=local");
}

TEST(Matrix, BatchTicksAndCpuClockAreParametersThatKeepOtherCellsKeys) {
  const std::vector<std::pair<std::string, bool RunConfig::*>> params = {
      {"batch_ticks", &RunConfig::batch_ticks}, {"cpu_clock", &RunConfig::cpu_clock}};
  for (const auto& [name, field] : params) {
    const Matrix m = ParseMatrix(R"({"name": "b", "scenarios": ["cluster"], "parameters": {")" +
                                 name + R"(": [0, 1]}})");
    ASSERT_EQ(m.cells.size(), 2U) << name;
    EXPECT_FALSE(m.cells[0].ToRunConfig().*field) << name;
    EXPECT_TRUE(m.cells[1].ToRunConfig().*field) << name;
    // Off, the cell is the one a matrix without the parameter makes (same key).
    EXPECT_EQ(m.cells[0].key,
              ParseMatrix(R"({"name": "b", "scenarios": ["cluster"]})").cells[0].key)
        << name;
    EXPECT_NE(m.cells[1].json.find("\"" + name + "\":1"), std::string::npos) << name;
    EXPECT_THROW(ParseMatrix(R"({"name": "b", "scenarios": ["cluster"], "parameters": {")" + name +
                             R"(": 2}})"),
                 Error)
        << name;
  }
}

// The real-time memory budget (RunConfig::prefault_mib) is a parameter: at its default the
// cell is the one a matrix without it makes; another value is another cell and seed group
// (never summarised or paired with the default's), named in the group's parameters.
TEST(Matrix, PrefaultMibIsAParameterThatKeepsOtherCellsKeys) {
  const Matrix m = ParseMatrix(R"({"name": "p", "scenarios": ["cluster"], "seeds": [1, 2],
                                   "parameters": {"prefault_mib": [0, 16, 64]}})");
  ASSERT_EQ(m.cells.size(), 6U);
  EXPECT_EQ(m.cells[0].ToRunConfig().prefault_mib, 0);
  EXPECT_EQ(m.cells[2].ToRunConfig().prefault_mib, RunConfig{}.prefault_mib);
  EXPECT_EQ(m.cells[4].ToRunConfig().prefault_mib, 64);
  const Matrix plain = ParseMatrix(R"({"name": "p", "scenarios": ["cluster"], "seeds": [1, 2]})");
  EXPECT_EQ(plain.cells[0].ToRunConfig().prefault_mib, 16);
  EXPECT_EQ(m.cells[2].key, plain.cells[0].key);
  EXPECT_NE(m.cells[0].json.find("\"prefault_mib\":0"), std::string::npos) << m.cells[0].json;
  EXPECT_NE(m.cells[0].group, m.cells[2].group);
  EXPECT_NE(m.cells[4].group, m.cells[2].group);
  std::vector<reports::StoredRun> stored;
  for (const MatrixCell& c : m.cells) {
    reports::StoredRun s;
    s.cell_key = c.key;
    s.record.tick.count = 10;
    s.record.tick.mean_ms = 1.0;
    stored.push_back(s);
  }
  const std::vector<GroupStats> g = MatrixStatistics(m, stored);
  ASSERT_EQ(g.size(), 3U);  // One group per budget, each of its two seeds.
  EXPECT_EQ(g[0].parameters, "prefault_mib=0");
  EXPECT_EQ(g[1].parameters, "");
  EXPECT_EQ(g[2].parameters, "prefault_mib=64");
  EXPECT_EQ(g[0].seeds, 2U);
  for (const char* bad : {"-1", "1025", "1.5", "[]"}) {
    EXPECT_TRUE(testing::ThrowsErrorWith(
        [&] {
          ParseMatrix(std::string(R"({"name": "p", "scenarios": ["cluster"],
                                      "parameters": {"prefault_mib": )") +
                      bad + "}}");
        },
        "'parameters.prefault_mib"))
        << bad;
  }
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [] {
        ParseMatrix(R"({"name": "p", "scenarios": ["cluster"],
                        "parameters": {"prefault_mib": 2000}})");
      },
      "must be in [0, 1024], got 2000"));
}

TEST(Matrix, RootGraphIsAParameterOnByDefault) {
  const Matrix m = ParseMatrix(R"({"name": "r", "scenarios": ["cluster"],
                                   "parameters": {"root_graph": [0, 1]}})");
  ASSERT_EQ(m.cells.size(), 2U);
  EXPECT_FALSE(m.cells[0].ToRunConfig().roadmap.doors.root_graph);
  EXPECT_TRUE(m.cells[1].ToRunConfig().roadmap.doors.root_graph);
  EXPECT_NE(m.cells[0].json.find("\"root_graph\":0"), std::string::npos);
  // On, the cell is the one a matrix without the parameter makes (same key).
  EXPECT_EQ(m.cells[1].key, ParseMatrix(R"({"name": "r", "scenarios": ["cluster"]})").cells[0].key);
  EXPECT_THROW(ParseMatrix(R"({"name": "r", "scenarios": ["cluster"],
                               "parameters": {"root_graph": 2}})"),
               Error);
}

// A configuration's own parameters replace the matrix's, for it alone.
TEST(Matrix, ConfigurationsMayCarryTheirOwnParameters) {
  const Matrix m = ParseMatrix(R"({"name": "p", "scenarios": ["cluster"],
      "parameters": {"ticks": [5, 6]},
      "configs": [{"name": "paper", "parameters": {"root_graph": 0, "ticks": 7}},
                  {"name": "default"}]})");
  ASSERT_EQ(m.cells.size(), 3U);
  EXPECT_EQ(m.cells[0].config, "paper");
  EXPECT_FALSE(m.cells[0].Switch("root_graph"));
  EXPECT_EQ(m.cells[0].scenario_options.ticks, 7);
  EXPECT_TRUE(m.cells[1].Switch("root_graph"));
  EXPECT_EQ(m.cells[1].scenario_options.ticks, 5);
  EXPECT_EQ(m.cells[2].scenario_options.ticks, 6);
  try {
    ParseMatrix(R"({"name": "p", "scenarios": ["cluster"],
                    "configs": [{"name": "a", "parameters": {"nope": 1}}]})");
    FAIL() << "an unknown parameter of a configuration must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("configs[0].parameters.nope"), std::string::npos)
        << e.what();
  }
}

// A combination a declared capability rules out is refused when the matrix is read, naming
// the configuration's path, both specs and the fix; the compatible entries of the same file
// are not enough to let it through.
TEST(Matrix, RefusesAnIncompatibleCellAtParseTime) {
  const std::string text = R"j({
    "name": "c", "scenarios": ["cluster"],
    "configs": [{"door": "chebyshev"}, {"door": ["chebyshev", "centroid"]}]
  })j";
  try {
    ParseMatrix(text, "m.json");
    FAIL() << "a centroid door with prior(reuse_doors=true) was accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("m.json: 'configs[1]'"), std::string::npos) << what;
    EXPECT_NE(what.find("door=centroid"), std::string::npos) << what;
    EXPECT_NE(what.find("reuses largest-ball doors"), std::string::npos) << what;
    EXPECT_NE(what.find("prior(reuse_doors=true"), std::string::npos) << what;
    EXPECT_NE(what.find("prior(reuse_doors=false)"), std::string::npos) << what;
  }
  // The same door with an updater that does not reuse doors is fine.
  EXPECT_EQ(ParseMatrix(R"j({"name": "c", "scenarios": ["cluster"],
    "variants": {"door": "centroid", "graph_update": ["local", "prior(reuse_doors=false)"]}})j")
                .cells.size(),
            2U);
}

TEST(Matrix, ToRunConfigCarriesEverySetting) {
  const Matrix m = ParseMatrix(R"j({
    "name": "c", "scenarios": ["cluster"], "seeds": [7],
    "configs": [{"name": "n", "seed_generator": "firi", "redundancy": "lp",
                 "stabbing": "segment_tree(leaf=16)", "graph_update": "local"}],
    "parameters": {"coverage": 0.5, "scale": 0.3, "ticks": 9, "robot_radius": 0.3},
    "check_every": 3, "threads": 2
  })j");
  ASSERT_EQ(m.cells.size(), 1U);
  const MatrixCell& c = m.cells[0];
  const RunConfig r = c.ToRunConfig();
  EXPECT_EQ(r.config, "n");
  using variants::Seam;
  EXPECT_EQ(r.variants[Seam::kSeedGenerator].rfind("firi", 0), 0U);
  EXPECT_EQ(r.variants[Seam::kRedundancy].rfind("lp", 0), 0U);
  EXPECT_NE(r.variants[Seam::kStabbing].find("leaf=16"), std::string::npos);
  EXPECT_EQ(r.variants[Seam::kGraphUpdate], "local");
  // Absent seams are the named default configuration's, as in RunConfig{}.
  EXPECT_EQ(r.variants[Seam::kQuery], NamedConfig("default").variants[Seam::kQuery]);
  EXPECT_EQ(r.variants[Seam::kDoor], RunConfig{}.variants[Seam::kDoor]);
  EXPECT_EQ(r.check_every, 3);
  EXPECT_EQ(r.threads, 2);
  EXPECT_DOUBLE_EQ(r.polyhedronization.target_coverage, 0.5);
  EXPECT_DOUBLE_EQ(c.scenario_options.scale, 0.3);
  EXPECT_EQ(c.scenario_options.ticks, 9);
  EXPECT_DOUBLE_EQ(c.scenario_options.robot_radius, 0.3);
  EXPECT_EQ(c.seed, 7U);
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expected;  // Substring of the error.
  // The case's name, not its bytes (which would change the ctest names from build to build).
  friend void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }
};

class BadMatrix : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadMatrix, IsAnErrorNamingTheKey) {
  const BadCase& c = GetParam();
  try {
    ParseMatrix(c.text, "m.json");
    FAIL() << "expected an error containing: " << c.expected;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(c.expected), std::string::npos) << what;
    EXPECT_EQ(what.rfind("m.json: ", 0), 0U) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadMatrix,
    ::testing::Values(
        BadCase{"not_json", "{", "is not valid JSON"},
        BadCase{"not_object", "[1]", "must be a JSON object"},
        BadCase{"unknown_key", R"({"name":"a","scenarios":["cluster"],"colour":1})",
                "'colour' is not a known key"},
        BadCase{"missing_name", R"({"scenarios":["cluster"]})", "'name' is missing"},
        BadCase{"bad_name", R"({"name":"a/b","scenarios":["cluster"]})", "'name' must be"},
        BadCase{"empty_scenarios", R"({"name":"a","scenarios":[]})",
                "'scenarios' must not be empty"},
        BadCase{"unknown_scenario", R"({"name":"a","scenarios":["cluster","moon"]})",
                "'scenarios[1]' unknown scenario 'moon'; valid: cluster"},
        BadCase{"unknown_variant",
                R"({"name":"a","scenarios":["cluster"],"variants":{"stabbing":["brute","nope"]}})",
                "'variants.stabbing[1]' unknown stabbing variant 'nope'"},
        BadCase{
            "unknown_variant_param",
            R"j({"name":"a","scenarios":["cluster"],"variants":{"stabbing":"segment_tree(leef=8)"}})j",
            "leef"},
        BadCase{"unknown_seam", R"({"name":"a","scenarios":["cluster"],"variants":{"index":"x"}})",
                "'variants.index' is not a known key"},
        BadCase{"config_key",
                R"({"name":"a","scenarios":["cluster"],"configs":[{"stabbing":"brute","x":1}]})",
                "'configs[0].x' is not a known key"},
        BadCase{"both", R"({"name":"a","scenarios":["cluster"],"configs":[{}],"variants":{}})",
                "cannot be combined"},
        BadCase{"empty_seeds", R"({"name":"a","scenarios":["cluster"],"seeds":[]})",
                "'seeds' must not be empty"},
        BadCase{"negative_seed", R"({"name":"a","scenarios":["cluster"],"seeds":[-1]})",
                "'seeds[0]' must be in"},
        BadCase{"repeated_seed", R"({"name":"a","scenarios":["cluster"],"seeds":[1,1]})",
                "'seeds[1]' repeats"},
        BadCase{"unknown_parameter",
                R"({"name":"a","scenarios":["cluster"],"parameters":{"speed":[1]}})",
                "'parameters.speed' is not a known key"},
        BadCase{"scale_out_of_range",
                R"({"name":"a","scenarios":["cluster"],"parameters":{"scale":[1,5]}})",
                "'parameters.scale[1]' must be in (0, 4], got 5"},
        BadCase{"fractional_ticks",
                R"({"name":"a","scenarios":["cluster"],"parameters":{"ticks":1.5}})",
                "'parameters.ticks' must be an integer"},
        BadCase{
            "empty_range",
            R"({"name":"a","scenarios":["cluster"],"parameters":{"obstacles":{"from":4,"to":1,"step":1}}})",
            "'parameters.obstacles' is an empty range"},
        BadCase{
            "zero_step",
            R"({"name":"a","scenarios":["cluster"],"parameters":{"obstacles":{"from":1,"to":4,"step":0}}})",
            "'parameters.obstacles.step' must be > 0"},
        BadCase{"range_keys",
                R"({"name":"a","scenarios":["cluster"],"parameters":{"scale":{"from":1,"to":2}}})",
                "exactly one of 'step' or 'factor'"},
        BadCase{"unknown_order", R"({"name":"a","scenarios":["cluster"],"order":"random"})",
                "'order' unknown order 'random'; valid: configs, rounds"},
        BadCase{"order_not_string", R"({"name":"a","scenarios":["cluster"],"order":1})",
                "'order' must be a string"},
        BadCase{"bad_threads", R"({"name":"a","scenarios":["cluster"],"threads":-2})",
                "'threads' must be in [0, 1024]"},
        // A hundred bytes of ranges that would expand to 9e8 cells (memory) before any run.
        BadCase{
            "too_many_cells",
            R"({"name":"a","scenarios":["cluster"],"seeds":{"from":0,"count":100000},"parameters":{"scale":{"from":0.1,"to":1,"step":0.0001}}})",
            "cells, more than the limit of 100000: split it"},
        BadCase{"empty_spec_list",
                R"({"name":"a","scenarios":["cluster"],"configs":[{"redundancy":[]}]})",
                "'configs[0].redundancy' must not be empty"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// A range through subnormal numbers is read like any other (it threw std::out_of_range from
// the rounding's std::stod, not a dfsr::Error).
TEST(Matrix, SubnormalRangesAreRead) {
  const Matrix m = ParseMatrix(
      R"({"name":"a","scenarios":["cluster"],"parameters":{"robot_radius":{"from":1e-320,"to":3e-320,"step":1e-320}}})");
  ASSERT_FALSE(m.cells.empty());
  for (const MatrixCell& c : m.cells) {
    EXPECT_GT(c.scenario_options.robot_radius, 0.0);
    EXPECT_LT(c.scenario_options.robot_radius, 1e-319);
  }
}

TEST(Matrix, ShardsPartitionTheCellsExactly) {
  for (std::size_t n = 1; n <= 6; ++n) {
    std::vector<int> seen(23, 0);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i : ShardCells(23, k, n)) ++seen[i];
    for (int s : seen) EXPECT_EQ(s, 1) << "n = " << n;
  }
  EXPECT_EQ(ShardCells(5, 1, 2), (std::vector<std::size_t>{1, 3}));
  EXPECT_THROW(ShardCells(5, 2, 2), Error);
  EXPECT_THROW(ShardCells(5, 0, 0), Error);
}

TEST(Matrix, ShippedConfigsParse) {
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kConfigs)) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    const Matrix m = LoadMatrix(entry.path().string());
    EXPECT_EQ(m.name, entry.path().stem().string()) << "name matches the file";
    EXPECT_FALSE(m.cells.empty());
  }
  EXPECT_GE(files, 7U);
  EXPECT_EQ(LoadMatrix((kConfigs / "smoke.json").string()).cells.size(), 27U);
}

TEST(Matrix, AllVariantsNamesEveryRegisteredVariant) {
  variants::RegisterBuiltinVariants();
  const Matrix m = LoadMatrix((kConfigs / "all_variants.json").string());
  std::set<std::string> seen;
  for (const MatrixCell& c : m.cells) {
    for (const variants::SeamInfo& info : variants::Seams()) {
      const std::string& s = c.variants[info.seam];
      seen.insert(std::string(info.key) + ":" + s.substr(0, s.find('(')));
    }
  }
  for (const variants::SeamInfo& info : variants::Seams())
    for (const std::string& n : variants::VariantNames(info.seam))
      EXPECT_EQ(seen.count(std::string(info.key) + ":" + n), 1U) << n << " is not in the matrix";
}

// The ablation (issue 10) steps from faithful to default: it must start at the named
// faithful configuration, end at default, and turn each switch on alone on top of faithful.
TEST(Matrix, AblationGoesFromFaithfulToDefaultAndHasEverySwitchAlone) {
  variants::RegisterBuiltinVariants();
  const Matrix m = LoadMatrix((kConfigs / "ablation.json").string());
  const RunConfig faithful = NamedConfig("faithful");
  auto on_count = [](const MatrixCell& c) {
    std::size_t n = 0;
    for (const auto& [name, on] : c.switches) n += on ? 1 : 0;
    return n;
  };
  bool saw_faithful = false, saw_default = false;
  std::set<std::string> alone;
  for (const MatrixCell& c : m.cells) {
    EXPECT_EQ(c.switches.size(), Switches().size()) << c.config;
    if (c.config == "faithful") {
      saw_faithful = true;
      EXPECT_EQ(c.variants, faithful.variants);
      for (const SwitchInfo& s : Switches())
        EXPECT_EQ(c.switches.at(s.name), s.get(faithful)) << s.name;
    }
    if (c.config.find("(= default)") != std::string::npos) {
      saw_default = true;
      EXPECT_EQ(c.variants, DefaultVariants());
      EXPECT_EQ(on_count(c), Switches().size());
    }
    if (c.variants == faithful.variants && on_count(c) == 1)
      for (const auto& [name, on] : c.switches)
        if (on) alone.insert(name);
  }
  EXPECT_TRUE(saw_faithful);
  EXPECT_TRUE(saw_default);
  for (const SwitchInfo& s : Switches())
    EXPECT_EQ(alone.count(s.name), 1U) << s.name << " has no row alone on top of faithful";
}

TEST(Matrix, MissingFileIsAnError) {
  EXPECT_TRUE(
      testing::ThrowsErrorWith([] { LoadMatrix("/nonexistent/m.json"); }, "/nonexistent/m.json"));
}

TEST(MatrixStats, MedianIqrAndCv) {
  const SeedSummary s = SeedSummary::Of({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.n, 4U);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.q1, 1.75);
  EXPECT_DOUBLE_EQ(s.q3, 3.25);
  EXPECT_DOUBLE_EQ(s.iqr(), 1.5);
  EXPECT_NEAR(s.cv, std::sqrt(5.0 / 3.0) / 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(SeedSummary::Of({3.0}).cv, 0.0);
  EXPECT_EQ(SeedSummary::Of({}).n, 0U);
}

TEST(MatrixStats, GroupsStoredSeedsAndWarnsOnHighCv) {
  const Matrix m = ParseMatrix(
      R"({"name":"s","scenarios":["cluster"],"seeds":[1,2,3],"variants":{"stabbing":["brute","rtree"]}})");
  std::vector<reports::StoredRun> stored;
  const double tick_ms[] = {1.0, 1.1, 0.9, 1.0, 5.0, 0.2};
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    reports::StoredRun s;
    s.cell_key = m.cells[i].key;
    s.record.tick.count = 10;
    s.record.tick.mean_ms = tick_ms[i];
    stored.push_back(s);
  }
  stored.pop_back();  // rtree seed 3 not stored yet.
  const std::vector<GroupStats> g = MatrixStatistics(m, stored);
  ASSERT_EQ(g.size(), 2U);
  EXPECT_EQ(g[0].seeds, 3U);
  EXPECT_EQ(g[1].seeds, 2U);
  EXPECT_EQ(g[1].expected, 3U);
  EXPECT_DOUBLE_EQ(g[0].tick_ms.median, 1.0);
  EXPECT_LT(g[0].tick_ms.cv, kNoisyCv);
  EXPECT_GT(g[1].tick_ms.cv, kNoisyCv);
  const std::string text = StatisticsText(g);
  EXPECT_NE(text.find("in 1 of 2 cells (highest"), std::string::npos) << text;
  EXPECT_NE(text.find("cluster stabbing=rtree)"), std::string::npos) << text;
  EXPECT_EQ(StatisticsText({g[0]}).find("warning"), std::string::npos);
}

TEST(MatrixStats, KnownMissesAreAFindingNotAFailure) {
  const Matrix m = ParseMatrix(
      R"({"name":"s","scenarios":["cluster"],"seeds":[1,2],"variants":{"stabbing":["brute","rtree","segment_tree"]}})");
  ASSERT_EQ(m.cells.size(), 6U);
  std::vector<reports::StoredRun> stored;
  for (const MatrixCell& c : m.cells) {
    reports::StoredRun s;
    s.cell_key = c.key;
    s.record.checks.checked_events = 5;
    stored.push_back(s);
  }
  // rtree: one known miss in each seed (an inexact query's, checked); segment_tree: a
  // violation no known miss explains in its second seed.
  for (std::size_t i : {2U, 3U}) stored[i].record.checks = {5, 1, 0, 0, 1};
  stored[5].record.checks = {5, 2, 0, 0, 1};
  const std::vector<GroupStats> g = MatrixStatistics(m, stored);
  ASSERT_EQ(g.size(), 3U);
  EXPECT_EQ(g[0].ChecksText(), "ok");
  EXPECT_EQ(g[1].ChecksText(), "ok, 2 known misses");
  EXPECT_EQ(g[2].ChecksText(), "FAILED");
  stored[3].record.checks = {5, 0, 0, 0, 0};
  EXPECT_EQ(MatrixStatistics(m, stored)[1].ChecksText(), "ok, 1 known miss");
  const std::string text = StatisticsText(g);
  EXPECT_NE(text.find("ok, 2 known misses"), std::string::npos) << text;
  EXPECT_NE(text.find("FAILED"), std::string::npos) << text;
}

TEST(MatrixStats, WarnsAboutFrequencyScalingGovernors) {
  const fs::path dir = fs::temp_directory_path() / ("dfsr_sysfs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  EXPECT_TRUE(MachineNoiseWarnings(dir.string()).empty()) << "no sysfs: no warning";
  for (const auto& [cpu, gov] :
       {std::pair{"cpu0", "powersave"}, std::pair{"cpu1", "performance"}}) {
    fs::create_directories(dir / cpu / "cpufreq");
    std::ofstream(dir / cpu / "cpufreq" / "scaling_governor") << gov << "\n";
  }
  fs::create_directories(dir / "cpufreq");  // Not a CPU.
  const auto w = MachineNoiseWarnings(dir.string());
  ASSERT_EQ(w.size(), 1U);
  EXPECT_NE(w[0].find("'powersave'"), std::string::npos) << w[0];
  fs::remove_all(dir);
}

TEST(MatrixStats, TimingNoiseOfFixedWork) {
  const SeedSummary s = MeasureTimingNoise(5, 2.0);
  EXPECT_EQ(s.n, 5U);
  EXPECT_GT(s.median, 0.0);  // About 2 ms each; a loaded machine stretches it.
  EXPECT_LT(s.median, 1.0);
  EXPECT_GE(s.cv, 0.0);
}

TEST(ScenarioOptions, RobotRadiusAndObstacleSpeedAreRecorded) {
  datasets::ScenarioOptions o;
  o.scale = 0.2;
  o.ticks = 3;
  const datasets::Scenario base = datasets::MakeScenario("cluster", 4, o);
  o.robot_radius = 0.35;
  o.obstacle_speed = 2.0;
  const datasets::Scenario fast = datasets::MakeScenario("cluster", 4, o);
  EXPECT_DOUBLE_EQ(fast.robot_radius, 0.35);
  ASSERT_EQ(base.obstacles.size(), fast.obstacles.size());
  for (std::size_t i = 0; i < base.obstacles.size(); ++i) {
    EXPECT_DOUBLE_EQ(fast.obstacles[i].speed, 2.0 * base.obstacles[i].speed);
    EXPECT_EQ(fast.obstacles[i].waypoints, base.obstacles[i].waypoints) << "same paths";
  }
  EXPECT_EQ(fast.parameters.at("robot_radius"), "0.35");
  EXPECT_EQ(fast.parameters.at("obstacle_speed"), "2");
  EXPECT_EQ(base.parameters.at("obstacle_speed"), "1");
  o.obstacle_speed = 0.0;
  EXPECT_THROW(datasets::MakeScenario("cluster", 4, o), Error);
  o.obstacle_speed = 1.0;
  o.robot_radius = -1.0;
  EXPECT_THROW(datasets::MakeScenario("cluster", 4, o), Error);
}

// The paper's way (every door by its own LP) in `paper`, `baseline` and `faithful`; the
// shortcut in `default`. The door point is `chebyshev` but in `faithful` (the paper's centroid).
TEST(NamedConfigs, OnlyDefaultAnswersDoorsFromTheRootGraph) {
  EXPECT_TRUE(NamedConfig("default").roadmap.doors.root_graph);
  EXPECT_FALSE(NamedConfig("paper").roadmap.doors.root_graph);
  EXPECT_FALSE(NamedConfig("baseline").roadmap.doors.root_graph);
  EXPECT_FALSE(NamedConfig("faithful").roadmap.doors.root_graph);
  for (const std::string& name : NamedConfigNames())
    EXPECT_EQ(NamedConfig(name).variants[variants::Seam::kDoor],
              name == "faithful" ? "centroid" : "chebyshev")
        << name;
}

}  // namespace
}  // namespace dfsr::bench
