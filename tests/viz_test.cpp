// dfsr/viz: mesh exports read back by Open3D (an independent reader), the VTK series read as
// text, and the figures checked by pixel statistics of the palette's colours (PNGs read back
// by Open3D's decoder).
#include <gtest/gtest.h>
#include <open3d/io/ImageIO.h>
#include <open3d/io/TriangleMeshIO.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "dfsr/geometry/polytope_geometry.hpp"
#include "dfsr/roadmap/cspace.hpp"
#include "dfsr/viz/figures.hpp"
#include "dfsr/viz/mesh_files.hpp"
#include "dfsr/viz/vtk_series.hpp"
#include "support/roadmap_fixture.hpp"
#include "support/scratch_dir.hpp"
#include "support/text.hpp"

namespace dfsr::viz {
namespace {

using testing::ReadFile;

/// A scene of three polytopes, one per state (a box, a tilted slab, a tetrahedron), two graph
/// segments and one obstacle.
Scene ThreeStateScene() {
  Scene s;
  Polytope tilted = Polytope::FromAabb(Aabb{Vec3(3, 0, 0), Vec3(5, 2, 1)});
  tilted.AddRow(Vec3(1, 1, 1), 7.5);
  Polytope tetra;
  tetra.AddRow(Vec3(-1, 0, 0), -6);
  tetra.AddRow(Vec3(0, -1, 0), 0);
  tetra.AddRow(Vec3(0, 0, -1), 0);
  tetra.AddRow(Vec3(1, 1, 1), 7.5);
  const Polytope polys[3] = {Polytope::FromAabb(Aabb{Vec3(0, 0, 0), Vec3(2, 1, 1)}), tilted, tetra};
  const PolytopeState states[3] = {PolytopeState::kComplete, PolytopeState::kDecomposed,
                                   PolytopeState::kPiece};
  for (int i = 0; i < 3; ++i)
    s.polytopes.push_back({i, i == 2 ? 1 : -1, states[i], ComputeGeometry(polys[i])});
  s.graph = {{Vec3(1, 0.5, 0.5), Vec3(2, 0.5, 0.5)}, {Vec3(2, 0.5, 0.5), Vec3(4, 1, 0.5)}};
  s.obstacles.push_back(Obb::FromYaw(Vec3(4, 1, 0.5), 0.3, Vec3(0.2, 0.3, 0.4)));
  return s;
}

std::size_t Triangles(const PolytopeGeometry& g) {
  std::size_t n = 0;
  for (const PolytopeFace& f : g.faces) n += g.Loop(f).size() - 2;
  return n;
}

/// Max over the rows of n·x - d: 0 on the boundary, < 0 inside, > 0 outside.
double Violation(const Polytope& p, const Vec3& x) {
  double m = -1e300;
  for (const Halfspace& h : p.rows()) m = std::max(m, h.n.dot(x) - h.d);
  return m;
}

Eigen::Vector3d Colour01(Rgb c) { return Eigen::Vector3d(c.r, c.g, c.b) / 255.0; }

class VizFiles : public testing::ScratchDir {};

TEST_F(VizFiles, PlyReadsBackWithCountsColoursAndBoundaryVertices) {
  const Scene s = ThreeStateScene();
  WritePly(Path("r.ply"), s);
  open3d::geometry::TriangleMesh mesh;
  ASSERT_TRUE(open3d::io::ReadTriangleMesh(Path("r.ply"), mesh));
  std::size_t vertices = 0, triangles = 0;
  for (const ScenePolytope& p : s.polytopes) {
    vertices += p.geometry.vertices.size();
    triangles += Triangles(p.geometry);
  }
  // Polytopes, the obstacle box (8 vertices, 12 triangles), then the graph's end points.
  EXPECT_EQ(mesh.vertices_.size(), vertices + 8 + 2 * s.graph.size());
  EXPECT_EQ(mesh.triangles_.size(), triangles + 12);
  ASSERT_EQ(mesh.vertex_colors_.size(), mesh.vertices_.size());
  std::size_t at = 0;
  for (const ScenePolytope& p : s.polytopes) {
    for (std::size_t v = 0; v < p.geometry.vertices.size(); ++v, ++at) {
      EXPECT_TRUE(mesh.vertex_colors_[at].isApprox(Colour01(ColourOf(p.state)), 1e-6))
          << StateName(p.state);
    }
  }
  // Every mesh vertex of polytope i lies on its boundary: on some row, outside none.
  const Scene fresh = ThreeStateScene();
  Polytope polys[3] = {Polytope::FromAabb(Aabb{Vec3(0, 0, 0), Vec3(2, 1, 1)}),
                       Polytope::FromAabb(Aabb{Vec3(3, 0, 0), Vec3(5, 2, 1)}), Polytope()};
  polys[1].AddRow(Vec3(1, 1, 1), 7.5);
  polys[2].AddRow(Vec3(-1, 0, 0), -6);
  polys[2].AddRow(Vec3(0, -1, 0), 0);
  polys[2].AddRow(Vec3(0, 0, -1), 0);
  polys[2].AddRow(Vec3(1, 1, 1), 7.5);
  at = 0;
  for (int i = 0; i < 3; ++i)
    for (std::size_t v = 0;
         v < fresh.polytopes[static_cast<std::size_t>(i)].geometry.vertices.size(); ++v, ++at)
      EXPECT_NEAR(Violation(polys[i], mesh.vertices_[at]), 0.0, 1e-9) << "polytope " << i;
  // Each polytope's triangles only use its own vertices.
  std::size_t tri = 0, base = 0;
  for (const ScenePolytope& p : s.polytopes) {
    for (std::size_t t = 0; t < Triangles(p.geometry); ++t, ++tri)
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(mesh.triangles_[tri][k], static_cast<int>(base));
        EXPECT_LT(mesh.triangles_[tri][k], static_cast<int>(base + p.geometry.vertices.size()));
      }
    base += p.geometry.vertices.size();
  }
  // The header declares the graph as edges.
  const std::string text = ReadFile(Path("r.ply"));
  EXPECT_NE(text.find("element edge 2\n"), std::string::npos);
}

TEST_F(VizFiles, ObjReadsBackWithMaterialsPerStateAndGraphLines) {
  const Scene s = ThreeStateScene();
  WriteObj(Path("r.obj"), s);
  ASSERT_TRUE(std::filesystem::exists(Path("r.mtl")));
  open3d::geometry::TriangleMesh mesh;
  ASSERT_TRUE(open3d::io::ReadTriangleMesh(Path("r.obj"), mesh));
  std::size_t triangles = 12;
  for (const ScenePolytope& p : s.polytopes) triangles += Triangles(p.geometry);
  EXPECT_EQ(mesh.triangles_.size(), triangles);
  const std::string obj = ReadFile(Path("r.obj"));
  const std::string mtl = ReadFile(Path("r.mtl"));
  auto count = [](const std::string& text, const std::regex& re) {
    return std::distance(std::sregex_iterator(text.begin(), text.end(), re),
                         std::sregex_iterator());
  };
  EXPECT_EQ(count(obj, std::regex("\nl \\d+ \\d+")), 2);
  EXPECT_EQ(count(obj, std::regex("\nusemtl complete")), 1);
  EXPECT_EQ(count(obj, std::regex("\nusemtl decomposed")), 1);
  EXPECT_EQ(count(obj, std::regex("\nusemtl piece")), 1);
  EXPECT_EQ(count(obj, std::regex("\no polytope_2_piece")), 1);
  EXPECT_NE(mtl.find("newmtl piece\nKd 0.2039 0.6588 0.3255"), std::string::npos) << mtl;
}

TEST_F(VizFiles, VtkSeriesHasAFramePerTickAndStateArrays) {
  Scene s = ThreeStateScene();
  {
    VtkSeriesWriter w(Path("vtk"), "run");
    for (int t = 0; t < 3; ++t) {
      s.time = 0.1 * t;
      w.Add(s);
    }
    EXPECT_EQ(w.frames(), 3U);
  }
  const std::string pvd = ReadFile(Path("vtk/run.pvd"));
  std::smatch m;
  EXPECT_TRUE(
      std::regex_search(pvd, m, std::regex("timestep=\"0.2\\d*\"[^>]*file=\"run_000002.vtp\"")))
      << pvd;
  const std::string vtp = ReadFile(Path("vtk/run_000001.vtp"));
  std::size_t faces = 0, points = 8 + 4;
  for (const ScenePolytope& p : s.polytopes) {
    faces += p.geometry.faces.size();
    points += p.geometry.vertices.size();
  }
  EXPECT_NE(vtp.find("NumberOfPoints=\"" + std::to_string(points) + "\""), std::string::npos);
  EXPECT_NE(vtp.find("NumberOfLines=\"2\""), std::string::npos);
  EXPECT_NE(vtp.find("NumberOfPolys=\"" + std::to_string(faces + 6) + "\""), std::string::npos);
  // The state array: lines (graph) first, then the polytopes' faces, then the obstacle's.
  ASSERT_TRUE(
      std::regex_search(vtp, m, std::regex("Name=\"state\" format=\"ascii\">\\s*([^<]*)<")));
  std::istringstream in(m[1].str());
  std::vector<int> state;
  for (int v; in >> v;) state.push_back(v);
  ASSERT_EQ(state.size(), 2 + faces + 6);
  EXPECT_EQ(state[0], kVtkGraph);
  EXPECT_EQ(state[2], 0);
  EXPECT_EQ(state[2 + faces - 1], 2);
  EXPECT_EQ(state.back(), kVtkObstacle);
}

/// Counts pixels of a PNG read back by Open3D that satisfy `pick`, and checks its size.
struct Picture {
  open3d::geometry::Image image;
  explicit Picture(const std::string& path) {
    EXPECT_TRUE(open3d::io::ReadImage(path, image)) << path;
  }
  Rgb At(int x, int y) const {
    const std::uint8_t* p = image.PointerAt<std::uint8_t>(x, y, 0);
    return {p[0], p[1], p[2]};
  }
  template <class Pick>
  std::size_t Count(Pick pick, int x0 = 0, int x1 = -1) const {
    std::size_t n = 0;
    if (x1 < 0) x1 = image.width_;
    for (int y = 0; y < image.height_; ++y)
      for (int x = x0; x < x1; ++x) n += pick(x, y, At(x, y)) ? 1 : 0;
    return n;
  }
};

/// A shade of `c` (the same hue, scaled): what flat shading makes of a colour.
bool ShadeOf(Rgb p, Rgb c) {
  const Eigen::Vector3d a(p.r, p.g, p.b), b(c.r, c.g, c.b);
  if (a.norm() < 30) return false;
  return a.normalized().dot(b.normalized()) > 0.995;
}

TEST_F(VizFiles, SliceOfAMapWithOneFreeBoxIsBlueExactlyThere) {
  // 4 x 4 x 2 m at 0.1 m, all occupied but the free box [1, 3] x [1, 3] x [0.5, 1.5].
  OccupancyGrid g(Index3(40, 40, 20), Vec3::Zero(), 0.1, Cell::kOccupied);
  g.FillBox(Aabb{Vec3(1, 1, 0.5), Vec3(3, 3, 1.5)}, Cell::kFree);
  PolyhedronizationOptions po;
  po.target_coverage = 0.95;
  po.seed = 2;
  const auto small =
      testing::BuildRoadmap(CspaceMap::Build(g, 0.1), po, "rebuild", "rils", "brute", "none");
  Scene scene = SceneOf(*small.roadmap);
  AddMapVoxels(scene, g);
  ASSERT_GT(scene.polytopes.size(), 0U);
  FigureOptions fo;
  fo.width = fo.height = 400;
  fo.slice_z = 1.0;
  WritePng(Path("slice.png"), RenderSlice(scene, fo));
  const Picture pic(Path("slice.png"));
  ASSERT_EQ(pic.image.width_, 400);
  ASSERT_EQ(pic.image.height_, 400);
  ASSERT_EQ(pic.image.num_of_channels_, 3);
  // The map's 4 x 4 m fill 92 % of the picture: 92 px/m, the map's centre at the picture's.
  auto px = [](double x) { return 200 + 92 * (x - 2); };
  const double lo = px(1.1), hi = px(2.9);  // The c-space's free box, robot radius 0.1 m.
  const std::size_t blue_out = pic.Count([&](int x, int y, Rgb c) {
    const bool inside = x >= lo - 2 && x <= hi + 2 && 400 - y >= lo - 2 && 400 - y <= hi + 2;
    return c == palette::kComplete && !inside;
  });
  const std::size_t blue = pic.Count([](int, int, Rgb c) { return c == palette::kComplete; });
  EXPECT_EQ(blue_out, 0U);
  EXPECT_GT(static_cast<double>(blue), 0.6 * (hi - lo) * (hi - lo));
  const std::size_t grey = pic.Count([](int, int, Rgb c) { return c == palette::kMap; });
  // At least the ring of wall voxels around the free box (the map keeps only voxels that
  // show; those the plane cuts are grey): 4 sides of 2 m, 0.1 m thick.
  EXPECT_GT(static_cast<double>(grey), 0.8 * 4 * (2 * 92) * (0.1 * 92));
}

TEST_F(VizFiles, DecompositionFigureShowsTheHitPolytopeThenItsPiecesAndTheObstacle) {
  Scene before, after;
  const Aabb box{Vec3(0, 0, 0), Vec3(4, 3, 2)};
  before.polytopes.push_back(
      {0, -1, PolytopeState::kComplete, ComputeGeometry(Polytope::FromAabb(box))});
  const Obb obstacle = Obb::FromYaw(Vec3(2, 1.5, 1), 0.4, Vec3(0.4, 0.4, 0.4));
  before.obstacles.push_back(obstacle);
  after.obstacles.push_back(obstacle);
  for (const Aabb& piece :
       {Aabb{Vec3(0, 0, 0), Vec3(1.3, 3, 2)}, Aabb{Vec3(2.7, 0, 0), Vec3(4, 3, 2)}})
    after.polytopes.push_back(
        {1, 0, PolytopeState::kPiece, ComputeGeometry(Polytope::FromAabb(piece))});
  FigureOptions fo;
  fo.width = 800;
  fo.height = 400;
  WritePng(Path("d.png"), RenderDecomposition(before, after, fo));
  const Picture pic(Path("d.png"));
  ASSERT_EQ(pic.image.width_, 800);
  ASSERT_EQ(pic.image.height_, 400);
  auto shade = [](Rgb c) { return [c](int, int, Rgb p) { return ShadeOf(p, c); }; };
  EXPECT_GT(pic.Count(shade(palette::kComplete), 0, 400), 20000U);
  EXPECT_EQ(pic.Count(shade(palette::kPiece), 0, 400), 0U);
  EXPECT_GT(pic.Count(shade(palette::kPiece), 400, 800), 10000U);
  EXPECT_EQ(pic.Count(shade(palette::kComplete), 400, 800), 0U);
  EXPECT_GT(pic.Count(shade(palette::kObstacle), 400, 800), 100U);
}

TEST_F(VizFiles, MapFigureDrawsTheVoxelsAndRefusesAnEmptyMap) {
  OccupancyGrid g(Index3(10, 10, 5), Vec3::Zero(), 0.2);
  g.FillBox(Aabb{Vec3(0.5, 0.5, 0), Vec3(1.5, 1.5, 1)}, Cell::kOccupied);
  Scene scene;
  AddMapVoxels(scene, g);
  EXPECT_GT(scene.voxels.size(), 0U);
  EXPECT_LT(scene.voxels.size(), 6U * 6U * 5U);  // Hidden inner voxels are left out.
  FigureOptions fo;
  fo.width = 300;
  fo.height = 200;
  const Image image = RenderMap(scene, fo);
  std::size_t drawn = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) drawn += image.At(x, y) == palette::kBackground ? 0 : 1;
  EXPECT_GT(drawn, 300U * 200U / 10);
  EXPECT_THROW(RenderMap(Scene{}, fo), Error);
  EXPECT_THROW(Image(0, 10, palette::kBackground), Error);
  EXPECT_THROW(WritePng("/nonexistent/dir/x.png", image), Error);
  EXPECT_THROW(WriteMeshFile(Path("x.stl"), scene), Error);
}

}  // namespace
}  // namespace dfsr::viz
