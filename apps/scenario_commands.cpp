// `dfsr paper`, `dfsr run` and `dfsr compare-seeds`: the commands that run built-in scenarios.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/bench/seed_comparison.hpp"
#include "dfsr/datasets/map_scenario.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/reports/paper_table.hpp"
#include "dfsr/reports/report_tables.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/results_json.hpp"
#include "dfsr/reports/table.hpp"
#include "dfsr/viz/html_viewer.hpp"
#include "dfsr/viz/scene.hpp"
#include "dfsr/viz/vtk_series.hpp"
#include "map_options.hpp"
#include "run_options.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

constexpr const char* kSpecFooter =
    "A SPEC is a variant name with optional parameters, e.g. rils(points=corners); `dfsr "
    "list-variants` lists every variant and parameter.";

void PrintProgress(const std::string& line) { std::cerr << "[dfsr] " << line << std::endl; }

/// The options of `paper` and `run`.
struct ScenarioRun {
  std::vector<std::string> scenarios;
  MapChoice map;  ///< `run --map FILE`: the map file instead of a scenario.
  MapObstacleChoice map_obstacles;
  std::vector<std::string> configs;  ///< Named configurations, one run each per scenario.
  ScenarioChoice scenario;
  RunOverrides overrides;
  std::string out = "reports/out/paper";
  bool quiet = false;
  std::string export_vtk;   ///< `run`: a VTK time series per run into this folder.
  std::string export_html;  ///< `run`: an HTML viewer per run into this folder.
  int export_every = 1;     ///< Record every k-th tick.
  /// `paper`: the configuration the comparison table's speed-ups are over (one of configs).
  std::string reference;
  bool reference_given = false;  ///< --reference given; else configs[0] if it is not listed.
};

/// Records a run's ticks as a VTK series and/or viewer frames (`run --export-vtk/--export-html`).
struct RunExport {
  std::unique_ptr<viz::VtkSeriesWriter> vtk;
  std::unique_ptr<viz::ViewerData> viewer;
  std::string html;
  viz::Scene map_voxels;  ///< The map's voxels, moved into the viewer's first frame.
};

/// Sets cfg.on_tick to record into `e`, named `stem` (scenario-config), as `a` asks. The viewer
/// also gets the map's occupied voxels (its "map" layer, off until toggled), as `dfsr render
/// --voxels` gives them; they are gathered first, so a map too big to show stops the command
/// before the run.
void AttachExport(const ScenarioRun& a, const std::string& stem, const OccupancyGrid& map,
                  bench::RunConfig& cfg, RunExport& e) {
  if (a.export_vtk.empty() && a.export_html.empty()) return;
  if (!a.export_vtk.empty()) e.vtk = std::make_unique<viz::VtkSeriesWriter>(a.export_vtk, stem);
  if (!a.export_html.empty()) {
    std::filesystem::create_directories(a.export_html);
    e.viewer = std::make_unique<viz::ViewerData>();
    e.html = (std::filesystem::path(a.export_html) / (stem + ".html")).string();
    viz::AddMapVoxels(e.map_voxels, map);
  }
  const int every = a.export_every;
  cfg.on_tick = [&e, every](int tick, double time, const DynamicRoadmap& roadmap,
                            std::span<const std::optional<Obb>> placed) {
    if (tick % every != 0) return;
    viz::Scene scene = viz::SceneOf(roadmap, placed);
    scene.time = time;
    if (e.vtk) e.vtk->Add(scene);
    if (e.viewer) {
      // The viewer keeps the first frame's voxels for every frame.
      if (e.viewer->frames() == 0) scene.voxels = std::move(e.map_voxels.voxels);
      e.viewer->Add(scene);
    }
  };
}

