// Navigation results in the results database: a navigation.jsonl line through the database
// and back, re-import idempotence, bad lines, and `dfsr report`'s navigation tables computed
// from the stored trials.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dfsr/reports/navigation_record.hpp"
#include "dfsr/reports/report.hpp"
#include "dfsr/reports/results_db.hpp"
#include "support/expect_error.hpp"

namespace dfsr::reports {
namespace {

namespace fs = std::filesystem;

// A navigation.jsonl line as dfsr navigate writes it (apps/navigate_command.cpp).
std::string Line(const std::string& scenario, double prediction, int index, bool success,
                 int collisions, std::vector<double> trajectory_ms) {
  nlohmann::json cell = {{"scenario", scenario},
                         {"config", "default"},
                         {"experiment", "random"},
                         {"seed", 7},
                         {"scale", 0.5},
                         {"v_max", 1.0},
                         {"a_max", 3.0},
                         {"prediction", prediction},
                         {"warm_start", true},
                         {"trials", 3},
                         {"search", "astar(weight=1)"},
                         {"linear_solver", "cholmod(mode=auto)"}};
  const std::size_t n = trajectory_ms.size();
  nlohmann::json j = {
      {"cell", cell},
      {"cell_key", CellKeyOf(cell.dump())},
      {"context",
       {{"commit", "abc"},
        {"compiler", "g++ 12"},
        {"flags", "-O3"},
        {"cpu", "test cpu"},
        {"threads", 1},
        {"date", "2026-12-15T07:00:00Z"},
        {"host", "h"}}},
      {"index", index},
      {"start", {1.0, 2.0, 0.5}},
      {"goal", {4.0, -1.0, 1.5}},
      {"reached", success || collisions > 0},
      {"success", success},
      {"collisions", collisions},
      {"static_collisions", 0},
      {"obstacle_collisions", collisions},
      {"time_s", 10.0 + index},
      {"flown_m", 5.0 + index},
      {"shortest_m", index == 2 ? nlohmann::json(nullptr) : nlohmann::json(4.0 + index)},
      {"initial_corridor_m", 5.5},
      {"replans", n},
      {"replan_failures", 0},
      {"stops", 0},
      {"fallbacks", 0},
      {"update_ms", std::vector<double>(n, 1.0)},
      {"search_ms", std::vector<double>(n, 0.5)},
      {"trajectory_ms", trajectory_ms},
      {"qp_iterations", std::vector<int>(n, 120)},
      {"qp_attempts", std::vector<int>(n, 1)},
      {"failure", success ? "" : "time limit"}};
  return j.dump();
}

class NavigationResultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dfsr_nav_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(NavigationResultsTest, ATrialGoesThroughTheDatabaseAndBack) {
  const NavigationTrialRecord in =
      NavigationTrialFromJson(Line("cluster", 1.0, 2, false, 2, {3.0, 40.0}));
  const std::string path = (dir_ / "r.db").string();
  {
    ResultsDb db(path);
    db.InsertNavigation({in});
    db.InsertNavigation({in});  // Re-import: replaced, not doubled.
  }
  ResultsDbOptions ro;
  ro.read_only = true;
  const std::vector<NavigationTrialRecord> out = ResultsDb(path, ro).ReadNavigation();
  ASSERT_EQ(out.size(), 1u);
  const NavigationTrialRecord& r = out[0];
  EXPECT_EQ(r.cell, in.cell);
  EXPECT_EQ(r.cell_key, in.cell_key);
  EXPECT_EQ(r.context.commit, "abc");
  EXPECT_EQ(r.context.cpu, "test cpu");
  EXPECT_EQ(r.context.flags, "-O3");
  EXPECT_EQ(r.scenario, "cluster");
  EXPECT_EQ(r.search, "astar(weight=1)");
  EXPECT_EQ(r.linear_solver, "cholmod(mode=auto)");
  EXPECT_DOUBLE_EQ(r.prediction_s, 1.0);
  EXPECT_EQ(r.seed, 7);
  EXPECT_EQ(r.index, 2);
  EXPECT_EQ(r.goal, in.goal);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.collisions, 2);
  EXPECT_EQ(r.obstacle_collisions, 2);
  EXPECT_TRUE(std::isnan(r.shortest_m));  // null in, NULL stored, NaN out.
  EXPECT_EQ(r.failure, "time limit");
  ASSERT_EQ(r.replan_samples.size(), 2u);
  EXPECT_DOUBLE_EQ(r.replan_samples[1].trajectory_ms, 40.0);
  EXPECT_DOUBLE_EQ(r.replan_samples[1].latency_ms(), 41.5);
  EXPECT_EQ(r.replan_samples[0].qp_iterations, 120);
}

TEST_F(NavigationResultsTest, SwitchesAndCollisionEpisodesGoThroughTheDatabaseAndBack) {
  nlohmann::json j = nlohmann::json::parse(Line("real", 0.0, 1, false, 1, {2.0}));
  j["cell"]["replan_trigger"] = "trajectory_invalid";
  j["cell"]["tick_margin"] = true;
  j["cell_key"] = CellKeyOf(j["cell"].dump());
  j["collision_episodes"] = nlohmann::json::array({{{"t", 3.5},
                                                    {"cause", "stale_tick"},
                                                    {"position", {1.0, 2.0, 0.5}},
                                                    {"velocity", {0.5, 0.0, 0.0}},
                                                    {"obstacle", 4},
                                                    {"since_tick_s", 0.07},
                                                    {"since_replan_s", nullptr},
                                                    {"in_roadmap_leaf", true},
                                                    {"in_corridor", true},
                                                    {"holding", false},
                                                    {"covered_at_tick", false},
                                                    {"obstacle_normal_speed", -0.1},
                                                    {"robot_normal_speed", -0.4},
                                                    {"closing_speed", 0.3}}});
  const NavigationTrialRecord in = NavigationTrialFromJson(j.dump());
  EXPECT_EQ(in.replan_trigger, "trajectory_invalid");
  EXPECT_TRUE(in.tick_margin);
  // A record written before the switches existed reads as the paper's.
  const NavigationTrialRecord old = NavigationTrialFromJson(Line("real", 0.0, 1, true, 0, {}));
  EXPECT_EQ(old.replan_trigger, "corridor_changed");
  EXPECT_FALSE(old.tick_margin);
  EXPECT_TRUE(old.collision_episodes.empty());
  const std::string path = (dir_ / "r.db").string();
  ResultsDb(path).InsertNavigation({in, in});
  const std::vector<NavigationTrialRecord> out = ResultsDb(path).ReadNavigation();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].replan_trigger, "trajectory_invalid");
  EXPECT_TRUE(out[0].tick_margin);
  ASSERT_EQ(out[0].collision_episodes.size(), 1u);
  const NavigationCollision& c = out[0].collision_episodes[0];
  EXPECT_EQ(c.cause, "stale_tick");
  EXPECT_EQ(c.obstacle, 4);
  EXPECT_DOUBLE_EQ(c.position[1], 2.0);
  EXPECT_DOUBLE_EQ(c.since_tick_s, 0.07);
  EXPECT_TRUE(std::isnan(c.since_replan_s));
  EXPECT_TRUE(c.in_corridor);
  EXPECT_FALSE(c.covered_at_tick);
  EXPECT_DOUBLE_EQ(c.closing_speed, 0.3);
}

