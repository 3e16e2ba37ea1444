// Navigation results in the results database: a navigation.jsonl line through the database
// and back, re-import idempotence, bad lines, and `dfsr report`'s navigation tables computed
// from the stored trials; the trials' pictures (snapshots) through JSON and the database, and
// the report's pictures drawn from them, checked by their pixels.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <sqlite3.h>

#include "dfsr/geometry/polytope_geometry.hpp"
#include "dfsr/geometry/rng.hpp"
#include "dfsr/reports/navigation_pictures.hpp"
#include "dfsr/reports/navigation_record.hpp"
#include "dfsr/reports/navigation_report.hpp"
#include "dfsr/reports/report.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/viz/corridor_figure.hpp"
#include "support/expect_error.hpp"

namespace dfsr::reports {
namespace {

namespace fs = std::filesystem;

// A navigation.jsonl line as dfsr navigate writes it (apps/navigate_command.cpp).
std::string Line(const std::string& scenario, double prediction, int index, bool success,
                 int collisions, std::vector<double> trajectory_ms,
                 const std::string& experiment = "random") {
  nlohmann::json cell = {{"scenario", scenario},
                         {"config", "default"},
                         {"experiment", experiment},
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
  // The report of the database at `path` into dir_/report (no plots), and its Markdown.
  ReportResult Report(const std::string& path, std::string* markdown = nullptr) {
    ReportRequest req;
    req.db_path = path;
    req.out_dir = (dir_ / "report").string();
    req.plots = false;
    ReportResult res = WriteReport(req);
    std::ifstream in(res.markdown);
    std::stringstream ss;
    ss << in.rdbuf();
    if (markdown) *markdown = ss.str();
    return res;
  }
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
  j["cell"]["evade"] = true;
  j["cell"]["evade_sweep"] = true;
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
  EXPECT_TRUE(in.evade_sweep);
  // A record written before the switches existed reads as the paper's.
  const NavigationTrialRecord old = NavigationTrialFromJson(Line("real", 0.0, 1, true, 0, {}));
  EXPECT_EQ(old.replan_trigger, "corridor_changed");
  EXPECT_FALSE(old.tick_margin);
  EXPECT_FALSE(old.evade_sweep);
  EXPECT_TRUE(old.collision_episodes.empty());
  const std::string path = (dir_ / "r.db").string();
  ResultsDb(path).InsertNavigation({in, in});
  const std::vector<NavigationTrialRecord> out = ResultsDb(path).ReadNavigation();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].replan_trigger, "trajectory_invalid");
  EXPECT_TRUE(out[0].tick_margin);
  EXPECT_TRUE(out[0].evade_sweep);
  // The summary table names the evasion as --evade does.
  EXPECT_NE(RenderMarkdown(NavigationCellTable(out)).find("| sweep |"), std::string::npos)
      << RenderMarkdown(NavigationCellTable(out));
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

TEST_F(NavigationResultsTest, TheUnavoidabilityCertificateGoesThroughTheDatabaseAndBack) {
  nlohmann::json j = nlohmann::json::parse(Line("real", 0.0, 1, false, 2, {2.0}));
  nlohmann::json e = {{"t", 3.5},
                      {"cause", "obstacle_overtook_robot"},
                      {"position", {1.0, 2.0, 0.5}},
                      {"velocity", {0.0, 0.0, 0.0}},
                      {"obstacle", 0},
                      {"since_tick_s", 0.07},
                      {"since_replan_s", nullptr},
                      {"in_roadmap_leaf", false},
                      {"in_corridor", false},
                      {"holding", true},
                      {"covered_at_tick", true},
                      {"obstacle_normal_speed", 1.3},
                      {"robot_normal_speed", 0.0},
                      {"closing_speed", 1.3}};
  nlohmann::json certified = e, not_certified = e;
  certified["unavoidable_from_s"] = 0.5;
  not_certified["unavoidable_from_s"] = 0.0;
  j["collision_episodes"] = nlohmann::json::array({certified, not_certified});
  const NavigationTrialRecord in = NavigationTrialFromJson(j.dump());
  ASSERT_EQ(in.collision_episodes.size(), 2u);
  EXPECT_DOUBLE_EQ(in.collision_episodes[0].unavoidable_from_s, 0.5);
  // A line written before the certificate: not computed (NaN), not "not certified".
  j["collision_episodes"] = nlohmann::json::array({e});
  EXPECT_TRUE(
      std::isnan(NavigationTrialFromJson(j.dump()).collision_episodes[0].unavoidable_from_s));
  const std::string path = (dir_ / "r.db").string();
  ResultsDb(path).InsertNavigation({in});
  std::vector<NavigationTrialRecord> out = ResultsDb(path).ReadNavigation();
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].collision_episodes.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].collision_episodes[0].unavoidable_from_s, 0.5);
  EXPECT_DOUBLE_EQ(out[0].collision_episodes[1].unavoidable_from_s, 0.0);
  const Table t = NavigationCellTable(out);
  const auto column = std::find(t.header.begin(), t.header.end(), "certified unavoidable >= 0.5 s");
  ASSERT_NE(column, t.header.end());
  EXPECT_EQ(t.rows.at(0).at(static_cast<std::size_t>(column - t.header.begin())), "1");
  // A database from before the column: read-only it reads NaN; opened to write, it gains it.
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "ALTER TABLE navigation_collisions DROP COLUMN unavoidable_from_s",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  ResultsDbOptions ro;
  ro.read_only = true;
  out = ResultsDb(path, ro).ReadNavigation();
  ASSERT_EQ(out.at(0).collision_episodes.size(), 2u);
  EXPECT_TRUE(std::isnan(out[0].collision_episodes[0].unavoidable_from_s));
  EXPECT_EQ(
      NavigationCellTable(out).rows.at(0).at(static_cast<std::size_t>(column - t.header.begin())),
      std::string(kNoValue));
  ResultsDb(path).InsertNavigation({in});
  out = ResultsDb(path).ReadNavigation();
  EXPECT_DOUBLE_EQ(out.at(0).collision_episodes.at(0).unavoidable_from_s, 0.5);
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
  std::string md;
  const ReportResult res = Report(path, &md);
  EXPECT_EQ(res.runs, 0u);
  EXPECT_EQ(res.navigation_trials, 7u);
  EXPECT_NE(md.find("## Navigation"), std::string::npos);
  EXPECT_NE(md.find("commit `abc`"), std::string::npos);
  // Cell without prediction: 2/3 successes, 1 collision, latencies 11.5, 21.5, 31.5 ms: median
  // 21.5, update share 3/64.5.
  EXPECT_NE(md.find("| sparse | random | astar(weight=1) | cholmod(mode=auto) | 0 | on | "
                    "corridor_changed | off | off | 3 | 2/3 | 1 (0/1) | — | unclassified 1 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("21.500"), std::string::npos);
  // Records without collision episodes (written before the causes) and no collision: 0.
  EXPECT_NE(md.find("| 4 | 4/4 | 0 (0/0) | 0 | — |"), std::string::npos);
  // The comparison: three common pairs in both rows.
  EXPECT_NE(md.find("| sparse | corridor_changed | off | off | 0 | 3 | 2/3 | 1 (0/1) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| sparse | corridor_changed | off | off | 1.5 | 3 | 3/3 | 0 (0/0) |"),
            std::string::npos)
      << md;
  bool csv = false;
  for (const std::string& c : res.csv)
    csv |= c.find("navigation_prediction.csv") != std::string::npos;
  EXPECT_TRUE(csv);
}

// A flight's pictures, drawn by hand: map 12 m x 8 m at 0.5 m with one occupied cell block at
// x [9, 10], y [1, 2]; the first plan's corridor two boxes (A: x [0.5, 6] y [1, 3], B: x [5, 7]
// y [1, 7]), its trajectory (1,2) -> (6,2) -> (6,6) -> (10,6); an obstacle at (6.5, 4.5)
// arrives; the replan's corridor is box C (x [0.5, 11], y [5, 7]).
struct Drawn {
  std::vector<Aabb> before = {{Vec3(0.5, 1, 0), Vec3(6, 3, 2)}, {Vec3(5, 1, 0), Vec3(7, 7, 2)}};
  std::vector<Aabb> after = {Aabb{Vec3(0.5, 5, 0), Vec3(11, 7, 2)}};
  std::vector<Vec3> trajectory = {Vec3(1, 2, 1), Vec3(6, 2, 1), Vec3(6, 6, 1), Vec3(10, 6, 1)};
  std::vector<Vec3> doors = {Vec3(1, 2, 1), Vec3(5.5, 2, 1), Vec3(6, 6, 1)};
  std::vector<Vec3> after_trajectory = {Vec3(3, 2, 1), Vec3(3, 6, 1), Vec3(10, 6, 1)};
  std::vector<Vec3> track;
  Obb obstacle;
  Vec3 start = Vec3(1, 2, 1), goal = Vec3(10, 6, 1);
  Drawn() {
    for (int i = 0; i <= 20; ++i) track.push_back(Vec3(1 + 0.1 * i, 2, 1));
    obstacle.center = Vec3(6.5, 4.5, 1);
    obstacle.half = Vec3(0.4, 0.4, 1);
  }
  static Point3 P(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
  static SnapshotBox B(const Obb& b) {
    SnapshotBox s;
    s.center = P(b.center);
    s.half = P(b.half);
    return s;
  }
  NavigationSnapshot Snapshot(int event, const std::string& role, const std::string& reason,
                              double t, const std::vector<Aabb>& boxes,
                              const std::vector<Vec3>& traj) const {
    NavigationSnapshot s;
    s.event = event;
    s.role = role;
    s.reason = reason;
    s.time_s = t;
    s.robot = P(track[std::min<std::size_t>(track.size() - 1, static_cast<std::size_t>(t * 10))]);
    for (const Aabb& b : boxes) {
      std::vector<std::array<double, 4>> rows;
      const Polytope box = Polytope::FromAabb(b);
      for (const Halfspace& h : box.rows()) rows.push_back({h.n.x(), h.n.y(), h.n.z(), h.d});
      s.corridor.push_back(rows);
    }
    for (const Vec3& v : traj) s.trajectory.push_back(P(v));
    for (const Vec3& v : doors) s.doors.push_back(P(v));
    if (t > 0) {
      s.obstacles.push_back(B(obstacle));
      s.inflated.push_back(B(obstacle.Inflated(0.2)));
    }
    return s;
  }
  NavigationPictures Pictures() const {
    NavigationPictures p;
    for (const Vec3& v : track) p.track.push_back(P(v));
    p.map = {0.0, 0.0, 0.5, 0.4, 1.6, 24, 16, std::vector<std::uint8_t>(24 * 16, 0)};
    for (int j = 2; j <= 3; ++j)
      for (int i = 18; i <= 19; ++i) p.map.occupied[static_cast<std::size_t>(j * 24 + i)] = 1;
    p.snapshots.push_back(Snapshot(0, "plan", "first plan", 0.0, before, trajectory));
    p.snapshots.push_back(Snapshot(1, "before", "first replan", 2.0, before, trajectory));
    p.snapshots.push_back(Snapshot(1, "after", "first replan", 2.0, after, after_trajectory));
    return p;
  }
  // The panels the report should draw for event 1, as the viz figure takes them.
  std::vector<viz::CorridorPanel> Panels() const {
    std::vector<viz::CorridorPanel> panels(2);
    for (int k = 0; k < 2; ++k) {
      viz::CorridorPanel& p = panels[static_cast<std::size_t>(k)];
      for (const Aabb& b : k == 0 ? before : after) p.corridor.push_back(BoxGeometry(b));
      p.corridor_colour = k == 0 ? viz::palette::kComplete : viz::palette::kPiece;
      p.trajectory = k == 0 ? trajectory : after_trajectory;
      p.doors = doors;
      p.track = track;
      p.start = start;
      p.goal = goal;
      p.robot = track.back();
      p.obstacles = {obstacle};
      p.inflated = {obstacle.Inflated(0.2)};
    }
    return panels;
  }
};

std::string LineWithPictures(const std::string& experiment, int index, const Drawn& d) {
  nlohmann::json j = nlohmann::json::parse(Line("cluster", 0.0, index, true, 0, {2.0}, experiment));
  j["start"] = {d.start.x(), d.start.y(), d.start.z()};
  j["goal"] = {d.goal.x(), d.goal.y(), d.goal.z()};
  j["pictures"] = nlohmann::json::parse(PicturesToJson(d.Pictures()));
  return j.dump();
}

TEST_F(NavigationResultsTest, PicturesGoThroughJsonAndTheDatabaseAndBack) {
  const Drawn d;
  const NavigationTrialRecord in = NavigationTrialFromJson(LineWithPictures("blocked", 0, d));
  ASSERT_EQ(in.pictures.snapshots.size(), 3u);
  const std::string path = (dir_ / "r.db").string();
  {
    ResultsDb db(path);
    db.InsertNavigation({in});
    db.InsertNavigation({in});  // Replaced, not doubled.
  }
  ResultsDbOptions ro;
  ro.read_only = true;
  const std::vector<NavigationTrialRecord> out = ResultsDb(path, ro).ReadNavigation();
  ASSERT_EQ(out.size(), 1u);
  const NavigationPictures& p = out[0].pictures;
  ASSERT_EQ(p.snapshots.size(), 3u);
  EXPECT_EQ(p.snapshots[1].role, "before");
  EXPECT_EQ(p.snapshots[2].role, "after");
  EXPECT_EQ(p.snapshots[2].reason, "first replan");
  EXPECT_DOUBLE_EQ(p.snapshots[2].time_s, 2.0);
  ASSERT_EQ(p.snapshots[1].corridor.size(), 2u);
  EXPECT_EQ(p.snapshots[1].corridor, in.pictures.snapshots[1].corridor);
  EXPECT_EQ(p.snapshots[2].trajectory, in.pictures.snapshots[2].trajectory);
  EXPECT_EQ(p.snapshots[1].doors.size(), 3u);
  ASSERT_EQ(p.snapshots[1].inflated.size(), 1u);
  EXPECT_DOUBLE_EQ(p.snapshots[1].inflated[0].half[0], 0.6);
  EXPECT_EQ(p.track, in.pictures.track);
  EXPECT_EQ(p.map.nx, 24);
  EXPECT_EQ(p.map.occupied, in.pictures.map.occupied);
  EXPECT_DOUBLE_EQ(p.map.z_hi, 1.6);
  // A trial written without pictures reads back with none.
  {
    ResultsDb db(path);
    db.InsertNavigation(
        {NavigationTrialFromJson(Line("cluster", 0.0, 0, true, 0, {2.0}, "blocked"))});
  }
  EXPECT_TRUE(ResultsDb(path, ro).ReadNavigation()[0].pictures.empty());
}

TEST_F(NavigationResultsTest, BadPicturesAreErrorsNamingTheProblem) {
  const Drawn d;
  nlohmann::json j = nlohmann::json::parse(LineWithPictures("blocked", 0, d));
  auto bad = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& says) {
    nlohmann::json k = j;
    edit(k["pictures"]);
    return testing::ThrowsErrorWith([&] { NavigationTrialFromJson(k.dump()); }, says);
  };
  EXPECT_TRUE(bad([](nlohmann::json& p) { p["map"]["runs"].push_back(5); }, "add up"));
  EXPECT_TRUE(bad([](nlohmann::json& p) { p["map"]["nx"] = 100000000; }, "too large"));
  EXPECT_TRUE(bad([](nlohmann::json& p) { p["snapshots"][0]["role"] = "during"; }, "role"));
  EXPECT_TRUE(bad(
      [](nlohmann::json& p) {
        p["snapshots"][1]["corridor"][0][0] = {1, 2};
      },
      "corridor row"));
  EXPECT_TRUE(bad([](nlohmann::json& p) { p["snapshots"][0].erase("trajectory"); }, "trajectory"));
  EXPECT_TRUE(bad([](nlohmann::json& p) { p["track"][0] = {1, "x", 2}; }, "track"));
  EXPECT_TRUE(bad(
      [](nlohmann::json& p) {
        p["snapshots"][2]["inflated"][0]["half"] = {0, 1, 1};
      },
      "positive"));
  // Truncated data in the database: an error naming the trial, not a crash.
  const std::string path = (dir_ / "r.db").string();
  { ResultsDb(path).InsertNavigation({NavigationTrialFromJson(j.dump())}); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE navigation_snapshots SET data = substr(data, 1, 50)", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  ResultsDbOptions ro;
  ro.read_only = true;
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { ResultsDb(path, ro).ReadNavigation(); },
                                       "navigation trial 0 of cell"));
}

