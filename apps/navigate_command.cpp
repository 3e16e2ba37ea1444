// `dfsr navigate`: the navigation experiments (blocked-path case, random start-goal trials) on
// built-in scenarios, one cell per scenario x experiment; writes navigation.jsonl (one trial a
// line; the blocked-path trial and a few random ones with snapshots for the report's pictures)
// and navigation.md (the summary table, reports::NavigationCellTable) into --out.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/navigation_experiments.hpp"
#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/reports/context.hpp"
#include "dfsr/reports/navigation_report.hpp"
#include "dfsr/reports/results_db.hpp"
#include "run_options.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

struct NavigateArgs {
  std::vector<std::string> scenarios = {"cluster", "sparse", "real"};
  std::vector<std::string> experiments = {"blocked", "random"};
  std::string config = "default";
  int trials = 100;
  std::vector<int> pairs;  ///< Only these random pairs (by index) of the draw ("" = all).
  std::uint64_t seed = 1;
  double scale = 1.0;
  double v_max = 1.0;
  double a_max = 3.0;
  std::vector<double> prediction = {0.0};
  std::vector<std::string> replan_trigger = {"corridor_changed"};
  std::vector<std::string> tick_margin = {"off"};
  std::vector<std::string> evade = {"off"};
  double evade_horizon_s = 2.0;  ///< The predictive evasion's horizon (`--evade predicted`).
  std::vector<std::string> search = {"astar"};
  std::vector<std::string> linear_solver = {"cholmod"};
  std::string out = "reports/out/navigate";
  bool cold_start = false;
  bool qp_to_tolerance = false;
  bool shorten_first_piece = false;  ///< TrajectoryOptions::shorten_doomed_first_piece.
  std::string db;                    ///< Results database to add the trials to ("" = none).
  std::vector<std::string> import;   ///< navigation.jsonl files to add to --db (no flights).
  int picture_trials = 3;            ///< Random trials (by index) that keep their pictures.
  bool quiet = false;
};

// What a trial keeps for its pictures, as the report's record holds it.
reports::NavigationPictures PicturesOf(const bench::FlightResult& f) {
  reports::NavigationPictures out;
  if (f.pictures.empty()) return out;
  auto point = [](const Vec3& p) { return reports::Point3{p.x(), p.y(), p.z()}; };
  auto box = [&](const Obb& b) {
    reports::SnapshotBox s;
    s.center = point(b.center);
    s.half = point(b.half);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        s.rotation[static_cast<std::size_t>(3 * i + j)] = b.rotation(i, j);
    return s;
  };
  for (const Vec3& p : f.track) out.track.push_back(point(p));
  if (f.pictures.map) {
    const bench::FlightMapSlice& m = *f.pictures.map;
    out.map = {m.x0, m.y0, m.resolution, m.z_lo, m.z_hi, m.nx, m.ny, m.occupied};
  }
  for (const bench::FlightSnapshot& s : f.pictures.snapshots) {
    reports::NavigationSnapshot r;
    r.event = s.event;
    r.role = s.role;
    r.reason = s.reason;
    r.time_s = s.time_s;
    r.robot = point(s.robot);
    for (const Polytope& poly : s.corridor) {
      std::vector<std::array<double, 4>> rows;
      for (const Halfspace& h : poly.rows()) rows.push_back({h.n.x(), h.n.y(), h.n.z(), h.d});
      r.corridor.push_back(std::move(rows));
    }
    for (const Vec3& p : s.trajectory) r.trajectory.push_back(point(p));
    for (const Vec3& p : s.doors) r.doors.push_back(point(p));
    for (const Obb& b : s.obstacles) r.obstacles.push_back(box(b));
    for (const Obb& b : s.inflated) r.inflated.push_back(box(b));
    out.snapshots.push_back(std::move(r));
  }
  return out;
}

