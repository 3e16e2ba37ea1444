// `dfsr render`: figures of a map's static roadmap (PNG, drawn by dfsr/viz's software
// rasteriser) and the HTML viewer.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "commands.hpp"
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

/// The scene before one obstacle meets the largest polytope and after: that polytope, and its
/// pieces, each with the obstacle (a box at the polytope's centroid, a quarter of its size and
/// at most 1 m on a side, turned 25 degrees about z).
std::pair<viz::Scene, viz::Scene> OneDecomposition(DynamicRoadmap& roadmap) {
  const Hierarchy& h = roadmap.hierarchy();
  NodeId best = kNoNode;
  for (std::size_t i = 0; i < h.root_count(); ++i) {
    const auto id = static_cast<NodeId>(i);
    if (best == kNoNode || h[id].piece.geometry.volume > h[best].piece.geometry.volume) best = id;
  }
  if (best == kNoNode) throw Error("the roadmap has no polytope to decompose");
  const PolytopeGeometry& g = h[best].piece.geometry;
  const Vec3 half = (0.125 * g.aabb.Size()).cwiseMin(Vec3::Constant(0.5));
  const Obb box = Obb::FromYaw(g.centroid, 25.0 * M_PI / 180.0, half);
  viz::Scene before, after;
  before.polytopes.push_back({best, kNoNode, viz::PolytopeState::kComplete, g});
  before.obstacles.push_back(box);
  const int obstacle = roadmap.AddObstacle();
  roadmap.Place(obstacle, box);
  std::vector<NodeId> leaves;
  h.LeavesUnder(best, leaves);
  for (NodeId id : leaves)
    after.polytopes.push_back({id, h[id].parent, viz::PolytopeState::kPiece, h[id].piece.geometry});
  after.obstacles.push_back(box);
  if (after.polytopes.empty() || (leaves.size() == 1 && leaves[0] == best))
    throw Error("the obstacle left no piece of polytope " + std::to_string(best) +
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
  StaticRoadmap r = BuildStaticRoadmap(a.map, say);
  viz::Scene scene = viz::SceneOf(*r.roadmap);
  std::ostringstream done;
  if (html) {
    if (a.voxels) viz::AddMapVoxels(scene, r.input.grid);
    viz::HtmlViewerOptions vo;
    vo.title = "dfsr: " + r.input.source;
    viz::WriteHtmlViewer(a.out, std::vector<viz::Scene>{scene}, vo);
    done << "wrote " << a.out << " (" << std::filesystem::file_size(a.out) << " bytes)\n";
    std::cout << done.str();
    return 0;
  }
  viz::AddMapVoxels(scene, r.input.grid);
  viz::FigureOptions fo;
  fo.width = width;
  fo.height = height;
  fo.view = {a.azimuth, a.elevation, !a.ortho, 35.0};
  fo.slice_z = a.slice_z;
  std::vector<std::string> figures = all ? viz::FigureNames() : std::vector<std::string>{a.figure};
  if (all) std::filesystem::create_directories(a.out);
  for (const std::string& f : figures) {
    viz::Image image;
    if (f == "map") image = viz::RenderMap(scene, fo);
    if (f == "slice") image = viz::RenderSlice(scene, fo);
    if (f == "roadmap") image = viz::RenderRoadmap(scene, fo);
    if (f == "graph") image = viz::RenderGraph(scene, fo);
    if (f == "decomposition") {
      const auto [before, after] = OneDecomposition(*r.roadmap);
      image = viz::RenderDecomposition(before, after, fo);
    }
    const std::string path = all ? (std::filesystem::path(a.out) / (f + ".png")).string() : a.out;
    viz::WritePng(path, image);
    done << "wrote " << path << " (" << f << ", " << image.width << " x " << image.height << ", "
         << std::filesystem::file_size(path) << " bytes)\n";
  }
  std::cout << "roadmap: " << r.polytopes << " polytopes, " << r.roadmap->graph().edge_count()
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
      "Give --map or --scenario; the roadmap is built as `dfsr roadmap` builds it. Colours: "
      "complete polytopes blue, decomposed amber, pieces green, obstacles red, graph black, map "
      "grey (the map figure: by height).");
  return {cmd, [a] {
            RequireMapOrScenario(a->map);
            return Render(*a);
          }};
}

}  // namespace dfsr::apps