TEST_F(NavigationResultsTest, DamagedPicturesAreErrorsOrReadBackWhole) {
  // Truncations and byte changes of a valid pictures text (deterministic): each is a
  // dfsr::Error, or it reads and writes back the same (never another exception or a crash).
  const std::string good = PicturesToJson(Drawn().Pictures());
  Rng rng(13);
  const std::string bytes = "0123456789-+.eE,:[]{}\" ntfalsru";
  std::size_t errors = 0, accepted = 0;
  for (int i = 0; i < 600; ++i) {
    std::string text = good;
    if (i % 3 == 0) {
      text.resize(rng.Below(good.size()));
    } else {
      for (int k = 0; k < 1 + i % 4; ++k)
        text[rng.Below(text.size())] = bytes[rng.Below(bytes.size())];
    }
    try {
      const std::string again = PicturesToJson(PicturesFromJson(text));
      EXPECT_EQ(PicturesToJson(PicturesFromJson(again)), again) << i;
      ++accepted;
    } catch (const Error&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 100U);
  EXPECT_EQ(errors + accepted, 600U);
}

// A database written before the pictures and the collision causes lacks their tables.
TEST_F(NavigationResultsTest, ADatabaseWithoutThePictureAndCollisionTablesStillReports) {
  const std::string path = (dir_ / "old.db").string();
  {
    ResultsDb(path).InsertNavigation(
        {NavigationTrialFromJson(Line("sparse", 0.0, 0, true, 0, {1.0}))});
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "DROP TABLE navigation_snapshots; DROP TABLE navigation_tracks; "
                         "DROP TABLE navigation_collisions",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  const ReportResult res = Report(path);
  EXPECT_EQ(res.navigation_trials, 1u);
  EXPECT_TRUE(res.navigation_pictures.empty());
  EXPECT_FALSE(fs::exists(dir_ / "report" / "navigation"));
}

// The cell table counts collision episodes by cause, and against the navigation every cause but
// the obstacle's and the trial's (reports::CausedByNavigation, the rule bench's classifier uses).
TEST(NavigationCellTable, CountsCollisionsByCauseAndThoseOfTheNavigation) {
  std::vector<NavigationTrialRecord> trials(2);
  for (NavigationTrialRecord& r : trials) {
    r.scenario = "cluster";
    r.experiment = "random";
    r.search = "astar";
    r.linear_solver = "cholmod";
  }
  trials[1].index = 1;
  for (const char* cause : {"obstacle_overtook_robot", "stale_tick", "start_in_collision"}) {
    NavigationCollision e;
    e.cause = cause;
    trials[0].collision_episodes.push_back(e);
  }
  trials[0].collisions = trials[0].obstacle_collisions = 3;
  NavigationCollision left;
  left.cause = "left_corridor";
  trials[1].collision_episodes.push_back(left);
  trials[1].collisions = trials[1].obstacle_collisions = 1;
  const Table t = NavigationCellTable(trials);
  ASSERT_EQ(t.rows.size(), 1u);
  auto column = [&](const std::string& name) {
    const auto it = std::find(t.header.begin(), t.header.end(), name);
    EXPECT_NE(it, t.header.end()) << name;
    return t.rows[0].at(static_cast<std::size_t>(it - t.header.begin()));
  };
  EXPECT_EQ(column("navigation-caused"), "2");
  EXPECT_EQ(column("collisions by cause"),
            "left_corridor 1, obstacle_overtook_robot 1, stale_tick 1, start_in_collision 1");
  EXPECT_FALSE(CausedByNavigation("obstacle_overtook_robot"));
  EXPECT_FALSE(CausedByNavigation("start_in_collision"));
  EXPECT_TRUE(CausedByNavigation("stale_plan"));
}

// The colour at a world point of a panel (pixel under its projection).
viz::Rgb At(const viz::Image& image, const viz::CorridorLayout& layout, std::size_t panel,
            const Vec3& p) {
  const Vec3 s = layout.camera.Project(p);
  return image.At(layout.X(panel) + static_cast<int>(std::floor(s.x())),
                  layout.Y(panel) + static_cast<int>(std::floor(s.y())));
}

TEST_F(NavigationResultsTest, TheReportDrawsTheReplanBeforeAndAfter) {
  const Drawn d;
  const std::string path = (dir_ / "r.db").string();
  {
    ResultsDb db(path);
    db.InsertNavigation({NavigationTrialFromJson(LineWithPictures("blocked", 0, d))});
    // A random trial with pictures, and one without.
    db.InsertNavigation({NavigationTrialFromJson(LineWithPictures("random", 4, d)),
                         NavigationTrialFromJson(Line("cluster", 0.0, 5, true, 0, {2.0}))});
  }
  std::string md;
  const ReportResult res = Report(path, &md);
  ASSERT_EQ(res.navigation_pictures.size(), 2u);  // One replan each.
  EXPECT_NE(md.find("## Navigation pictures"), std::string::npos);
  for (const std::string& png : res.navigation_pictures) {
    const std::string rel = fs::relative(png, dir_ / "report").generic_string();
    EXPECT_NE(md.find("](" + rel + ")"), std::string::npos) << rel;
  }
  EXPECT_NE(md.find("first replan at t = 2.0 s. Left: the plan before the replan"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("random trial 4"), std::string::npos);

  // The blocked trial's picture, decoded: two panels of the expected size, and its pixels where
  // the map, the corridors, the trajectory and the obstacle project.
  const std::string blocked = res.navigation_pictures[0];
  ASSERT_NE(blocked.find("blocked"), std::string::npos);
  const viz::Image image = viz::ReadPng(blocked);
  const viz::CorridorLayout layout = viz::LayoutCorridorPanels(d.Panels(), {});
  ASSERT_FALSE(layout.stacked);  // 12.1 m x 7.6 m: side by side.
  EXPECT_EQ(image.width, 2 * layout.width + 2);
  EXPECT_EQ(image.height, layout.height);
  EXPECT_EQ(layout.width, 720);
  EXPECT_EQ(layout.height, 452);  // 720 x 7.6 / 12.1.
  const viz::Rgb white = viz::palette::kBackground;
  auto blend = [](viz::Rgb c) {
    auto m = [](std::uint8_t v) {
      return static_cast<std::uint8_t>(std::lround(0.3 * v + 0.7 * 255));
    };
    return viz::Rgb{m(c.r), m(c.g), m(c.b)};
  };
  // Left, before: the trajectory's third leg, the map cell, the corridor, the obstacle, nothing.
  EXPECT_EQ(At(image, layout, 0, Vec3(8, 6, 1)), viz::palette::kTrajectory);
  EXPECT_EQ(At(image, layout, 0, Vec3(9.5, 1.5, 1)), viz::palette::kMap);
  EXPECT_EQ(At(image, layout, 0, Vec3(3, 1.5, 1)), blend(viz::palette::kComplete));
  EXPECT_EQ(At(image, layout, 0, Vec3(6.6, 4.5, 1)), viz::palette::kObstacle);
  EXPECT_EQ(At(image, layout, 0, Vec3(10.5, 3.5, 1)), white);
  // Right, after: the new corridor is green where the old one was not; the old trajectory's
  // first leg is gone; the new one runs up x = 3.
  EXPECT_EQ(At(image, layout, 1, Vec3(9, 5.5, 1)), blend(viz::palette::kPiece));
  EXPECT_EQ(At(image, layout, 1, Vec3(4.5, 1.5, 1)), white);
  EXPECT_EQ(At(image, layout, 1, Vec3(3, 4, 1)), viz::palette::kTrajectory);
  EXPECT_EQ(At(image, layout, 0, Vec3(3, 4, 1)), white);
}

}  // namespace
}  // namespace dfsr::reports