/// Writes what `e` recorded; prints what it wrote.
void FinishExport(RunExport& e, const std::string& title) {
  if (e.vtk)
    std::cerr << "[dfsr] wrote " << e.vtk->Finish() << " (" << e.vtk->frames() << " frames)"
              << std::endl;
  if (e.viewer) {
    viz::HtmlViewerOptions vo;
    vo.title = title;
    viz::WriteHtmlViewer(e.html, *e.viewer, vo);
    std::cerr << "[dfsr] wrote " << e.html << " (" << e.viewer->frames() << " frames)" << std::endl;
  }
}

/// The options `paper` and `run` share; `writes` (the footer) says what the command writes.
void AddScenarioRunOptions(CLI::App& command, ScenarioRun& a, const std::string& writes) {
  AddConfigsOption(command, a.configs);
  command.add_option("--out", a.out, "output folder")->type_name("DIR")->capture_default_str();
  command.add_flag("--quiet", a.quiet, "no progress lines");
  AddScenarioOptions(command, a.scenario);
  AddRunOptions(command, a.overrides);
  command.footer(writes + "\n" + kSpecFooter);
}

/// Runs every scenario under every named configuration (scenarios outermost), printing each
/// run's table. Writes results.jsonl and paper.md (or run.md); `paper` also writes a fresh
/// results.db and its report (DIR/report/, by `dfsr report`'s own code, so it is what a user
/// gets from `dfsr report DIR/results.db` or from a matrix).
int RunScenarios(const ScenarioRun& a, bool paper) {
  std::vector<reports::RunRecord> records;
  bool ok = true;
  std::filesystem::create_directories(a.out);
  const std::filesystem::path dir(a.out);
  const std::string jsonl = (dir / "results.jsonl").string();
  const std::string db_path = (dir / "results.db").string();
  std::unique_ptr<reports::ResultsDb> db;
  if (paper) {
    // `paper` writes a fresh table set.
    std::filesystem::remove(jsonl);
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::filesystem::remove(db_path + suffix);
    db = std::make_unique<reports::ResultsDb>(db_path);
  }
  // Every configuration first: a refused combination stops the command before any work.
  for (const std::string& config : a.configs) ConfigFor(config, a.overrides);
  std::string reference = a.reference;
  if (paper && std::find(a.configs.begin(), a.configs.end(), reference) == a.configs.end()) {
    if (a.reference_given)
      throw Error("--reference " + reference + " is not one of --configs (" + JoinComma(a.configs) +
                  ")");
    reference = a.configs.front();  // The default reference was not asked for: the first.
  }
  // A map file is one scenario; its radius is --radius, as for a built-in one.
  datasets::ScenarioOptions options = a.scenario.options;
  if (a.map.radius) options.robot_radius = *a.map.radius;
  std::optional<datasets::MapScenarioSpec> map;
  if (!a.map.path.empty()) map = MapScenarioOf(a.map, a.map_obstacles);
  const std::vector<std::string> names =
      map ? std::vector<std::string>{datasets::MapScenarioName(*map)} : a.scenarios;
  for (const std::string& name : names) {
    if (!a.quiet)
      std::cerr << "[dfsr] " << name << ": generating scenario (seed " << a.scenario.seed << ")"
                << std::endl;
    const datasets::Scenario sc = map ? datasets::MakeMapScenario(*map, a.scenario.seed, options)
                                      : datasets::MakeScenario(name, a.scenario.seed, options);
    if (!a.quiet && map) std::cerr << "[dfsr] " << sc.description << std::endl;
    for (const std::string& config : a.configs) {
      bench::RunConfig cfg = ConfigFor(config, a.overrides);
      if (!a.quiet) cfg.progress = PrintProgress;
      RunExport exported;
      AttachExport(a, name + "-" + config, sc.map, cfg, exported);
      records.push_back(bench::RunScenario(sc, cfg));
      FinishExport(exported, "dfsr run: " + name + ", " + config);
      reports::AppendJsonLine(jsonl, records.back());
      if (db) db->Insert(reports::CellOfRecord(records.back(), "paper"));
      std::cout << reports::PaperText({records.back()}) << std::endl;
      // An inexact query (the paper's points) may miss roots: its checked known misses are a
      // finding the tables show; every other violation and every other check must hold.
      ok = ok && records.back().checks.passed();
    }
  }
  const std::string md = (dir / (paper ? "paper.md" : "run.md")).string();
  reports::ReportTableOptions tables;
  tables.reference_config = reference;
  tables.config_order = a.configs;
  tables.published_rows = true;
  std::string comparison;
  if (paper && records.size() > 1) {
    const reports::ReportSection s = reports::ConfigComparisonSection(records, tables);
    std::cout << reports::RenderText(s.tables.front()) << std::endl;
    comparison = "## " + s.title + "\n\n";
    for (const std::string& p : s.paragraphs) comparison += p + "\n\n";
    comparison += reports::RenderMarkdown(s.tables.front()) + "\n";
  }
  WriteFileAtomically(
      md, "# dfsr: the paper's tables\n\n" + comparison + reports::PaperMarkdown(records));
  std::cerr << "[dfsr] wrote " << md << " and " << jsonl << std::endl;
  if (db) {
    db.reset();  // Closed before the report opens it read-only.
    std::cerr << "[dfsr] wrote " << db_path << std::endl;
    reports::ReportRequest report;
    report.db_path = db_path;
    report.out_dir = (dir / "report").string();
    report.title = "dfsr: the paper's tables";
    report.tables = tables;
    ReportDatabase(report, {});
  }
  if (!ok) std::cerr << "[dfsr] ORACLE CHECKS FAILED (see the Checks lines)" << std::endl;
  return ok ? 0 : 3;
}

