// `dfsr navigate`: the navigation experiments (blocked-path case, random start-goal trials) on
// built-in scenarios, one cell per scenario x experiment; writes navigation.jsonl (one trial a
// line) and navigation.md (the summary table) into --out.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/navigation_experiments.hpp"
#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/reports/context.hpp"
#include "dfsr/reports/quantile.hpp"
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
  std::uint64_t seed = 1;
  double scale = 1.0;
  double v_max = 1.0;
  double a_max = 3.0;
  std::vector<double> prediction = {0.0};
  std::vector<std::string> search = {"astar"};
  std::vector<std::string> linear_solver = {"cholmod"};
  std::string out = "reports/out/navigate";
  bool cold_start = false;
  bool qp_to_tolerance = false;
  std::string db;                   ///< Results database to add the trials to ("" = none).
  std::vector<std::string> import;  ///< navigation.jsonl files to add to --db (no flights).
  bool quiet = false;
};

struct Summary {
  std::size_t trials = 0, reached = 0, success = 0, collisions = 0, static_collisions = 0,
              obstacle_collisions = 0, replans = 0, failures = 0, stops = 0, fallbacks = 0;
  std::vector<double> time_s, ratio, latency, update, search, trajectory, flown;
  void Add(const bench::FlightResult& f) {
    ++trials;
    reached += f.reached;
    success += f.success();
    collisions += f.collisions;
    static_collisions += f.static_collisions;
    obstacle_collisions += f.obstacle_collisions;
    replans += f.replans;
    failures += f.replan_failures;
    stops += f.stops;
    fallbacks += f.fallbacks;
    if (f.reached) {
      time_s.push_back(f.time_s);
      flown.push_back(f.flown_m);
      if (std::isfinite(f.shortest_m) && f.shortest_m > 0)
        ratio.push_back(f.flown_m / f.shortest_m);
    }
    for (std::size_t i = 0; i < f.update_ms.size(); ++i) {
      latency.push_back(f.update_ms[i] + f.search_ms[i] + f.trajectory_ms[i]);
      update.push_back(f.update_ms[i]);
      search.push_back(f.search_ms[i]);
      trajectory.push_back(f.trajectory_ms[i]);
    }
  }
};

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return reports::Quantile(v, 0.5);
}
double P95(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return reports::Quantile(v, 0.95);
}
double Sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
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
  return cell;
}

nlohmann::json TrialJson(const nlohmann::json& cell, const reports::RunContext& context,
                         const bench::NavigationConfig& cfg, const bench::Trial& t) {
  const bench::FlightResult& f = t.flight;
  auto vec = [](const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); };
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
                      {"failure", f.failure}};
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
     << (a.qp_to_tolerance ? "off" : "on") << ".\n\n"
     << "| scenario | experiment | search | linear solver | prediction (s) | trials | success | "
        "reached | collisions (static/obstacle) | time to goal median (s) | flown / shortest "
        "free path median | replans | replan failures / stops | polyline fallbacks | replan "
        "latency median / p95 (ms) | share update / search / trajectory |\n"
     << "|---|---|---|---|---:|---:|---:|---:|---|---:|---:|---:|---|---:|---|---|\n";
  bool all_ok = true;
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
    if (!a.quiet) std::cerr << name << ": building the roadmap\n";
    bench::NavigationWorld world(sc, cfg);
    // The cells of this scenario; random trials fly each pair in every cell before the next
    // pair, so a run stopped early still compares the cells on the same pairs.
    struct Cell {
      planning::NavSpecs nav;
      double prediction = 0.0;
      std::string experiment;
      nlohmann::json key;
      Summary summary;
    };
    std::vector<Cell> cells;
    for (const std::string& experiment : a.experiments)
      for (const std::string& search : a.search)
        for (const std::string& solver : a.linear_solver)
          for (double prediction : a.prediction) {
            Cell c;
            c.nav.Set(planning::NavSeam::kSearch, search);
            c.nav.Set(planning::NavSeam::kLinearSolver, solver);
            c.prediction = prediction;
            c.experiment = experiment;
            world.Reconfigure(c.nav, prediction, !a.cold_start);
            c.key = CellJson(name, experiment, a, world.config());
            cells.push_back(std::move(c));
          }
    auto fly = [&](Cell& c, const std::function<bench::Trial()>& run) {
      world.Reconfigure(c.nav, c.prediction, !a.cold_start);
      const bench::Trial t = run();
      c.summary.Add(t.flight);
      const std::string line = TrialJson(c.key, context, world.config(), t).dump();
      jsonl += line + "\n";
      if (db) db->InsertNavigation({reports::NavigationTrialFromJson(line)});
      // Rewritten whole after every trial: a long run stopped early keeps what it flew.
      WriteFileAtomically(jsonl_path, jsonl);
      if (!a.quiet)
        std::cerr << name << " " << c.experiment << " " << t.index << " (prediction "
                  << c.prediction << " s, " << c.nav[planning::NavSeam::kLinearSolver]
                  << "): " << (t.flight.success() ? "success" : "FAILED " + t.flight.failure)
                  << ", " << t.flight.collisions << " collisions, " << t.flight.replans
                  << " replans, " << t.flight.time_s << " s\n";
    };
    for (const std::string& experiment : a.experiments) {
      if (experiment == "blocked") {
        for (Cell& c : cells)
          if (c.experiment == experiment)
            fly(c, [&] { return bench::RunBlockedPath(world, a.seed); });
        continue;
      }
      for (const bench::RandomPair& pair : bench::DrawRandomPairs(world, a.trials, a.seed))
        for (Cell& c : cells)
          if (c.experiment == experiment) fly(c, [&] { return bench::FlyRandomPair(world, pair); });
    }
    for (const Cell& c : cells) {
      const Summary& s = c.summary;
      if (c.experiment == "blocked" && s.success != s.trials) all_ok = false;
      const double total = Sum(s.latency);
      auto share = [&](const std::vector<double>& v) {
        std::ostringstream o;
        o << std::fixed << std::setprecision(0) << (total > 0 ? 100.0 * Sum(v) / total : 0.0)
          << " %";
        return o.str();
      };
      md << std::fixed << std::setprecision(2) << "| " << name << " | " << c.experiment << " | "
         << c.nav[planning::NavSeam::kSearch] << " | " << c.nav[planning::NavSeam::kLinearSolver]
         << " | " << c.prediction << " | " << s.trials << " | " << s.success << " | " << s.reached
         << " | " << s.collisions << " (" << s.static_collisions << "/" << s.obstacle_collisions
         << ") | " << Median(s.time_s) << " | " << Median(s.ratio) << " | " << s.replans << " | "
         << s.failures << " / " << s.stops << " | " << s.fallbacks << " | " << Median(s.latency)
         << " / " << P95(s.latency) << " | " << share(s.update) << " / " << share(s.search) << " / "
         << share(s.trajectory) << " |\n";
    }
  }
  md << "\nsuccess = reached with no collision; collisions are episodes of the robot sphere "
        "(c-space radius) meeting a blocked voxel or an uninflated obstacle box, checked at "
        "100 Hz. The shortest free path is voxel A* (26-connected) on the c-space grid with "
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
  cmd->add_option("--db", a->db,
                  "results database to add every trial to (dfsr report renders them)");
  cmd->add_option("--import", a->import, "navigation.jsonl files to add to --db instead of flying")
      ->delimiter(',');
  cmd->add_option("--out", a->out, "output folder")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  return {cmd, [a] { return RunNavigate(*a); }};
}

}  // namespace dfsr::apps
