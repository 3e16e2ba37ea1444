// `dfsr roadmap`: a researcher's own map (or a built-in scenario's static map) in, the static
// roadmap's statistics and a roadmap file (docs/FORMATS.md) out.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/datasets/map_loader.hpp"
#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "dfsr/geometry/rng.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/registry.hpp"
#include "run_options.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

using Clock = std::chrono::steady_clock;

/// The options of `roadmap`.
struct RoadmapArgs {
  std::string map_path;  ///< --map; empty: --scenario.
  std::string scenario;
  double resolution = 0.0;
  std::optional<double> radius;
  std::string unknown_as = "unknown";
  std::string up_axis = "z";
  std::uint64_t seed = 1;
  RunOverrides overrides;
  std::string out;
  bool quiet = false;
};

Cell CellNamed(const std::string& name) {
  if (name == "occupied") return Cell::kOccupied;
  if (name == "free") return Cell::kFree;
  return Cell::kUnknown;
}

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// The map and robot radius the command works on, and what it is called in the file.
struct MapInput {
  OccupancyGrid grid;
  double robot_radius = 0.2;
  std::string source;
  Vec3 world_offset = Vec3::Zero();   ///< World = grid frame + this (datasets::MapLoadInfo).
  datasets::ScenarioRoadmap roadmap;  ///< A scenario's own coverage and local box.
};

MapInput ReadInput(const RoadmapArgs& a) {
  MapInput in;
  if (!a.map_path.empty()) {
    datasets::MapLoadOptions o;
    o.resolution = a.resolution;
    o.robot_radius = a.radius.value_or(0.2);
    o.unknown_as = CellNamed(a.unknown_as);
    o.up_axis = datasets::ParseUpAxis(a.up_axis);
    datasets::MapLoadInfo loaded;
    in.grid = datasets::LoadMap(a.map_path, o, &loaded);
    in.world_offset = loaded.shift;
    in.robot_radius = o.robot_radius;
    in.source = a.map_path;
    return in;
  }
  datasets::ScenarioOptions so;
  if (a.radius) so.robot_radius = *a.radius;
  datasets::Scenario sc = datasets::MakeScenario(a.scenario, a.seed, so);
  in.grid = std::move(sc.map);
  in.robot_radius = sc.robot_radius;
  in.roadmap = sc.roadmap;
  in.source = "scenario:" + a.scenario;
  return in;
}

int BuildRoadmap(const RoadmapArgs& a) {
  bench::RunConfig cfg = ConfigFor("default", a.overrides);
  auto say = [&a](const std::string& line) {
    if (!a.quiet) std::cerr << "[dfsr] " << line << std::endl;
  };
  const std::string ext = std::filesystem::path(a.out).extension().string();
  if (ext != ".json" && ext != ".dfsrmap" && ext != ".bin") {
    throw Error("--out " + a.out + ": use .json (JSON) or .dfsrmap / .bin (binary)");
  }
  say("reading " + (a.map_path.empty() ? "scenario " + a.scenario : a.map_path));
  const MapInput in = ReadInput(a);
  const OccupancyGrid& g = in.grid;
  const auto t0 = Clock::now();
  const CspaceMap cspace = CspaceMap::Build(g, in.robot_radius);
  const auto t1 = Clock::now();

  variants::RegisterBuiltinVariants();
  using variants::Seam;
  auto generator = variants::SeedGenerators().Create(cfg.variants[Seam::kSeedGenerator]);
  PolyhedronizationOptions popt = bench::PolyhedronizationFor(cfg, in.roadmap);
  popt.seed = HashCombine(a.seed, popt.seed);
  popt.threads = cfg.threads;
  say("polyhedronization to coverage " + std::to_string(popt.target_coverage));
  PolyhedronizationResult poly = Polyhedronize(cspace, *generator, popt);
  std::size_t violations = 0;
  for (const Piece& p : poly.polytopes) violations += oracle::ExactStaticViolations(p, cspace);

  RoadmapOptions ropt = cfg.roadmap;
  ropt.robot_radius = in.robot_radius;
  ropt.query = variants::StabbingQueries().Create(cfg.variants[Seam::kQuery]);
  ropt.doors.point = variants::DoorPoints().Create(cfg.variants[Seam::kDoor]);
  ropt.doors.threads = cfg.threads;
  const std::size_t polytopes = poly.polytopes.size();
  DynamicRoadmap roadmap(std::move(poly.polytopes),
                         variants::StabbingIndexes().Create(cfg.variants[Seam::kStabbing]),
                         variants::RedundancyChecks().Create(cfg.variants[Seam::kRedundancy]),
                         variants::GraphUpdaters().Create(cfg.variants[Seam::kGraphUpdate]), ropt);
  const auto g0 = Clock::now();
  roadmap.BuildGraph();
  const double graph_s = Seconds(g0, Clock::now());

  datasets::RoadmapMapInfo map_info = datasets::MapInfoOf(g, in.source, in.robot_radius);
  for (int k = 0; k < 3; ++k) map_info.world_offset[k] = in.world_offset[k];
  datasets::RoadmapFile file =
      datasets::RoadmapFileOf(roadmap, std::move(map_info), cfg.variants.ToRecordMap());
  file.statistics = {{"coverage", poly.coverage},
                     {"target_coverage", popt.target_coverage},
                     {"samples", static_cast<double>(poly.samples)},
                     {"polyhedronization_s", poly.seconds},
                     {"graph_s", graph_s},
                     {"static_violations", static_cast<double>(violations)}};
  datasets::WriteRoadmapFile(a.out, file);

  const Index3& d = g.dims();
  std::ostringstream s;
  s << std::setprecision(4);
  s << "map: " << in.source << "\n"
    << "  grid " << d.x() << " x " << d.y() << " x " << d.z() << " at " << g.resolution()
    << " m, origin (" << g.origin().x() << ", " << g.origin().y() << ", " << g.origin().z() << ")\n"
    << (in.world_offset.isZero()
            ? std::string()
            : "  local frame: world = grid frame + (" + std::to_string(in.world_offset.x()) + ", " +
                  std::to_string(in.world_offset.y()) + ", " + std::to_string(in.world_offset.z()) +
                  ") m\n")
    << "  voxels: free " << g.Count(Cell::kFree) << ", occupied " << g.Count(Cell::kOccupied)
    << ", unknown " << g.Count(Cell::kUnknown) << "\n"
    << "  robot radius " << in.robot_radius << " m: c-space free voxels " << poly.free_voxels
    << " (dilation " << Seconds(t0, t1) << " s)\n"
    << "roadmap: " << polytopes << " polytopes, " << roadmap.graph().edge_count() << " edges\n"
    << "  coverage " << poly.coverage << " (target " << popt.target_coverage << "), "
    << poly.samples << " samples, " << poly.rejected << " rejected\n"
    << "  build: polyhedronization " << poly.seconds << " s, graph " << graph_s << " s\n"
    << "  variants:";
  for (const auto& [seam, spec] : file.variants) s << " " << seam << "=" << spec;
  s << "\n"
    << "static safety: "
    << (violations == 0 ? "passed (no blocked c-space voxel inside any polytope)"
                        : "FAILED (" + std::to_string(violations) + " violations)")
    << "\n"
    << "wrote " << a.out << " (" << (ext == ".json" ? "JSON" : "binary") << ", "
    << std::filesystem::file_size(a.out) << " bytes)\n";
  std::cout << s.str();
  return violations == 0 ? 0 : 3;
}

}  // namespace

