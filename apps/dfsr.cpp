// dfsr: the command-line tool. Subcommands: paper, run, compare-seeds, list-variants,
// list-scenarios.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/bench/seed_comparison.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "dfsr/reports/paper_table.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/results_json.hpp"
#include "dfsr/variants/capabilities.hpp"
#include "dfsr/variants/registry.hpp"

namespace {

constexpr const char* kUsage = R"(dfsr - dynamic free-space roadmaps for quadrotor motion planning

Usage:
  dfsr paper [options]          the paper's three timing tables on the built-in scenarios
  dfsr run --scenario NAME [options]
                                one scenario run: its table and a results.jsonl row
  dfsr compare-seeds [--scenario cluster] [--seeds 500] [--generators A,B,...]
                                every seed generator on the same seeds: time, faces, volume,
                                safety; DIR/seed_comparison.{json,md} (default reports/out/seeds)
  dfsr bench MATRIX [--list | --cell I | --shard K/N] [--jobs J] [--db PATH] [--force]
                                a benchmark matrix into a results database (see
                                bench/configs/README.md; `dfsr bench --help`)
  dfsr merge OUT.db IN...       merges shard databases and results.jsonl files
  dfsr report DB [--where EXPR] [--baseline SPEC] [--out DIR]
                                tables (Markdown, LaTeX, CSV) and plots of a results database
  dfsr list-variants            every seam, variant, summary and parameter
  dfsr list-scenarios           the built-in scenarios
  dfsr --help | --version

Options (paper and run):
  --scenarios A,B,...     scenarios for `paper` (default cluster,sparse,real)
  --scenario NAME         scenario for `run`
  --seed N                scenario seed (default 1)
  --seed-generator SPEC   seed generator variant (default rils)
  --redundancy SPEC       redundancy check variant (default vertex)
  --stabbing SPEC         stabbing index variant (default brute)
  --graph-update SPEC     graph updater variant (default prior)
  --query SPEC            stabbing query: box (exact) or points(spacing=M) (default box)
  --door SPEC             door point: chebyshev or centroid (default chebyshev)
  --configs A,B,...       named configurations: default, paper, baseline (paper: default,paper;
                          run: default); the seam options above override their choices
  --config NAME           the same, one name
  --check-every K         oracle checks after every K-th event; 0 = none (default 25)
  --coverage RHO          polyhedronization target coverage in (0,1] (default 0.9)
  --scale X               map footprint scale in (0,4] (default 1)
  --threads N             worker threads of the polyhedronization and the door LPs; 0 = all
                          cores (default 1); the results are the same for any N
  --ticks N               override the scenario's duration in ticks
  --obstacles N           override the number of dynamic obstacles
  --batch-ticks           move a tick's obstacles together: one restoration of all movers,
                          their decompositions, one graph update (events become tick phases)
  --real-map PATH         geb079.bt for the real scenario (default: Debian's liboctomap-dev copy)
  --out DIR               output folder (default reports/out/paper)
  --quiet                 no progress lines
  --seeds N               compare-seeds: seeds per generator (default 500)
  --generators A,B,...    compare-seeds: generator specs (default every registered one)

A spec is a name with optional parameters, e.g. rils(points=corners).
)";

/// Seam flags given on the command line: they override the named configuration's choices.
struct SeamOverrides {
  std::optional<std::string> seed_generator, redundancy, stabbing, graph_update, query, door;
  void ApplyTo(dfsr::bench::RunConfig& c) const {
    using dfsr::variants::Seam;
    if (seed_generator) c.variants.Set(Seam::kSeedGenerator, *seed_generator);
    if (redundancy) c.variants.Set(Seam::kRedundancy, *redundancy);
    if (stabbing) c.variants.Set(Seam::kStabbing, *stabbing);
    if (graph_update) c.variants.Set(Seam::kGraphUpdate, *graph_update);
    if (query) c.variants.Set(Seam::kQuery, *query);
    if (door) c.variants.Set(Seam::kDoor, *door);
  }
};

struct Args {
  std::string command;
  /// Named configurations (bench/named_configs.hpp); `run` uses the first.
  std::vector<std::string> configs{"default", "paper"};
  bool configs_given = false;
  SeamOverrides seams;
  std::vector<std::string> scenarios{"cluster", "sparse", "real"};
  std::string scenario;
  std::uint64_t seed = 1;
  dfsr::bench::RunConfig run;
  dfsr::datasets::ScenarioOptions scenario_options;
  std::string out = "reports/out/paper";
  bool quiet = false;
  std::size_t seeds = 500;              ///< compare-seeds.
  std::vector<std::string> generators;  ///< compare-seeds; empty = every registered one.
};

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

double ParseNumber(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !std::isfinite(x))
    throw dfsr::Error(flag + ": expected a finite number, got '" + v + "'");
  return x;
}

