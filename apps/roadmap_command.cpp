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
#include "dfsr/viz/mesh_files.hpp"
#include "dfsr/viz/scene.hpp"
#include "run_options.hpp"
#include "static_roadmap.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

/// The options of `roadmap`.
struct RoadmapArgs {
  StaticRoadmapArgs map;
  std::string out;
  bool quiet = false;
};

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

MapInput ReadInput(const StaticRoadmapArgs& a) {
  MapInput in;
  if (!a.map_file.path.empty()) {
    const datasets::MapLoadOptions o = a.map_file.LoadOptions();
    datasets::MapLoadInfo loaded;
    in.grid = datasets::LoadMap(a.map_file.path, o, &loaded);
    in.world_offset = loaded.shift;
    in.preparation = datasets::DescribePreparation(o, loaded);
    in.robot_radius = o.robot_radius;
    in.source = a.map_file.path;
    return in;
  }
  datasets::ScenarioOptions so;
  if (a.map_file.radius) so.robot_radius = *a.map_file.radius;
  datasets::Scenario sc = datasets::MakeScenario(a.scenario, a.seed, so);
  in.grid = std::move(sc.map);
  in.robot_radius = sc.robot_radius;
  in.roadmap = sc.roadmap;
  in.source = "scenario:" + a.scenario;
  return in;
}

StaticRoadmap BuildStaticRoadmap(const StaticRoadmapArgs& a,
                                 const std::function<void(const std::string&)>& say) {
  StaticRoadmap r;
  bench::RunConfig cfg = ConfigFor("default", a.overrides);
  say("reading " + (a.map_file.path.empty() ? "scenario " + a.scenario : a.map_file.path));
  r.input = ReadInput(a);
  const OccupancyGrid& g = r.input.grid;
  const auto t0 = Clock::now();
  const CspaceMap cspace = CspaceMap::Build(g, r.input.robot_radius);
  r.dilation_s = Seconds(t0, Clock::now());

  variants::RegisterBuiltinVariants();
  using variants::Seam;
  auto generator = variants::SeedGenerators().Create(cfg.variants[Seam::kSeedGenerator]);
  PolyhedronizationOptions popt = bench::PolyhedronizationFor(cfg, r.input.roadmap);
  popt.seed = HashCombine(a.seed, popt.seed);
  popt.threads = cfg.threads;
  say("polyhedronization to coverage " + std::to_string(popt.target_coverage));
  PolyhedronizationResult poly = Polyhedronize(cspace, *generator, popt);
  for (const Piece& p : poly.polytopes) r.violations += oracle::ExactStaticViolations(p, cspace);

  RoadmapOptions ropt = cfg.roadmap;
  ropt.robot_radius = r.input.robot_radius;
  ropt.query = variants::StabbingQueries().Create(cfg.variants[Seam::kQuery]);
  ropt.doors.point = variants::DoorPoints().Create(cfg.variants[Seam::kDoor]);
  ropt.doors.threads = cfg.threads;
  r.polytopes = poly.polytopes.size();
  r.roadmap = std::make_unique<DynamicRoadmap>(
      std::move(poly.polytopes), variants::StabbingIndexes().Create(cfg.variants[Seam::kStabbing]),
      variants::RedundancyChecks().Create(cfg.variants[Seam::kRedundancy]),
      variants::GraphUpdaters().Create(cfg.variants[Seam::kGraphUpdate]), ropt);
  const auto g0 = Clock::now();
  r.roadmap->BuildGraph();
  r.graph_s = Seconds(g0, Clock::now());

  datasets::RoadmapMapInfo map_info = datasets::MapInfoOf(g, r.input.source, r.input.robot_radius);
  for (int k = 0; k < 3; ++k) map_info.world_offset[k] = r.input.world_offset[k];
  r.file = datasets::RoadmapFileOf(*r.roadmap, std::move(map_info), cfg.variants.ToRecordMap());
  r.file.statistics = {{"coverage", poly.coverage},
                       {"target_coverage", popt.target_coverage},
                       {"samples", static_cast<double>(poly.samples)},
                       {"polyhedronization_s", poly.seconds},
                       {"graph_s", r.graph_s},
                       {"static_violations", static_cast<double>(r.violations)}};
  r.poly_stats = std::move(poly);
  r.target_coverage = popt.target_coverage;
  return r;
}