/// The options of `compare-seeds`.
struct CompareSeedsArgs {
  std::string scenario = "cluster";
  ScenarioChoice choice;
  std::size_t seeds = bench::SeedComparisonOptions{}.seeds;
  std::vector<std::string> generators;  ///< Empty: every registered one.
  std::string out = "reports/out/seeds";
  bool quiet = false;
};

/// The seed generators on the same seeds (scenario and draws from --seed).
int CompareSeeds(const CompareSeedsArgs& a) {
  const datasets::Scenario sc = datasets::MakeScenario(a.scenario, a.choice.seed, a.choice.options);
  bench::SeedComparisonOptions o;
  o.seeds = a.seeds;
  o.generators = a.generators;
  o.rng_seed = a.choice.seed;
  if (!a.quiet) o.progress = PrintProgress;
  const bench::SeedComparisonResult r = bench::CompareSeedGenerators(sc, o);
  std::filesystem::create_directories(a.out);
  const std::string json = (std::filesystem::path(a.out) / "seed_comparison.json").string();
  const std::string md = (std::filesystem::path(a.out) / "seed_comparison.md").string();
  const std::string table = bench::SeedComparisonMarkdown(r);
  WriteFileAtomically(json, bench::SeedComparisonJson(r) + "\n");
  WriteFileAtomically(md, "# dfsr: seed generators compared\n\n" + table);
  std::cout << table << std::endl;
  std::cerr << "[dfsr] wrote " << md << " and " << json << std::endl;
  return 0;
}

/// `dfsr paper`'s configurations and reference: faithful (the paper as written), paper and
/// default, over faithful; where no `faithful` is registered, over `baseline` instead.
void PaperDefaults(ScenarioRun& a) {
  const std::vector<std::string> names = bench::NamedConfigNames();
  const bool faithful = std::find(names.begin(), names.end(), "faithful") != names.end();
  a.reference = faithful ? "faithful" : "baseline";
  a.configs = {a.reference, "paper", "default"};
}

}  // namespace