long ParseInteger(const std::string& flag, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (end == v.c_str() || *end != '\0' || x < lo || x > hi)
    throw dfsr::Error(flag + ": expected an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got '" + v + "'");
  return x;
}

Args Parse(int argc, char** argv) {
  Args a;
  if (argc < 2) throw dfsr::Error("no command given; see dfsr --help");
  a.command = argv[1];
  if (a.command == "compare-seeds") a.out = "reports/out/seeds";  // Its own default folder.
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw dfsr::Error(flag + ": needs a value");
      return argv[++i];
    };
    if (flag == "--scenarios")
      a.scenarios = SplitComma(value());
    else if (flag == "--scenario")
      a.scenario = value();
    else if (flag == "--seed")
      a.seed = static_cast<std::uint64_t>(ParseInteger(flag, value(), 0, 1L << 62));
    else if (flag == "--seed-generator")
      a.seams.seed_generator = value();
    else if (flag == "--redundancy")
      a.seams.redundancy = value();
    else if (flag == "--stabbing")
      a.seams.stabbing = value();
    else if (flag == "--graph-update")
      a.seams.graph_update = value();
    else if (flag == "--query")
      a.seams.query = value();
    else if (flag == "--door")
      a.seams.door = value();
    else if (flag == "--config" || flag == "--configs") {
      a.configs = SplitComma(value());
      a.configs_given = true;
      if (a.configs.empty()) throw dfsr::Error(flag + ": no configuration given");
      for (const auto& c : a.configs) dfsr::bench::NamedConfig(c);  // Unknown name: error now.
    } else if (flag == "--check-every")
      a.run.check_every = static_cast<int>(ParseInteger(flag, value(), 0, 1000000));
    else if (flag == "--coverage")
      a.run.polyhedronization.target_coverage = ParseNumber(flag, value());
    else if (flag == "--threads")
      a.run.threads = static_cast<int>(ParseInteger(flag, value(), 0, 1024));
    else if (flag == "--scale")
      a.scenario_options.scale = ParseNumber(flag, value());
    else if (flag == "--ticks")
      a.scenario_options.ticks = static_cast<int>(ParseInteger(flag, value(), 1, 1000000));
    else if (flag == "--obstacles")
      a.scenario_options.obstacles = static_cast<int>(ParseInteger(flag, value(), 0, 4096));
    else if (flag == "--real-map")
      a.scenario_options.real_map_path = value();
    else if (flag == "--out")
      a.out = value();
    else if (flag == "--seeds")
      a.seeds = static_cast<std::size_t>(ParseInteger(flag, value(), 1, 10000000));
    else if (flag == "--generators")
      a.generators = SplitComma(value());
    else if (flag == "--quiet")
      a.quiet = true;
    else if (flag == "--batch-ticks")
      a.run.batch_ticks = true;
    else
      throw dfsr::Error("unknown option '" + flag + "'; see dfsr --help");
  }
  return a;
}

/// The named configuration with the command line's run options and seam overrides.
dfsr::bench::RunConfig ConfigFor(const Args& a, const std::string& name) {
  dfsr::bench::RunConfig c = dfsr::bench::NamedConfig(name);
  c.check_every = a.run.check_every;
  c.check_static = a.run.check_static;
  c.polyhedronization = a.run.polyhedronization;
  c.threads = a.run.threads;
  c.batch_ticks = c.batch_ticks || a.run.batch_ticks;
  c.roadmap = a.run.roadmap;
  a.seams.ApplyTo(c);
  dfsr::variants::RequireCompatible(c.variants);  // Refused before any configuration runs.
  if (!a.quiet) c.progress = [](const std::string& s) { std::cerr << "[dfsr] " << s << std::endl; };
  return c;
}