namespace {

int BuildRoadmap(const RoadmapArgs& args) {
  const StaticRoadmapArgs& a = args.map;
  auto say = [&args](const std::string& line) {
    if (!args.quiet) std::cerr << "[dfsr] " << line << std::endl;
  };
  const std::string ext = std::filesystem::path(args.out).extension().string();
  const bool mesh = viz::IsMeshFile(args.out);
  if (ext != ".json" && ext != ".dfsrmap" && ext != ".bin" && !mesh) {
    throw Error("--out " + args.out +
                ": use .json (JSON), .dfsrmap / .bin (binary), or .ply / .obj (a mesh export)");
  }
  const StaticRoadmap r = BuildStaticRoadmap(a, say);
  const MapInput& in = r.input;
  const OccupancyGrid& g = in.grid;
  const PolyhedronizationResult& poly = r.poly_stats;
  const std::size_t violations = r.violations;
  const std::size_t polytopes = r.polytopes;
  const double graph_s = r.graph_s;
  const DynamicRoadmap& roadmap = *r.roadmap;
  const datasets::RoadmapFile& file = r.file;
  if (mesh)
    viz::WriteMeshFile(args.out, viz::SceneOf(file));
  else
    datasets::WriteRoadmapFile(args.out, file);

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
    << (in.preparation.empty() ? std::string() : "  prepared: " + in.preparation + "\n")
    << "  voxels: free " << g.Count(Cell::kFree) << ", occupied " << g.Count(Cell::kOccupied)
    << ", unknown " << g.Count(Cell::kUnknown) << "\n"
    << "  robot radius " << in.robot_radius << " m: c-space free voxels " << poly.free_voxels
    << " (dilation " << r.dilation_s << " s)\n"
    << "roadmap: " << polytopes << " polytopes, " << roadmap.graph().edge_count() << " edges\n"
    << "  coverage " << poly.coverage << " (target " << r.target_coverage << "), " << poly.samples
    << " samples, " << poly.rejected << " rejected\n"
    << "  build: polyhedronization " << poly.seconds << " s, graph " << graph_s << " s\n"
    << "  variants:";
  for (const auto& [seam, spec] : file.variants) s << " " << seam << "=" << spec;
  s << "\n"
    << "static safety: "
    << (violations == 0 ? "passed (no blocked c-space voxel inside any polytope)"
                        : "FAILED (" + std::to_string(violations) + " violations)")
    << "\n"
    << "wrote " << args.out << " ("
    << (mesh             ? "mesh"
        : ext == ".json" ? "JSON"
                         : "binary")
    << ", " << std::filesystem::file_size(args.out) << " bytes)\n";
  std::cout << s.str();
  return violations == 0 ? 0 : 3;
}

}  // namespace

void AddStaticRoadmapOptions(CLI::App& cmd, StaticRoadmapArgs& a) {
  CLI::Option* scenario = cmd.add_option("--scenario", a.scenario, "a built-in scenario's map")
                              ->type_name("NAME")
                              ->check(ScenarioName());
  AddMapOptions(cmd, a.map_file, scenario);
  cmd.add_option("--seed", a.seed, "polyhedronization seed (and a scenario's)")
      ->type_name("N")
      ->check(IntegerIn(0, 1LL << 62))
      ->capture_default_str();
  for (const variants::Seam seam : {variants::Seam::kSeedGenerator, variants::Seam::kStabbing,
                                    variants::Seam::kDoor, variants::Seam::kGraphUpdate})
    AddSeamOption(cmd, a.overrides, seam);
  AddBuildOptions(cmd, a.overrides);
}

void RequireMapOrScenario(const StaticRoadmapArgs& a) {
  if (a.map_file.path.empty() && a.scenario.empty())
    throw CLI::RequiredError("--map or --scenario");
}

Command AddRoadmapCommand(CLI::App& dfsr) {
  auto a = std::make_shared<RoadmapArgs>();
  CLI::App* cmd = dfsr.add_subcommand(
      "roadmap", "the static roadmap of a map file or a scenario: statistics and a roadmap file");
  AddStaticRoadmapOptions(*cmd, a->map);
  cmd->add_option("--out", a->out,
                  "the roadmap file: .json or .dfsrmap / .bin (binary); or a mesh of it: .ply or "
                  ".obj (+ .mtl)")
      ->type_name("ROADMAP")
      ->required();
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  cmd->footer(
      "Give --map or --scenario. The graph updater is recorded for later dynamic use (a "
      "chebyshev-reusing updater refuses --door centroid).  Prints the map's voxels, the roadmap's "
      "polytopes, edges, "
      "coverage and build times, and the static safety check (exit 3 if it fails); writes "
      "ROADMAP (docs/FORMATS.md): a roadmap file, or a PLY / OBJ mesh of its polytopes coloured "
      "by state with the graph as line segments.");
  return {cmd, [a] {
            RequireMapOrScenario(a->map);
            return BuildRoadmap(*a);
          }};
}

}  // namespace dfsr::apps