// The cell of a trial: every key that selects what was run (the navigation seams among them).
nlohmann::json CellJson(const std::string& scenario, const std::string& experiment,
                        const NavigateArgs& a, const bench::NavigationConfig& cfg) {
  nlohmann::json cell = {{"scenario", scenario},
                         {"config", cfg.config},
                         {"experiment", experiment},
                         {"seed", a.seed},
                         {"scale", a.scale},
                         {"v_max", cfg.trajectory.max_velocity},
                         {"a_max", cfg.trajectory.max_acceleration},
                         {"prediction", cfg.prediction_horizon_s},
                         {"warm_start", cfg.warm_start},
                         {"trials", experiment == "blocked" ? 1 : a.trials}};
  for (const auto& [key, spec] : cfg.nav.ToRecordMap()) cell[key] = spec;
  // Our switches join the cell only when on, so the paper's cells keep their keys.
  if (cfg.replan_trigger != bench::ReplanTrigger::kCorridorChanged)
    cell["replan_trigger"] = bench::ToString(cfg.replan_trigger);
  if (cfg.tick_margin) cell["tick_margin"] = true;
  if (cfg.evade) cell["evade"] = true;
  if (cfg.evade && cfg.evade_against_sweep) cell["evade_sweep"] = true;
  if (cfg.evade && cfg.evade_predicted) {
    cell["evade_predicted"] = true;
    cell["evade_horizon_s"] = cfg.evade_horizon_s;
  }
  if (cfg.trajectory.shorten_doomed_first_piece) cell["shorten_first_piece"] = true;
  if (experiment == "random" && !a.pairs.empty()) {
    cell["pairs"] = a.pairs;
    cell["trials"] = a.pairs.size();
  }
  return cell;
}

nlohmann::json TrialJson(const nlohmann::json& cell, const reports::RunContext& context,
                         const bench::NavigationConfig& cfg, const bench::Trial& t,
                         bool keep_pictures) {
  const bench::FlightResult& f = t.flight;
  auto vec = [](const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); };
  nlohmann::json episodes = nlohmann::json::array();
  for (const bench::CollisionEpisode& e : f.episodes) {
    auto finite = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    nlohmann::json o = {{"t", e.t},
                        {"cause", bench::ToString(e.cause)},
                        {"position", vec(e.position)},
                        {"velocity", vec(e.velocity)},
                        {"obstacle", e.obstacle},
                        {"since_tick_s", e.since_tick_s},
                        {"since_replan_s", finite(e.since_replan_s)},
                        {"in_roadmap_leaf", e.in_roadmap_leaf},
                        {"in_corridor", e.facts.in_corridor},
                        {"holding", e.facts.holding},
                        {"covered_at_tick", e.facts.covered_at_tick},
                        {"obstacle_normal_speed", e.facts.obstacle_normal_speed},
                        {"robot_normal_speed", e.facts.robot_normal_speed},
                        {"closing_speed", e.closing_speed},
                        {"unavoidable_from_s", e.unavoidable_from_s},
                        {"escapable_from_s", e.escapable_from_s},
                        {"certificate_ms", e.certificate_ms}};
    if (e.obstacle >= 0) {
      o["obstacle_center"] = vec(e.obstacle_pose.center);
      o["obstacle_half"] = vec(e.obstacle_pose.half);
      o["obstacle_velocity"] = vec(e.obstacle_velocity);
    }
    episodes.push_back(o);
  }
  const std::string cell_text = cell.dump();
  nlohmann::json j = {{"cell", cell},
                      {"cell_key", reports::CellKeyOf(cell_text)},
                      {"context",
                       {{"commit", context.commit},
                        {"compiler", context.compiler},
                        {"flags", context.flags},
                        {"cpu", context.cpu},
                        {"threads", context.threads},
                        {"date", context.date},
                        {"host", context.host}}},
                      {"scenario", cell["scenario"]},
                      {"config", cfg.config},
                      {"variants", cfg.roadmap.variants.ToRecordMap()},
                      {"navigation", cfg.nav.ToRecordMap()},
                      {"v_max", cfg.trajectory.max_velocity},
                      {"a_max", cfg.trajectory.max_acceleration},
                      {"prediction_horizon_s", cfg.prediction_horizon_s},
                      {"warm_start", cfg.warm_start},
                      {"replan_trigger", bench::ToString(cfg.replan_trigger)},
                      {"tick_margin", cfg.tick_margin},
                      {"evade", cfg.evade},
                      {"evade_against_sweep", cfg.evade_against_sweep},
                      {"evade_predicted", cfg.evade_predicted},
                      {"evade_horizon_s", cfg.evade_horizon_s},
                      {"evasions", f.evasions},
                      {"plans_from_robot", f.plans_from_robot},
                      {"stop_overrun_m", f.stop_overrun_m},
                      {"plans_not_holding_robot", f.plans_not_holding_robot},
                      {"certified_stop", cfg.trajectory.accept_certified_iterate},
                      {"experiment", t.experiment},
                      {"index", t.index},
                      {"start", vec(t.start)},
                      {"goal", vec(t.goal)},
                      {"reached", f.reached},
                      {"success", f.success()},
                      {"collisions", f.collisions},
                      {"static_collisions", f.static_collisions},
                      {"obstacle_collisions", f.obstacle_collisions},
                      {"time_s", f.time_s},
                      {"flown_m", f.flown_m},
                      {"shortest_m", std::isfinite(f.shortest_m) ? nlohmann::json(f.shortest_m)
                                                                 : nlohmann::json(nullptr)},
                      {"initial_corridor_m", f.initial_corridor_m},
                      {"replans", f.replans},
                      {"replan_failures", f.replan_failures},
                      {"stops", f.stops},
                      {"fallbacks", f.fallbacks},
                      {"update_ms", f.update_ms},
                      {"search_ms", f.search_ms},
                      {"trajectory_ms", f.trajectory_ms},
                      {"qp_iterations", f.qp_iterations},
                      {"qp_attempts", f.qp_attempts},
                      {"failure", f.failure},
                      {"navigation_collisions", f.navigation_collisions()},
                      {"collision_episodes", episodes}};
  if (keep_pictures && !f.pictures.empty())
    j["pictures"] = nlohmann::json::parse(reports::PicturesToJson(PicturesOf(f)));
  return j;
}