/// Runs every scenario under every named configuration (scenarios outermost), printing each
/// run's table. Writes results.jsonl and paper.md (or run.md); `paper` also writes a fresh
/// results.db and its report (DIR/report/, by `dfsr report`'s own code, so it is what a user
/// gets from `dfsr report DIR/results.db` or from a matrix).
int RunScenarios(const Args& a, const std::vector<std::string>& names, bool paper) {
  std::vector<dfsr::reports::RunRecord> records;
  const std::vector<std::string> configs =
      paper || a.configs_given ? a.configs : std::vector<std::string>{"default"};
  for (const std::string& config : configs) ConfigFor(a, config);  // Refusals before any work.
  bool ok = true;
  std::filesystem::create_directories(a.out);
  const std::filesystem::path dir(a.out);
  const std::string jsonl = (dir / "results.jsonl").string();
  const std::string db_path = (dir / "results.db").string();
  std::unique_ptr<dfsr::reports::ResultsDb> db;
  if (paper) {
    // `paper` writes a fresh table set.
    std::filesystem::remove(jsonl);
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::filesystem::remove(db_path + suffix);
    db = std::make_unique<dfsr::reports::ResultsDb>(db_path);
  }
  for (const std::string& name : names) {
    if (!a.quiet)
      std::cerr << "[dfsr] " << name << ": generating scenario (seed " << a.seed << ")"
                << std::endl;
    const dfsr::datasets::Scenario sc =
        dfsr::datasets::MakeScenario(name, a.seed, a.scenario_options);
    for (const std::string& config : configs) {
      const dfsr::bench::RunConfig cfg = ConfigFor(a, config);
      records.push_back(dfsr::bench::RunScenario(sc, cfg));
      dfsr::reports::AppendJsonLine(jsonl, records.back());
      if (db) db->Insert(dfsr::reports::CellOfRecord(records.back(), "paper"));
      std::cout << dfsr::reports::PaperText({records.back()}) << std::endl;
      // An inexact query (the paper's points) may miss roots: its safety violations are a
      // finding the tables show; every other check must hold.
      const auto& c = records.back().checks;
      const bool exact = dfsr::bench::ExpectsExactSafety(cfg);
      ok = ok && c.graph_mismatches == 0 && c.restore_mismatches == 0 &&
           (!exact || c.safety_violations == 0);
    }
  }
  const std::string md = (dir / (paper ? "paper.md" : "run.md")).string();
  std::ofstream(md) << "# dfsr: the paper's tables\n\n" << dfsr::reports::PaperMarkdown(records);
  std::cerr << "[dfsr] wrote " << md << " and " << jsonl << std::endl;
  if (db) {
    db.reset();  // Closed before the report opens it read-only.
    std::cerr << "[dfsr] wrote " << db_path << std::endl;
    dfsr::apps::ReportCommand(
        {db_path, "--out", (dir / "report").string(), "--title", "dfsr: the paper's tables"});
  }
  if (!ok) std::cerr << "[dfsr] ORACLE CHECKS FAILED (see the Checks lines)" << std::endl;
  return ok ? 0 : 3;
}

/// `dfsr compare-seeds`: the seed generators on the same seeds (scenario and draws from --seed).
int CompareSeeds(const Args& a) {
  const std::string name = a.scenario.empty() ? "cluster" : a.scenario;
  const dfsr::datasets::Scenario sc =
      dfsr::datasets::MakeScenario(name, a.seed, a.scenario_options);
  dfsr::bench::SeedComparisonOptions o;
  o.seeds = a.seeds;
  o.generators = a.generators;
  o.rng_seed = a.seed;
  if (!a.quiet) o.progress = [](const std::string& s) { std::cerr << "[dfsr] " << s << std::endl; };
  const dfsr::bench::SeedComparisonResult r = dfsr::bench::CompareSeedGenerators(sc, o);
  std::filesystem::create_directories(a.out);
  const std::string json = (std::filesystem::path(a.out) / "seed_comparison.json").string();
  const std::string md = (std::filesystem::path(a.out) / "seed_comparison.md").string();
  const std::string table = dfsr::bench::SeedComparisonMarkdown(r);
  std::ofstream(json) << dfsr::bench::SeedComparisonJson(r) << "\n";
  std::ofstream(md) << "# dfsr: seed generators compared\n\n" << table;
  std::cout << table << std::endl;
  std::cerr << "[dfsr] wrote " << md << " and " << json << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
                      std::string(argv[1]) == "help")) {
      std::cout << kUsage;
      return 0;
    }
    if (argc >= 2 && std::string(argv[1]) == "--version") {
      std::cout << "dfsr " << DFSR_VERSION << "\n";
      return 0;
    }
    // Subcommands with their own parsers (apps/commands.hpp).
    if (argc >= 2) {
      const std::string cmd = argv[1];
      const std::vector<std::string> rest(argv + 2, argv + argc);
      if (cmd == "bench") return dfsr::apps::BenchCommand(rest);
      if (cmd == "merge") return dfsr::apps::MergeCommand(rest);
      if (cmd == "report") return dfsr::apps::ReportCommand(rest);
    }
    const Args a = Parse(argc, argv);
    if (a.command == "list-variants") {
      std::cout << dfsr::variants::DescribeVariants();
      return 0;
    }
    if (a.command == "list-scenarios") {
      for (const auto& n : dfsr::datasets::ScenarioNames()) std::cout << n << "\n";
      return 0;
    }
    if (a.command == "paper") {
      if (a.scenarios.empty()) throw dfsr::Error("--scenarios: no scenario given");
      return RunScenarios(a, a.scenarios, true);
    }
    if (a.command == "compare-seeds") return CompareSeeds(a);
    if (a.command == "run") {
      if (a.scenario.empty()) throw dfsr::Error("run: --scenario NAME is required");
      return RunScenarios(a, {a.scenario}, false);
    }
    throw dfsr::Error(
        "unknown command '" + a.command +
        "'; commands: paper, run, compare-seeds, bench, merge, report, list-variants, "
        "list-scenarios");
  } catch (const std::exception& e) {
    std::cerr << "dfsr: error: " << e.what() << "\n";
    return 2;
  }
}
