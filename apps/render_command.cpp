// `dfsr render`: figures of a map's static roadmap (PNG, drawn by dfsr/viz's software
// rasteriser) and the HTML viewer, of a roadmap built as `dfsr roadmap` builds it or read from a
// roadmap file.
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "dfsr/datasets/map_loader.hpp"
#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/variants/registry.hpp"
#include "dfsr/viz/figures.hpp"
#include "dfsr/viz/html_viewer.hpp"
#include "dfsr/viz/scene.hpp"
#include "static_roadmap.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

/// The options of `render`.
struct RenderArgs {
  StaticRoadmapArgs map;
  std::string roadmap;  ///< --roadmap: a roadmap file instead of building one.
  std::string figure = "all";
  std::string out;
  std::string size = "1200x900";
  double azimuth = -60.0, elevation = 35.0;
  bool ortho = false;
  double slice_z = std::nan("");
  bool voxels = false;  ///< The viewer: embed the map's voxels.
  bool quiet = false;
};

/// WxH, each in [16, 8192].
std::pair<int, int> ParseSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  std::istringstream in(s);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || (in >> rest) || w < 16 || h < 16 ||
      w > 8192 || h > 8192)
    throw Error("--size " + s + ": expected WIDTHxHEIGHT, each in [16, 8192] pixels");
  return {w, h};
}

/// What the figures show: a roadmap file's model and, where it is known, the map it was built on.
struct RenderInput {
  datasets::RoadmapFile file;
  std::optional<OccupancyGrid> grid;  ///< Unset: no map voxels (and no map figure).
  std::string source;
  std::string note;  ///< Why there is no map, for the summary.
};

/// The map a roadmap file was built on, if it can be had: --map (with its options), else the
/// file's own source read at its resolution with default options; either must give the grid the
/// file's checksum names. --map that gives another grid is an error; the source, a note.
void AddMapOfFile(const RenderArgs& a, RenderInput& in) {
  const datasets::RoadmapMapInfo& m = in.file.map;
  // --radius may come with the other map options; it must be the file's.
  if (a.map.map_file.radius && *a.map.map_file.radius != m.robot_radius)
    throw Error("--radius " + std::to_string(*a.map.map_file.radius) + ": " + a.roadmap +
                " was built for a robot radius of " + std::to_string(m.robot_radius) + " m");
  if (!a.map.map_file.path.empty()) {
    OccupancyGrid g = datasets::LoadMap(a.map.map_file.path, a.map.map_file.LoadOptions());
    if (g.Checksum() != m.checksum)
      throw Error("--map " + a.map.map_file.path + ": this grid (checksum " +
                  std::to_string(g.Checksum()) + ") is not the one " + a.roadmap +
                  " was built on (checksum " + std::to_string(m.checksum) +
                  "); give the map options it was built with (--res, --up-axis, --crop, ...)");
    in.grid = std::move(g);
    return;
  }
  std::error_code ec;
  if (m.source.rfind("scenario:", 0) == 0 || !std::filesystem::is_regular_file(m.source, ec)) {
    in.note = "the roadmap's map " + m.source + " is not a file here: give --map to show it";
    return;
  }
  datasets::MapLoadOptions o;
  o.resolution = m.resolution;
  try {
    OccupancyGrid g = datasets::LoadMap(m.source, o);
    if (g.Checksum() == m.checksum) {
      in.grid = std::move(g);
      return;
    }
  } catch (const Error&) {
    // Read with the default options it may not load at all: the note says what to do.
  }
  in.note = "the roadmap's map " + m.source +
            " read with default options is not the grid it was built on: give --map and its "
            "options to show it";
}

RenderInput ReadRenderInput(const RenderArgs& a,
                            const std::function<void(const std::string&)>& say) {
  RenderInput in;
  if (!a.roadmap.empty()) {
    say("reading " + a.roadmap);
    in.file = datasets::ReadRoadmapFile(a.roadmap);
    in.source = a.roadmap;
    AddMapOfFile(a, in);
    return in;
  }
  StaticRoadmap r = BuildStaticRoadmap(a.map, say);
  in.file = std::move(r.file);
  in.grid = std::move(r.input.grid);
  in.source = r.input.source;
  return in;
}