int ImportNavigation(const NavigateArgs& a) {
  if (a.db.empty()) throw Error("navigate --import needs --db (the database to add them to)");
  reports::ResultsDb db(a.db);
  std::size_t n = 0;
  for (const std::string& path : a.import) {
    std::ifstream in(path);
    if (!in) throw Error("navigate --import: cannot read " + path);
    std::vector<reports::NavigationTrialRecord> trials;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (line.empty()) continue;
      try {
        trials.push_back(reports::NavigationTrialFromJson(line));
      } catch (const Error& e) {
        throw Error(path + ":" + std::to_string(number) + ": " + e.what());
      }
    }
    db.InsertNavigation(trials);  // One transaction per file: all of it or nothing.
    n += trials.size();
  }
  std::cout << n << " navigation trials added to " << a.db << "\n";
  return 0;
}

int RunNavigate(const NavigateArgs& a) {
  if (!a.import.empty()) return ImportNavigation(a);
  std::unique_ptr<reports::ResultsDb> db;
  if (!a.db.empty()) db = std::make_unique<reports::ResultsDb>(a.db);
  std::filesystem::create_directories(a.out);
  const std::string jsonl_path = (std::filesystem::path(a.out) / "navigation.jsonl").string();
  std::string jsonl;  // Written whole at the end, as every dfsr output (atomic_file.hpp).
  std::ostringstream md;
  const reports::RunContext context = reports::CaptureContext(1);
  md << "# Navigation\n\n"
     << "v_max " << a.v_max << " m/s, a_max " << a.a_max << " m/s², configuration `" << a.config
     << "`, seed " << a.seed << ", scale " << a.scale << ", commit " << context.commit
     << ", warm start " << (a.cold_start ? "off" : "on") << ", stop at a certified iterate "
     << (a.qp_to_tolerance ? "off" : "on") << ", shorten a doomed first piece "
     << (a.shorten_first_piece ? "on" : "off") << ".\n\n";
  std::vector<reports::NavigationTrialRecord> records;  // Every trial, for the summary table.
  for (const std::string& name : a.scenarios) {
    datasets::ScenarioOptions so;
    so.scale = a.scale;
    const datasets::Scenario sc = datasets::MakeScenario(name, a.seed, so);
    bench::NavigationConfig cfg;
    cfg.config = a.config;
    cfg.roadmap = bench::NamedConfig(a.config);
    cfg.trajectory.max_velocity = a.v_max;
    cfg.trajectory.max_acceleration = a.a_max;
    cfg.warm_start = !a.cold_start;
    cfg.trajectory.accept_certified_iterate = !a.qp_to_tolerance;
    cfg.trajectory.shorten_doomed_first_piece = a.shorten_first_piece;
    cfg.evade_horizon_s = a.evade_horizon_s;
    if (!a.quiet) std::cerr << name << ": building the roadmap\n";
    bench::NavigationWorld world(sc, cfg);
    // The cells of this scenario; random trials fly each pair in every cell before the next
    // pair, so a run stopped early still compares the cells on the same pairs.
    struct Cell {
      planning::NavSpecs nav;
      double prediction = 0.0;
      bench::ReplanTrigger trigger = bench::ReplanTrigger::kCorridorChanged;
      bool tick_margin = false;
      bool evade = false, evade_sweep = false, evade_predicted = false;
      std::string experiment;
      nlohmann::json key;
    };
    std::vector<Cell> cells;
    for (const std::string& experiment : a.experiments)
      for (const std::string& search : a.search)
        for (const std::string& solver : a.linear_solver)
          for (double prediction : a.prediction)
            for (const std::string& trigger : a.replan_trigger)
              for (const std::string& margin : a.tick_margin)
                for (const std::string& evade : a.evade) {
                  Cell c;
                  c.nav.Set(planning::NavSeam::kSearch, search);
                  c.nav.Set(planning::NavSeam::kLinearSolver, solver);
                  c.prediction = prediction;
                  c.trigger = bench::ParseReplanTrigger(trigger);
                  c.tick_margin = margin == "on";
                  c.evade = evade != "off";
                  c.evade_sweep = evade == "sweep";
                  c.evade_predicted = evade == "predicted";
                  c.experiment = experiment;
                  world.Reconfigure(c.nav, prediction, !a.cold_start);
                  world.SetReplanning(c.trigger, c.tick_margin, c.evade, c.evade_sweep,
                                      c.evade_predicted);
                  c.key = CellJson(name, experiment, a, world.config());
                  cells.push_back(std::move(c));
                }
    auto fly = [&](Cell& c, const std::function<bench::Trial()>& run) {
      world.Reconfigure(c.nav, c.prediction, !a.cold_start);
      world.SetReplanning(c.trigger, c.tick_margin, c.evade, c.evade_sweep, c.evade_predicted);
      const bench::Trial t = run();
      // Pictures: the blocked-path trial, the first random ones and any with a collision.
      const bool pictures =
          t.experiment == "blocked" || t.index < a.picture_trials || t.flight.collisions > 0;
      const std::string line = TrialJson(c.key, context, world.config(), t, pictures).dump();
      jsonl += line + "\n";
      records.push_back(reports::NavigationTrialFromJson(line));
      if (db) db->InsertNavigation({records.back()});
      records.back().pictures = {};  // The summary needs none of it.
      // Rewritten whole after every trial: a long run stopped early keeps what it flew.
      WriteFileAtomically(jsonl_path, jsonl);
      if (!a.quiet)
        std::cerr << name << " " << c.experiment << " " << t.index << " (prediction "
                  << c.prediction << " s, " << bench::ToString(c.trigger)
                  << (c.tick_margin ? ", tick margin" : "") << (c.evade ? ", evade" : "")
                  << (c.evade_sweep ? " against the sweep" : "")
                  << (c.evade_predicted ? " predicted" : "") << ", "
                  << c.nav[planning::NavSeam::kLinearSolver]
                  << "): " << (t.flight.success() ? "success" : "FAILED " + t.flight.failure)
                  << ", " << t.flight.collisions << " collisions, " << t.flight.replans
                  << " replans, " << t.flight.time_s << " s\n";
    };
    for (const std::string& experiment : a.experiments) {
      if (experiment == "blocked") {
        for (Cell& c : cells)
          if (c.experiment == experiment)
            fly(c, [&] {
              return bench::RunBlockedPath(world, a.seed, 8.0, {0.6, 0.6, 1.5}, true);
            });
        continue;
      }
      // --pairs: the same draw (its first pairs do not depend on how many are drawn), only
      // the listed ones flown.
      const int draw = a.pairs.empty() ? a.trials : *std::ranges::max_element(a.pairs) + 1;
      for (const bench::RandomPair& pair : bench::DrawRandomPairs(world, draw, a.seed)) {
        if (!a.pairs.empty() && std::ranges::find(a.pairs, pair.index) == a.pairs.end()) continue;
        for (Cell& c : cells)
          if (c.experiment == experiment)
            fly(c, [&] { return bench::FlyRandomPair(world, pair, true); });
      }
    }
  }
  bool all_ok = true;  // Every blocked-path trial succeeded.
  for (const reports::NavigationTrialRecord& r : records)
    if (r.experiment == "blocked" && !r.success) all_ok = false;
  md << reports::RenderMarkdown(reports::NavigationCellTable(records));
  md << "\nsuccess = reached with no collision; collisions are episodes of the robot sphere "
        "(c-space radius) meeting a blocked voxel or an uninflated obstacle box, checked at "
        "100 Hz; each episode's cause is defined in bench/include/dfsr/bench/collision_cause.hpp "
        "(navigation-caused: every cause but obstacle_overtook_robot and start_in_collision). The "
        "shortest free path is "
        "voxel A* (26-connected) on the c-space grid with "
        "the obstacles frozen at the start.\n";
  WriteFileAtomically(jsonl_path, jsonl);
  WriteFileAtomically((std::filesystem::path(a.out) / "navigation.md").string(), md.str());
  std::cout << md.str();
  return all_ok ? 0 : 1;
}

}  // namespace