Command AddRoadmapCommand(CLI::App& dfsr) {
  auto a = std::make_shared<RoadmapArgs>();
  CLI::App* cmd = dfsr.add_subcommand(
      "roadmap", "the static roadmap of a map file or a scenario: statistics and a roadmap file");
  CLI::Option* map = cmd->add_option(
                            "--map", a->map_path,
                            "a map file: " +
                                [] {
                                  std::string s;
                                  for (const datasets::MapFormat& f : datasets::MapFormats())
                                    for (const std::string& e : f.extensions)
                                      s += (s.empty() ? "" : ", ") + e;
                                  return s;
                                }())
                         ->type_name("FILE");
  CLI::Option* scenario = cmd->add_option("--scenario", a->scenario, "a built-in scenario's map")
                              ->type_name("NAME")
                              ->check(ScenarioName());
  map->excludes(scenario);
  CLI::Option* res =
      cmd->add_option("--res", a->resolution, "grid voxel size of the map file (m); 0 = its own")
          ->type_name("R")
          ->check(NumberIn(0.0, 10.0, false))
          ->capture_default_str();
  res->excludes(scenario);
  cmd->add_option("--radius", a->radius,
                  "robot radius (m) the c-space is dilated by; default 0.2 (a scenario: its own)")
      ->type_name("r")
      ->check(NumberIn(0.0, 2.0, false));
  cmd->add_option("--unknown-as", a->unknown_as,
                  "what unobserved space of a map file becomes (unknown is blocked like occupied; "
                  "free is unsafe)")
      ->type_name("CELL")
      ->check(OneOf("cell", {"unknown", "occupied", "free"}))
      ->capture_default_str()
      ->excludes(scenario);
  cmd->add_option("--up-axis", a->up_axis,
                  "point clouds and meshes: the file's axis that points up (a camera-frame "
                  "scan: -y)")
      ->type_name("AXIS")
      ->check(OneOf("axis", {"z", "-z", "y", "-y", "x", "-x"}))
      ->capture_default_str()
      ->excludes(scenario);
  cmd->add_option("--seed", a->seed, "polyhedronization seed (and a scenario's)")
      ->type_name("N")
      ->check(IntegerIn(0, 1LL << 62))
      ->capture_default_str();
  for (const variants::Seam seam : {variants::Seam::kSeedGenerator, variants::Seam::kStabbing,
                                    variants::Seam::kDoor, variants::Seam::kGraphUpdate})
    AddSeamOption(*cmd, a->overrides, seam);
  AddBuildOptions(*cmd, a->overrides);
  cmd->add_option("--out", a->out, "the roadmap file: .json or .dfsrmap / .bin (binary)")
      ->type_name("ROADMAP")
      ->required();
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  cmd->footer(
      "Give --map or --scenario. The graph updater is recorded for later dynamic use (a "
      "chebyshev-reusing updater refuses --door centroid).  Prints the map's voxels, the roadmap's "
      "polytopes, edges, "
      "coverage and build times, and the static safety check (exit 3 if it fails); writes "
      "ROADMAP (docs/FORMATS.md).");
  return {cmd, [a] {
            if (a->map_path.empty() && a->scenario.empty())
              throw CLI::RequiredError("--map or --scenario");
            return BuildRoadmap(*a);
          }};
}

}  // namespace dfsr::apps
