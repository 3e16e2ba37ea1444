// `dfsr roadmap --out X.ply|X.obj`, `dfsr render` and `dfsr run --export-vtk/--export-html` as a
// user runs them, on the real geb079.bt scan and office1.pcd, and on a built-in scenario.
#include <gtest/gtest.h>
#include <open3d/io/ImageIO.h>
#include <open3d/io/TriangleMeshIO.h>

#include <filesystem>
#include <regex>
#include <string>

#include "dfsr/datasets/voxel_file.hpp"
#include "support/real_maps.hpp"
#include "support/roadmap_fixture.hpp"
#include "support/run_dfsr.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr {
namespace {

namespace fs = std::filesystem;

using testing::kGeb079;
using testing::kOffice1;

using Output = testing::DfsrOutput;
using testing::Contains;

class RenderCommand : public testing::ScratchDir {
 protected:
  Output Dfsr(const std::string& args) const { return testing::RunDfsr(args, dir_ / "run"); }
};

/// Pixels that are not the white background.
std::size_t Drawn(const open3d::geometry::Image& image) {
  std::size_t n = 0;
  for (int y = 0; y < image.height_; ++y)
    for (int x = 0; x < image.width_; ++x) {
      const std::uint8_t* p = image.PointerAt<std::uint8_t>(x, y, 0);
      n += (p[0] != 255 || p[1] != 255 || p[2] != 255) ? 1 : 0;
    }
  return n;
}

TEST_F(RenderCommand, RealScanToPlyAndObjMeshes) {
  DFSR_SKIP_WITHOUT(kGeb079);
  for (const char* name : {"geb.ply", "geb.obj"}) {
    const Output o = Dfsr("roadmap --map " + kGeb079 + " --res 0.1 --coverage 0.2 --threads 2 " +
                          "--quiet --out " + Path(name));
    ASSERT_EQ(o.code, 0) << o.out << o.err;
    EXPECT_TRUE(Contains(o.out, "(mesh, ")) << o.out;
    open3d::geometry::TriangleMesh mesh;
    ASSERT_TRUE(open3d::io::ReadTriangleMesh(Path(name), mesh));
    EXPECT_GT(mesh.triangles_.size(), 100U);
    // geb079's corridor at 0.1 m: 39 x 15 x 3.2 m.
    const Eigen::Vector3d size = mesh.GetMaxBound() - mesh.GetMinBound();
    EXPECT_LT(size.x(), 39.1);
    EXPECT_GT(size.x(), 5.0);
  }
  EXPECT_TRUE(fs::exists(Path("geb.mtl")));
}

TEST_F(RenderCommand, EveryFigureOfTheRealScan) {
  DFSR_SKIP_WITHOUT(kGeb079);
  const Output o = Dfsr("render --map " + kGeb079 + " --res 0.1 --coverage 0.3 --threads 2 " +
                        "--quiet --size 480x320 --out " + Path("fig"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  for (const char* f : {"map", "slice", "roadmap", "graph", "decomposition"}) {
    open3d::geometry::Image image;
    ASSERT_TRUE(open3d::io::ReadImage(Path(std::string("fig/") + f + ".png"), image)) << f;
    EXPECT_EQ(image.width_, 480) << f;
    EXPECT_EQ(image.height_, 320) << f;
    EXPECT_GT(Drawn(image), 480U * 320U / 100) << f;  // Not a blank picture.
  }
}

TEST_F(RenderCommand, Office1ScanSlice) {
  DFSR_SKIP_WITHOUT(kOffice1);
  const Output o = Dfsr("render --map " + kOffice1.string() + " " + testing::kOffice1Flags +
                        " --res 0.1 --coverage 0.5 "
                        "--threads 2 --quiet --figure slice --size 300x300 --out " +
                        Path("office.png"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  open3d::geometry::Image image;
  ASSERT_TRUE(open3d::io::ReadImage(Path("office.png"), image));
  std::size_t blue = 0;  // The complete polytopes' colour, unshaded in a slice.
  for (int y = 0; y < image.height_; ++y)
    for (int x = 0; x < image.width_; ++x) {
      const std::uint8_t* p = image.PointerAt<std::uint8_t>(x, y, 0);
      blue += (p[0] == 66 && p[1] == 133 && p[2] == 244) ? 1 : 0;
    }
  EXPECT_GT(blue, 300U * 300U / 50) << o.out;
}

TEST_F(RenderCommand, RunExportsAVtkSeriesAndAViewer) {
  const Output o = Dfsr(
      "run --scenario cluster --scale 0.5 --ticks 6 --export-every 2 --quiet "
      "--out " +
      Path("out") + " --export-vtk " + Path("vtk") + " --export-html " + Path("html"));
  if (o.code != 0 && Contains(o.err, "three.js")) GTEST_SKIP() << o.err;
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  const std::string pvd = testing::ReadFile(Path("vtk/cluster-default.pvd"));
  const std::regex dataset("<DataSet ");
  const auto frames =
      std::distance(std::sregex_iterator(pvd.begin(), pvd.end(), dataset), std::sregex_iterator());
  EXPECT_EQ(frames, 3);  // Ticks 0, 2 and 4.
  const std::string vtp = testing::ReadFile(Path("vtk/cluster-default_000002.vtp"));
  EXPECT_TRUE(Contains(vtp, "<VTKFile type=\"PolyData\"")) << vtp.substr(0, 300);
  // The obstacles show as state-3 cells, and the run's pieces as state 2.
  EXPECT_TRUE(std::regex_search(vtp, std::regex("Name=\"state\"[^<]* 3 ")));
  EXPECT_TRUE(fs::exists(Path("html/cluster-default.html")));
  const std::string html = testing::ReadFile(Path("html/cluster-default.html"));
  EXPECT_TRUE(Contains(html, "\"frames\":[{"));
  // The map's occupied voxels, the viewer's "map" layer (centres, then their size).
  EXPECT_TRUE(std::regex_search(html, std::regex("\"voxels\":\\{\"c\":\\[-?[0-9]")))
      << "no map voxels in the run viewer";
}

// `dfsr render --roadmap FILE` draws a roadmap file without rebuilding it: the same pictures as
// rendering while building it, the map found from the file's source (or --map, checked against
// the file's checksum), the build's options refused.
TEST_F(RenderCommand, FromARoadmapFile) {
  datasets::WriteVoxelFile(Path("blocks.voxels"), testing::RandomBlockMap(3));
  const std::string map = "--map " + Path("blocks.voxels");
  Output o = Dfsr("roadmap " + map + " --coverage 0.5 --quiet --out " + Path("r.dfsrmap"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  o = Dfsr("render " + map + " --coverage 0.5 --size 320x240 --quiet --out " + Path("built"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  o = Dfsr("render --roadmap " + Path("r.dfsrmap") + " --size 320x240 --quiet --out " +
           Path("file"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_FALSE(Contains(o.out, "skipped")) << o.out;
  for (const char* f : {"map", "slice", "roadmap", "graph", "decomposition"}) {
    const std::string built = testing::ReadFile(Path(std::string("built/") + f + ".png"));
    const std::string file = testing::ReadFile(Path(std::string("file/") + f + ".png"));
    EXPECT_GT(file.size(), 500U) << f;
    EXPECT_TRUE(built == file) << f << ": the file's picture differs from the built roadmap's";
  }
  // --map with other options than the file's is refused, naming both checksums' owner.
  o = Dfsr("render --roadmap " + Path("r.dfsrmap") + " " + map +
           " --crop 0,0,0,4,8,3 --quiet --out " + Path("x.png"));
  EXPECT_NE(o.code, 0);
  EXPECT_TRUE(Contains(o.err, "is not the one " + Path("r.dfsrmap") + " was built on")) << o.err;
  // Without its map: the figures that need none, the map figure skipped (or refused alone).
  fs::rename(Path("blocks.voxels"), Path("moved.voxels"));
  o = Dfsr("render --roadmap " + Path("r.dfsrmap") + " --size 320x240 --quiet --out " +
           Path("bare"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_TRUE(Contains(o.out, "skipped the map figure")) << o.out;
  EXPECT_FALSE(fs::exists(Path("bare/map.png")));
  EXPECT_TRUE(fs::exists(Path("bare/slice.png")));
  o = Dfsr("render --roadmap " + Path("r.dfsrmap") + " --figure map --quiet --out " +
           Path("m.png"));
  EXPECT_NE(o.code, 0);
  EXPECT_TRUE(Contains(o.err, "the map figure needs the map")) << o.err;
  o = Dfsr("render --roadmap " + Path("r.dfsrmap") + " --map " + Path("moved.voxels") +
           " --voxels --quiet --out " + Path("v.html"));
  if (!Contains(o.err, "three.js")) {
    ASSERT_EQ(o.code, 0) << o.out << o.err;
    EXPECT_TRUE(std::regex_search(testing::ReadFile(Path("v.html")),
                                  std::regex("\"voxels\":\\{\"c\":\\[-?[0-9]")));
  }
  o = Dfsr("render --roadmap " + Path("r.dfsrmap") + " --coverage 0.3 --out " + Path("x.png"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "--coverage excludes --roadmap")) << o.err;
  o = Dfsr("render --roadmap " + Path("absent.dfsrmap") + " --out " + Path("x.png"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "absent.dfsrmap")) << o.err;
}

TEST_F(RenderCommand, RefusesWhatItCannotWrite) {
  Output o = Dfsr("render --scenario cluster --figure slice --quiet --out " + Path("x.jpg"));
  EXPECT_NE(o.code, 0);
  EXPECT_TRUE(Contains(o.err, "one figure is a .png")) << o.err;
  o = Dfsr("render --scenario cluster --quiet --size 10x10 --out " + Path("d"));
  EXPECT_NE(o.code, 0);
  EXPECT_TRUE(Contains(o.err, "--size 10x10")) << o.err;
  o = Dfsr("roadmap --scenario cluster --quiet --out " + Path("x.stl"));
  EXPECT_NE(o.code, 0);
  EXPECT_TRUE(Contains(o.err, ".ply / .obj")) << o.err;
}

}  // namespace
}  // namespace dfsr