/// The scene before one obstacle meets the file's largest root polytope and after: that
/// polytope, and its pieces, each with the obstacle (a box at the polytope's centroid, a quarter
/// of its size and at most 1 m on a side, turned 25 degrees about z). The polytope is
/// decomposed in a roadmap of its own, with the file's variants (the default configuration's
/// for seams it does not name) and robot radius: Algorithm 2 on one leaf involves only that leaf
/// and its pieces, so its pieces are those the whole roadmap would make.
std::pair<viz::Scene, viz::Scene> OneDecomposition(const datasets::RoadmapFile& file,
                                                   const RunOverrides& overrides) {
  const datasets::RoadmapFileNode* best = nullptr;
  Piece piece;
  for (const datasets::RoadmapFileNode& n : file.nodes) {
    if (n.parent >= 0) continue;
    Piece p = Piece::FromPolytope(datasets::PolytopeOf(n));
    if (p.empty()) continue;
    if (best == nullptr || p.geometry.volume > piece.geometry.volume) {
      best = &n;
      piece = std::move(p);
    }
  }
  if (best == nullptr) throw Error("the roadmap has no polytope to decompose");
  bench::RunConfig cfg = ConfigFor("default", overrides);
  for (const auto& [record, spec] : file.variants) {
    try {
      cfg.variants.Set(variants::SeamFromRecord(record), spec);
    } catch (const Error&) {
      // A seam this build does not know: the default configuration's.
    }
  }
  variants::RegisterBuiltinVariants();
  using variants::Seam;
  RoadmapOptions ropt = cfg.roadmap;
  ropt.robot_radius = file.map.robot_radius;
  ropt.query = variants::StabbingQueries().Create(cfg.variants[Seam::kQuery]);
  ropt.doors.point = variants::DoorPoints().Create(cfg.variants[Seam::kDoor]);
  const PolytopeGeometry g = piece.geometry;
  std::vector<Piece> roots;
  roots.push_back(std::move(piece));
  DynamicRoadmap roadmap(std::move(roots),
                         variants::StabbingIndexes().Create(cfg.variants[Seam::kStabbing]),
                         variants::RedundancyChecks().Create(cfg.variants[Seam::kRedundancy]),
                         variants::GraphUpdaters().Create(cfg.variants[Seam::kGraphUpdate]), ropt);
  roadmap.BuildGraph();
  const Vec3 half = (0.125 * g.aabb.Size()).cwiseMin(Vec3::Constant(0.5));
  const Obb box = Obb::FromYaw(g.centroid, 25.0 * M_PI / 180.0, half);
  viz::Scene before, after;
  before.polytopes.push_back({best->id, -1, viz::PolytopeState::kComplete, g});
  before.obstacles.push_back(box);
  roadmap.Place(roadmap.AddObstacle(), box);
  const Hierarchy& h = roadmap.hierarchy();
  std::vector<NodeId> leaves;
  h.LeavesUnder(0, leaves);
  for (NodeId id : leaves)
    after.polytopes.push_back({id, best->id, viz::PolytopeState::kPiece, h[id].piece.geometry});
  after.obstacles.push_back(box);
  if (after.polytopes.empty() || (leaves.size() == 1 && leaves[0] == 0))
    throw Error("the obstacle left no piece of polytope " + std::to_string(best->id) +
                " (it is smaller than the robot-inflated box)");
  return {before, after};
}

int Render(const RenderArgs& a) {
  auto say = [&a](const std::string& line) {
    if (!a.quiet) std::cerr << "[dfsr] " << line << std::endl;
  };
  const bool html = std::filesystem::path(a.out).extension() == ".html";
  const bool all = a.figure == "all" && !html;
  if (!html && !all && std::filesystem::path(a.out).extension() != ".png")
    throw Error("--out " + a.out + ": one figure is a .png, the viewer an .html");
  const auto [width, height] = ParseSize(a.size);
  const RenderInput in = ReadRenderInput(a, say);
  if (!in.grid && a.figure == "map") throw Error("the map figure needs the map: " + in.note);
  if (!in.grid && html && a.voxels) throw Error("--voxels needs the map: " + in.note);
  viz::Scene scene = viz::SceneOf(in.file);
  std::ostringstream done;
  if (html) {
    if (a.voxels) viz::AddMapVoxels(scene, *in.grid);
    viz::HtmlViewerOptions vo;
    vo.title = "dfsr: " + in.source;
    viz::WriteHtmlViewer(a.out, std::vector<viz::Scene>{scene}, vo);
    done << "wrote " << a.out << " (" << std::filesystem::file_size(a.out) << " bytes)\n";
    std::cout << done.str();
    return 0;
  }
  if (in.grid) viz::AddMapVoxels(scene, *in.grid);
  viz::FigureOptions fo;
  fo.width = width;
  fo.height = height;
  fo.view = {a.azimuth, a.elevation, !a.ortho, 35.0};
  fo.slice_z = a.slice_z;
  std::vector<std::string> figures = all ? viz::FigureNames() : std::vector<std::string>{a.figure};
  if (all) std::filesystem::create_directories(a.out);
  for (const std::string& f : figures) {
    if (f == "map" && !in.grid) {
      done << "skipped the map figure: " << in.note << "\n";
      continue;
    }
    viz::Image image;
    if (f == "map") image = viz::RenderMap(scene, fo);
    if (f == "slice") image = viz::RenderSlice(scene, fo);
    if (f == "roadmap") image = viz::RenderRoadmap(scene, fo);
    if (f == "graph") image = viz::RenderGraph(scene, fo);
    if (f == "decomposition") {
      const auto [before, after] = OneDecomposition(in.file, a.map.overrides);
      image = viz::RenderDecomposition(before, after, fo);
    }
    const std::string path = all ? (std::filesystem::path(a.out) / (f + ".png")).string() : a.out;
    viz::WritePng(path, image);
    done << "wrote " << path << " (" << f << ", " << image.width << " x " << image.height << ", "
         << std::filesystem::file_size(path) << " bytes)\n";
  }
  std::size_t leaves = 0;
  for (const datasets::RoadmapFileNode& n : in.file.nodes) leaves += n.leaf ? 1 : 0;
  std::cout << "roadmap: " << leaves << " polytopes, " << in.file.edges.size()
            << " edges; slice at z = " << viz::SliceHeight(scene, fo) << " m; "
            << scene.voxels.size() << " map voxels shown\n"
            << done.str();
  return 0;
}

}  // namespace