Command AddPaperCommand(CLI::App& dfsr) {
  auto a = std::make_shared<ScenarioRun>();
  a->scenarios = datasets::ScenarioNames();  // Today's three, then the paper-scale ones.
  PaperDefaults(*a);
  CLI::App* cmd =
      dfsr.add_subcommand("paper", "the paper's three timing tables on the built-in scenarios");
  cmd->add_option("--scenarios", a->scenarios, "scenarios, in order")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->capture_default_str()
      ->check(ScenarioName());
  cmd->add_option_function<std::string>(
         "--reference",
         [a](const std::string& name) {
           a->reference = name;
           a->reference_given = true;
         },
         "the configuration the comparison table's speed-ups are over; one of --configs "
         "(default: faithful where it is registered, else baseline; the first of --configs "
         "when that is not among them)")
      ->type_name("CONFIG")
      ->default_str(a->reference);
  AddScenarioRunOptions(*cmd, *a,
                        "Writes DIR/paper.md (first the comparison table: per scenario the "
                        "configurations' mean t_d, t_r, t_g and tick, their speed-up over "
                        "--reference and the paper's published figures; then each run's "
                        "tables), DIR/results.jsonl, a fresh DIR/results.db and its report "
                        "DIR/report/ (as `dfsr report` writes it).");
  return {cmd, [a] { return RunScenarios(*a, true); }};
}

Command AddRunCommand(CLI::App& dfsr) {
  auto a = std::make_shared<ScenarioRun>();
  a->configs = {"default"};
  CLI::App* cmd =
      dfsr.add_subcommand("run", "one scenario or map-file run: its table and a results.jsonl row");
  CLI::Option* scenario =
      cmd->add_option_function<std::string>(
             "--scenario", [a](const std::string& name) { a->scenarios = {name}; },
             "a built-in scenario")
          ->type_name("NAME")
          ->check(ScenarioName());
  CLI::Option* map = AddMapOptions(*cmd, a->map, scenario);
  AddMapObstacleOptions(*cmd, a->map_obstacles, map);
  cmd->add_option("--export-vtk", a->export_vtk,
                  "also write each run as a VTK time series for ParaView: "
                  "VTKDIR/SCENARIO-CONFIG.pvd and one .vtp per recorded tick")
      ->type_name("VTKDIR");
  cmd->add_option("--export-html", a->export_html,
                  "also write each run as an HTML viewer: HTMLDIR/SCENARIO-CONFIG.html")
      ->type_name("HTMLDIR");
  cmd->add_option("--export-every", a->export_every, "record every k-th tick for the exports")
      ->type_name("K")
      ->check(IntegerIn(1, 1000000))
      ->capture_default_str();
  AddScenarioRunOptions(*cmd, *a,
                        "Give --scenario or --map. On a map file the dynamic obstacles "
                        "(--obstacles of --obstacle-size at --obstacle-speed) are placed on "
                        "seeded loops free of the map's occupied and unknown voxels, or "
                        "replayed from --obstacle-csv; the scenario is map:<file stem>.\n"
                        "Writes DIR/run.md and appends a row per configuration to "
                        "DIR/results.jsonl.");
  return {cmd, [a] {
            if (a->map.path.empty() && a->scenarios.empty())
              throw CLI::RequiredError("--scenario or --map");
            return RunScenarios(*a, false);
          }};
}

Command AddCompareSeedsCommand(CLI::App& dfsr) {
  auto a = std::make_shared<CompareSeedsArgs>();
  CLI::App* cmd = dfsr.add_subcommand(
      "compare-seeds", "every seed generator on the same seeds: time, faces, volume, safety");
  cmd->add_option("--scenario", a->scenario, "the scenario")
      ->type_name("NAME")
      ->capture_default_str()
      ->check(ScenarioName());
  cmd->add_option("--seeds", a->seeds, "seeds per generator")
      ->type_name("N")
      ->check(IntegerIn(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--generators", a->generators,
                  "seed generator specs; default: every registered one (" +
                      JoinComma(variants::VariantNames(variants::Seam::kSeedGenerator)) + ")")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->check(SeamSpec(variants::Seam::kSeedGenerator));
  cmd->add_option("--out", a->out, "output folder")->type_name("DIR")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  AddScenarioOptions(*cmd, a->choice);
  cmd->footer(
      "Writes DIR/seed_comparison.{json,md}. --seed also seeds the draws of the seed points.");
  return {cmd, [a] { return CompareSeeds(*a); }};
}

}  // namespace dfsr::apps