TEST_F(NavigationResultsTest, BadLinesAreErrorsNamingTheProblem) {
  EXPECT_TRUE(testing::ThrowsErrorWith([] { NavigationTrialFromJson("{"); }, "navigation record"));
  nlohmann::json j = nlohmann::json::parse(Line("cluster", 0.0, 0, true, 0, {1.0}));
  j["cell_key"] = "0000000000000000";
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { NavigationTrialFromJson(j.dump()); }, "cell_key"));
  j = nlohmann::json::parse(Line("cluster", 0.0, 0, true, 0, {1.0}));
  j["search_ms"] = {1.0, 2.0};
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { NavigationTrialFromJson(j.dump()); }, "length"));
  j.erase("context");
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { NavigationTrialFromJson(j.dump()); }, "context"));
}

TEST_F(NavigationResultsTest, TheReportRendersTheNavigationAndPredictionTables) {
  const std::string path = (dir_ / "r.db").string();
  {
    ResultsDb db(path);
    std::vector<NavigationTrialRecord> t;
    // Without prediction: 3 trials, 2 successes; with: the same pairs, 3 successes, and a
    // fourth pair only it flew (left out of the comparison).
    t.push_back(NavigationTrialFromJson(Line("sparse", 0.0, 0, true, 0, {10.0, 20.0})));
    t.push_back(NavigationTrialFromJson(Line("sparse", 0.0, 1, false, 1, {30.0})));
    t.push_back(NavigationTrialFromJson(Line("sparse", 0.0, 2, true, 0, {})));
    for (int i = 0; i < 4; ++i)
      t.push_back(NavigationTrialFromJson(Line("sparse", 1.5, i, true, 0, {5.0})));
    db.InsertNavigation(t);
  }
  ReportRequest req;
  req.db_path = path;
  req.out_dir = (dir_ / "report").string();
  req.plots = false;
  const ReportResult res = WriteReport(req);
  EXPECT_EQ(res.runs, 0u);
  EXPECT_EQ(res.navigation_trials, 7u);
  std::ifstream in(res.markdown);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string md = ss.str();
  EXPECT_NE(md.find("## Navigation"), std::string::npos);
  EXPECT_NE(md.find("commit `abc`"), std::string::npos);
  // Cell without prediction: 2/3 successes, 1 collision, latencies 11.5, 21.5, 31.5 ms: median
  // 21.5, update share 3/64.5.
  EXPECT_NE(md.find("| sparse | random | astar(weight=1) | cholmod(mode=auto) | 0 | on | 3 | 2/3 | "
                    "1 (0/1) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("21.500"), std::string::npos);
  EXPECT_NE(md.find("| 4 | 4/4 | 0 (0/0) |"), std::string::npos);
  // The comparison: three common pairs in both rows.
  EXPECT_NE(md.find("| sparse | 0 | 3 | 2/3 | 1 (0/1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| sparse | 1.5 | 3 | 3/3 | 0 (0/0) |"), std::string::npos) << md;
  bool csv = false;
  for (const std::string& c : res.csv)
    csv |= c.find("navigation_prediction.csv") != std::string::npos;
  EXPECT_TRUE(csv);
}

}  // namespace
}  // namespace dfsr::reports