Command AddRenderCommand(CLI::App& dfsr) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd =
      dfsr.add_subcommand("render", "figures of a map's static roadmap (PNG) or the HTML viewer");
  AddStaticRoadmapOptions(*cmd, a->map);
  CLI::Option* file =
      cmd->add_option("--roadmap", a->roadmap,
                      "draw this roadmap file (dfsr roadmap --out) instead of building one; "
                      "--map (with its options) adds its map, else the file's own map source is "
                      "used if it reads back to the same grid")
          ->type_name("ROADMAP")
          ->check(CLI::ExistingFile);
  // A file is drawn as it is: the options that build a roadmap do not apply to it (--radius,
  // a map option, must match the file's).
  for (const CLI::Option* o : cmd->get_options()) {
    const std::string& name = o->get_name();
    if (name == "--scenario" || name == "--seed" || name == "--coverage" || name == "--threads" ||
        name == "--seed-generator" || name == "--stabbing" || name == "--graph-update" ||
        name == "--door")
      file->excludes(cmd->get_option(name));
  }
  std::vector<std::string> names = viz::FigureNames();
  names.push_back("all");
  cmd->add_option("--figure", a->figure,
                  "map | slice (top-down section) | roadmap (3-D) | graph | decomposition "
                  "(before/after) | all")
      ->type_name("NAME")
      ->check(OneOf("figure", names))
      ->capture_default_str();
  cmd->add_option("--out", a->out,
                  "FILE.png (one figure), DIR (--figure all: DIR/NAME.png), or FILE.html (the "
                  "viewer)")
      ->type_name("PATH")
      ->required();
  cmd->add_option("--size", a->size, "picture size in pixels, WIDTHxHEIGHT")
      ->type_name("WxH")
      ->capture_default_str();
  cmd->add_option("--azimuth", a->azimuth, "3-D views: camera azimuth about z (degrees)")
      ->check(NumberIn(-360.0, 360.0, false))
      ->capture_default_str();
  cmd->add_option("--elevation", a->elevation, "3-D views: camera elevation (degrees; 90 = top)")
      ->check(NumberIn(-90.0, 90.0, false))
      ->capture_default_str();
  cmd->add_flag("--ortho", a->ortho, "3-D views: orthographic instead of perspective");
  cmd->add_option("--slice-z", a->slice_z,
                  "slice height (m); the 3-D roadmap is cut away above it; default: the middle "
                  "of the polytopes")
      ->check(NumberIn(-1e6, 1e6, false));
  cmd->add_flag("--voxels", a->voxels, "the viewer: include the map's occupied voxels");
  cmd->add_flag("--quiet", a->quiet, "no progress lines");
  cmd->footer(
      "Give --map or --scenario (the roadmap is built as `dfsr roadmap` builds it), or "
      "--roadmap FILE. Colours: "
      "complete polytopes blue, decomposed amber, pieces green, obstacles red, graph black, map "
      "grey (the map figure: by height).");
  return {cmd, [a] {
            if (a->roadmap.empty()) RequireMapOrScenario(a->map);
            return Render(*a);
          }};
}

}  // namespace dfsr::apps