Command AddNavigateCommand(CLI::App& dfsr) {
  auto a = std::make_shared<NavigateArgs>();
  CLI::App* cmd = dfsr.add_subcommand(
      "navigate", "flies the robot through the roadmap: blocked-path case and random trials");
  cmd->add_option("--scenarios", a->scenarios, "built-in scenarios")
      ->delimiter(',')
      ->check(ScenarioName())
      ->capture_default_str();
  cmd->add_option("--experiments", a->experiments, "blocked, random")
      ->delimiter(',')
      ->check(OneOf("experiment", {"blocked", "random"}))
      ->capture_default_str();
  cmd->add_option("--config", a->config, "named roadmap configuration")
      ->check(OneOf("configuration", bench::NamedConfigNames()))
      ->capture_default_str();
  cmd->add_option("--trials", a->trials, "random start-goal pairs per scenario")
      ->check(IntegerIn(1, 100000))
      ->capture_default_str();
  cmd->add_option("--pairs", a->pairs,
                  "fly only these random pairs, by index of the draw (0-based; replaces "
                  "--trials): a collision's pair again without the pairs before it")
      ->delimiter(',')
      ->check(IntegerIn(0, 100000));
  cmd->add_option("--seed", a->seed, "scenario and trial seed")->capture_default_str();
  cmd->add_option("--scale", a->scale, "map footprint scale (1 = paper)")
      ->check(NumberIn(0.0, 4.0, true))
      ->capture_default_str();
  cmd->add_option("--v-max", a->v_max, "velocity limit (m/s); the paper flies 1 and 6.5")
      ->check(NumberIn(0.0, 50.0, true))
      ->capture_default_str();
  cmd->add_option("--a-max", a->a_max, "acceleration limit (m/s²)")
      ->check(NumberIn(0.0, 100.0, true))
      ->capture_default_str();
  cmd->add_option("--prediction-horizon", a->prediction,
                  "obstacle prediction (beyond the paper): place each obstacle as the box swept "
                  "by its constant-velocity motion over this horizon (s); 0 = off (the paper); "
                  "a list runs one cell per horizon")
      ->delimiter(',')
      ->check(NumberIn(0.0, 10.0, false))
      ->capture_default_str();
  cmd->add_option("--replan-trigger", a->replan_trigger,
                  "when to replan: corridor_changed (the paper's: a remaining corridor polytope "
                  "changed within 0.2 s) or trajectory_invalid (ours: the remaining trajectory "
                  "meets a box of the new tick); a list runs one cell each")
      ->delimiter(',')
      ->check(OneOf("replan trigger", {"corridor_changed", "trajectory_invalid"}))
      ->capture_default_str();
  // Our switches of the flight, off (the paper's) or on; a list runs one cell each.
  auto add_switch = [&](const char* flag, std::vector<std::string>& values, const char* what,
                        const std::string& help) {
    cmd->add_option(flag, values, help + "; a list runs one cell each")
        ->delimiter(',')
        ->check(OneOf(what, {"off", "on"}))
        ->capture_default_str();
  };
  add_switch("--tick-margin", a->tick_margin, "tick margin",
             "off (the paper's) or on (ours): place each moving box inflated by how far it "
             "moved over the last tick");
  cmd->add_option("--evade", a->evade,
                  "off (the paper's: stop), on (ours: when no corridor is found because the robot "
                  "is inside a placed obstacle box, fly to the box's nearest exit) or sweep (ours: "
                  "the same, to the exit reached soonest beyond where its face will be then) or "
                  "predicted (dfsr's: on, and while the robot holds with no plan, flee the boxes "
                  "predicted at constant velocity to reach it within --evade-horizon); a list runs "
                  "one cell each")
      ->delimiter(',')
      ->check(OneOf("evade", {"off", "on", "sweep", "predicted"}))
      ->capture_default_str();
  cmd->add_option("--evade-horizon", a->evade_horizon_s,
                  "s: how far ahead `--evade predicted` predicts the boxes (constant velocity)")
      ->check(NumberIn(0.1, 10.0, false))
      ->capture_default_str();
  cmd->add_option("--search", a->search, "path search variants (astar, dijkstra), one cell each")
      ->delimiter(',')
      ->check(AcceptedBy(
          "SPEC",
          [](const std::string& s) { planning::CanonicalNavSpec(planning::NavSeam::kSearch, s); }))
      ->capture_default_str();
  cmd->add_option("--linear-solver", a->linear_solver,
                  "QP linear solvers (cholmod, eigen_ldlt), one cell each")
      ->delimiter(',')
      ->check(AcceptedBy("SPEC",
                         [](const std::string& s) {
                           planning::CanonicalNavSpec(planning::NavSeam::kLinearSolver, s);
                         }))
      ->capture_default_str();
  cmd->add_flag("--cold-start", a->cold_start,
                "plan every replan cold (no warm start of its timing and ADMM from the plan it "
                "replaces): the baseline of the replanning latency");
  cmd->add_flag("--qp-to-tolerance", a->qp_to_tolerance,
                "run every trajectory QP to its tolerance instead of stopping at the first "
                "certified ADMM iterate (TrajectoryOptions::accept_certified_iterate off)");
  cmd->add_flag("--shorten-first-piece", a->shorten_first_piece,
                "shorten a trajectory attempt's first piece when the moving start's fixed control "
                "points lie outside its polytope (ours, off by default; "
                "TrajectoryOptions::shorten_doomed_first_piece): such an attempt cannot be "
                "certified, and a retime only stretches it");
  cmd->add_option("--db", a->db,
                  "results database to add every trial to (dfsr report renders them)");
  cmd->add_option("--import", a->import, "navigation.jsonl files to add to --db instead of flying")
      ->delimiter(',');
  cmd->add_option("--picture-trials", a->picture_trials,
                  "random trials (the first N by index) that keep snapshots for the report's "
                  "pictures, besides the blocked-path trial and any trial with a collision")
      ->check(IntegerIn(0, 100000))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "output folder")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  return {cmd, [a] { return RunNavigate(*a); }};
}

}  // namespace dfsr::apps
