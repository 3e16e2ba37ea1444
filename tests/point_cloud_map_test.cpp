// Point clouds and meshes to grids: encodings, layouts, meshes by their triangles, the local
// frame of georeferenced maps, preparation options and bad input.
#include "dfsr/datasets/point_cloud_map.hpp"

#include <gtest/gtest.h>
#include <open3d/geometry/BoundingVolume.h>  // before the geometries that use it (0.16)
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/io/TriangleMeshIO.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "dfsr/datasets/triangle_box_overlap.hpp"
#include "dfsr/geometry/rng.hpp"
#include "support/expect_error.hpp"
#include "support/scratch_dir.hpp"
#include "support/text.hpp"

namespace dfsr::datasets {
namespace {

using dfsr::testing::ThrowsErrorWith;

/// A room-like cloud: points on a floor, two walls and a box, at float-exact coordinates
/// (PCD stores float) away from voxel faces of the 0.1 m lattice.
std::vector<Vec3> RoomCloud() {
  std::vector<Vec3> pts;
  const auto f = [](double v) { return static_cast<double>(static_cast<float>(v)); };
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 30; ++j) {
      const double x = 0.025 + 0.05 * i;
      const double y = 0.025 + 0.05 * j;
      pts.emplace_back(f(x), f(y), f(0.03));                            // floor
      pts.emplace_back(f(x), f(0.03), f(0.02 + 0.05 * j));              // wall y = 0
      if (i < 30) pts.emplace_back(f(0.03), f(y), f(0.02 + 0.05 * i));  // wall x = 0
    }
  }
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) pts.emplace_back(f(1.02 + 0.05 * i), f(1.02 + 0.05 * j), f(0.53));
  }
  return pts;
}

PointCloudMapOptions FreeOptions() {
  PointCloudMapOptions o;
  o.unobserved = Unobserved::kFree;
  return o;
}

/// Voxel states and geometry equal (the checksum covers dims, origin, resolution, cells).
void ExpectSameGrid(const OccupancyGrid& a, const OccupancyGrid& b) {
  ASSERT_EQ(a.dims(), b.dims());
  EXPECT_EQ(a.raw(), b.raw());
  EXPECT_EQ(a.Checksum(), b.Checksum());
}

/// A scratch folder (testing::ScratchDir) that also writes clouds with Open3D.
class PointCloudFiles : public testing::ScratchDir {
 protected:
  /// `points` written by Open3D to `name` in the given PCD encoding (or PLY by extension).
  std::string WriteCloud(const std::string& name, const std::vector<Vec3>& points, bool ascii,
                         bool compressed) const {
    open3d::geometry::PointCloud cloud;
    cloud.points_.assign(points.begin(), points.end());
    using Option = open3d::io::WritePointCloudOption;
    const Option option(
        ascii ? Option::IsAscii::Ascii : Option::IsAscii::Binary,
        compressed ? Option::Compressed::Compressed : Option::Compressed::Uncompressed);
    const std::string p = Path(name);
    EXPECT_TRUE(open3d::io::WritePointCloud(p, cloud, option)) << p;
    return p;
  }
};

TEST(TriangleBoxOverlap, AgreesWithDenseSamplingOfTheTriangle) {
  // Sampling finds a point of the triangle in the box => overlap; overlap => a sample lies
  // within the sample spacing of the box.
  Rng rng(12);
  int overlaps = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const auto random_point = [&] {
      return Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    };
    const Vec3 a = random_point();
    const Vec3 b = trial % 10 == 0 ? a : random_point();  // some degenerate triangles
    const Vec3 c = random_point();
    const Vec3 centre = random_point() * 0.5;
    const Aabb box = Aabb::Centered(
        centre, Vec3(rng.Uniform(0.05, 0.4), rng.Uniform(0.05, 0.4), rng.Uniform(0.05, 0.4)));
    const int n = 150;
    const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const Aabb grown{box.lo.array() - 2.0 * edge / n, box.hi.array() + 2.0 * edge / n};
    bool inside = false;
    bool near = false;
    for (int i = 0; i <= n && !inside; ++i) {
      for (int j = 0; i + j <= n && !inside; ++j) {
        const Vec3 p =
            a + (b - a) * (static_cast<double>(i) / n) + (c - a) * (static_cast<double>(j) / n);
        inside = box.Contains(p);
        near = near || grown.Contains(p);
      }
    }
    const bool sat = TriangleOverlapsBox(a, b, c, box);
    overlaps += sat ? 1 : 0;
    EXPECT_TRUE(!inside || sat) << "trial " << trial << ": a sample lies in the box";
    EXPECT_TRUE(!sat || near) << "trial " << trial << ": no sample near the box";
  }
  EXPECT_GT(overlaps, 200);  // both outcomes are exercised
  EXPECT_LT(overlaps, 1300);
}

TEST(TriangleBoxOverlap, TouchingCountsAndAPlaneBesideTheBoxDoesNot) {
  const Aabb unit{Vec3::Zero(), Vec3::Ones()};
  EXPECT_TRUE(TriangleOverlapsBox(Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(1, 1, 0), unit));
  EXPECT_FALSE(TriangleOverlapsBox(Vec3(1.01, 0, 0), Vec3(2, 0, 0), Vec3(1.01, 1, 0), unit));
  // Its AABB overlaps the box, its plane passes beside the corner: only the normal separates.
  EXPECT_FALSE(TriangleOverlapsBox(Vec3(3, 0, 0), Vec3(0, 3, 0), Vec3(0, 0, 3.3), unit));
  EXPECT_TRUE(TriangleOverlapsBox(Vec3(2.9, 0, 0), Vec3(0, 2.9, 0), Vec3(0, 0, 2.9), unit));
}

TEST_F(PointCloudFiles, AsciiBinaryAndCompressedPcdGiveTheSameGrid) {
  const std::vector<Vec3> pts = RoomCloud();
  PointCloudMapInfo memory_info;
  const OccupancyGrid expected = PointCloudToGrid(pts, FreeOptions(), &memory_info);
  EXPECT_GT(memory_info.voxels_occupied, 100U);
  for (const auto& [name, ascii, compressed] :
       {std::tuple{"ascii.pcd", true, false}, std::tuple{"binary.pcd", false, false},
        std::tuple{"compressed.pcd", false, true}}) {
    SCOPED_TRACE(name);
    const std::string path = WriteCloud(name, pts, ascii, compressed);
    if (compressed) {
      EXPECT_TRUE(dfsr::testing::Contains(dfsr::testing::ReadFile(path), "DATA binary_compressed"));
    }
    PointCloudMapInfo info;
    ExpectSameGrid(LoadPointCloudMap(path, FreeOptions(), &info), expected);
    EXPECT_EQ(info.points_read, pts.size());
    EXPECT_EQ(info.voxels_occupied, memory_info.voxels_occupied);
    EXPECT_FALSE(info.is_mesh);
  }
}

TEST_F(PointCloudFiles, PlyPointCloudGivesTheSameGrid) {
  const std::vector<Vec3> pts = RoomCloud();
  const std::string path = WriteCloud("cloud.ply", pts, false, false);
  ExpectSameGrid(LoadPointCloudMap(path, FreeOptions()), PointCloudToGrid(pts, FreeOptions()));
}

TEST_F(PointCloudFiles, ExtraFieldsAndNonFinitePointsRead) {
  // x y z among rgb and intensity, one NaN and one inf point: skipped and counted.
  const std::string path = Write("fields.pcd",
                                 "# .PCD v0.7\nVERSION 0.7\nFIELDS intensity x y z rgb\n"
                                 "SIZE 4 4 4 4 4\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n"
                                 "WIDTH 5\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5\n"
                                 "DATA ascii\n"
                                 "7 0.05 0.05 0.05 255\n7 0.15 0.05 0.05 255\n"
                                 "7 0.45 0.05 0.05 255\n7 nan 0.1 0.1 0\n7 inf 1 1 0\n");
  PointCloudMapOptions o = FreeOptions();
  o.min_occupied_neighbours = 0;
  PointCloudMapInfo info;
  const OccupancyGrid g = LoadPointCloudMap(path, o, &info);
  EXPECT_EQ(info.points_read, 5U);
  EXPECT_EQ(info.non_finite_skipped, 2U);
  EXPECT_EQ(g.dims(), Index3(5, 1, 1));
  EXPECT_EQ(g.at(0, 0, 0), Cell::kOccupied);
  EXPECT_EQ(g.at(1, 0, 0), Cell::kOccupied);
  EXPECT_EQ(g.at(2, 0, 0), Cell::kFree);
  EXPECT_EQ(g.at(4, 0, 0), Cell::kOccupied);
}

TEST_F(PointCloudFiles, BinaryPcdWithXyzAfterOtherFieldsReads) {
  std::string bytes =
      "VERSION 0.7\nFIELDS label x y z\nSIZE 2 4 4 4\nTYPE U F F F\nCOUNT 1 1 1 1\n"
      "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (const Vec3& p : {Vec3(0.05, 0.05, 0.05), Vec3(0.35, 0.05, 0.05)}) {
    const std::uint16_t label = 9;
    bytes.append(reinterpret_cast<const char*>(&label), 2);
    for (int a = 0; a < 3; ++a) {
      const auto v = static_cast<float>(p[a]);
      bytes.append(reinterpret_cast<const char*>(&v), 4);
    }
  }
  PointCloudMapOptions o = FreeOptions();
  o.min_occupied_neighbours = 0;
  const OccupancyGrid g = LoadPointCloudMap(Write("label.pcd", bytes), o);
  ASSERT_EQ(g.dims(), Index3(4, 1, 1));
  EXPECT_EQ(g.at(0, 0, 0), Cell::kOccupied);
  EXPECT_EQ(g.at(1, 0, 0), Cell::kFree);
  EXPECT_EQ(g.at(3, 0, 0), Cell::kOccupied);
}

/// A cube [0.05, 0.95]^3 (faces through voxel centres at 0.1 m) as 12 triangles.
TriangleMesh Cube() {
  TriangleMesh m;
  for (int v = 0; v < 8; ++v) {
    m.vertices.emplace_back(v & 1 ? 0.95 : 0.05, v & 2 ? 0.95 : 0.05, v & 4 ? 0.95 : 0.05);
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

/// The cube's shell: every voxel with an index 0 or 9; the inside 8^3 is unobserved (free).
void ExpectCubeShell(const OccupancyGrid& g) {
  ASSERT_EQ(g.dims(), Index3(10, 10, 10));
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j < 10; ++j) {
      for (int i = 0; i < 10; ++i) {
        const bool shell = i == 0 || j == 0 || k == 0 || i == 9 || j == 9 || k == 9;
        ASSERT_EQ(g.at(i, j, k), shell ? Cell::kOccupied : Cell::kFree)
            << i << " " << j << " " << k;
      }
    }
  }
}

TEST_F(PointCloudFiles, ObjStlAndPlyMeshesVoxeliseByTheirTriangles) {
  const TriangleMesh cube = Cube();
  ExpectCubeShell(MeshToGrid(cube, FreeOptions()));
  open3d::geometry::TriangleMesh mesh;
  mesh.vertices_.assign(cube.vertices.begin(), cube.vertices.end());
  for (const auto& t : cube.triangles) mesh.triangles_.emplace_back(t[0], t[1], t[2]);
  mesh.ComputeTriangleNormals();  // STL stores a normal per facet
  for (const char* name : {"cube.obj", "cube.stl", "cube.ply", "cube.off"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(open3d::io::WriteTriangleMesh(Path(name), mesh));
    PointCloudMapInfo info;
    const OccupancyGrid g = LoadPointCloudMap(Path(name), FreeOptions(), &info);
    EXPECT_TRUE(info.is_mesh);
    EXPECT_EQ(info.triangles_read, 12U);
    EXPECT_EQ(info.voxels_occupied, 1000U - 512U);
    ExpectCubeShell(g);
  }
}

TEST(MeshToGrid, ABigTriangleFillsTheVoxelsBetweenItsVertices) {
  // The triangle x, y >= 0.05, x + y <= 2.17 at z = 0.05: its three vertices occupy three
  // voxels, its area about 220.
  TriangleMesh m;
  m.vertices = {Vec3(0.05, 0.05, 0.05), Vec3(2.12, 0.05, 0.05), Vec3(0.05, 2.12, 0.05)};
  m.triangles = {{0, 1, 2}};
  PointCloudMapInfo info;
  const OccupancyGrid g = MeshToGrid(m, FreeOptions(), &info);
  std::size_t expected = 0;
  for (int j = 0; j < g.dims().y(); ++j) {
    for (int i = 0; i < g.dims().x(); ++i) {
      const Vec3 lo = g.VoxelBox(i, j, 0).lo + info.shift;
      const bool meets = std::max(lo.x(), 0.05) + std::max(lo.y(), 0.05) <= 2.17;
      expected += meets ? 1 : 0;
      EXPECT_EQ(g.at(i, j, 0), meets ? Cell::kOccupied : Cell::kFree) << i << " " << j;
    }
  }
  EXPECT_EQ(info.voxels_occupied, expected);
  EXPECT_GT(expected, 200U);
}

TEST(PointCloudToGrid, GeoreferencedCloudGivesTheSameGridShiftedByTheOffset) {
  const Vec3 offset(5e5, 4e6, 100);
  const std::vector<Vec3> pts = RoomCloud();
  std::vector<Vec3> far = pts;
  for (Vec3& p : far) p += offset;
  PointCloudMapInfo near_info;
  PointCloudMapInfo far_info;
  PointCloudMapOptions o = FreeOptions();
  o.padding = 0.3;
  const OccupancyGrid near_grid = PointCloudToGrid(pts, o, &near_info);
  const OccupancyGrid far_grid = PointCloudToGrid(far, o, &far_info);
  ExpectSameGrid(near_grid, far_grid);
  EXPECT_EQ(near_grid.origin(), Vec3::Zero());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(far_info.shift[a] - near_info.shift[a], offset[a], 1e-6);
  EXPECT_TRUE(near_info.shift.isApprox(Vec3(-0.3, -0.3, -0.3), 1e-12)) << near_info.shift;
  // The same for a mesh.
  TriangleMesh cube = Cube();
  const OccupancyGrid cube_near = MeshToGrid(cube, FreeOptions());
  for (Vec3& v : cube.vertices) v += offset;
  ExpectSameGrid(MeshToGrid(cube, FreeOptions()), cube_near);
}

TEST_F(PointCloudFiles, GeoreferencedAsciiPcdKeepsDoublePrecision) {
  const Vec3 offset(5e5, 4e6, 100);
  std::ostringstream data;
  data.precision(12);
  const std::vector<Vec3> pts = RoomCloud();
  for (const Vec3& p : pts) {
    data << p.x() + offset.x() << ' ' << p.y() + offset.y() << ' ' << p.z() + offset.z() << '\n';
  }
  const std::string n = std::to_string(pts.size());
  const std::string path = Write("geo.pcd",
                                 "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\n"
                                 "WIDTH " +
                                     n + "\nHEIGHT 1\nPOINTS " + n + "\nDATA ascii\n" + data.str());
  PointCloudMapInfo info;
  ExpectSameGrid(LoadPointCloudMap(path, FreeOptions(), &info),
                 PointCloudToGrid(pts, FreeOptions()));
  EXPECT_NEAR(info.shift.y(), offset.y(), 1e-6);
}

TEST(PointCloudToGrid, UpAxisCropFilterGroundAndCeiling) {
  // Camera frame: y down, z forward. Up "-y" stands it upright: file (x, y, z) -> (x, z, -y).
  std::vector<Vec3> camera = {Vec3(0.05, -0.95, 2.05), Vec3(0.15, -0.95, 2.05),
                              Vec3(0.05, 0.05, 2.05), Vec3(0.05, 0.05, 9.0)};
  PointCloudMapOptions o = FreeOptions();
  o.up_axis = UpAxis::kMinusY;
  o.crop = Aabb{Vec3(-1, -1, -1), Vec3(1, 5, 1)};  // drops the point 9 m ahead
  o.min_occupied_neighbours = 0;
  PointCloudMapInfo info;
  OccupancyGrid g = PointCloudToGrid(camera, o, &info);
  EXPECT_EQ(info.cropped_out, 1U);
  EXPECT_EQ(g.dims(), Index3(2, 1, 11));       // upright: 1 m tall (z from -0.05 to 0.95)
  EXPECT_EQ(g.at(0, 0, 10), Cell::kOccupied);  // the high point (y = -0.95) is at the top
  EXPECT_EQ(g.at(0, 0, 0), Cell::kOccupied);
  EXPECT_EQ(g.at(1, 0, 0), Cell::kFree);
  EXPECT_NEAR(info.shift.z(), -0.1, 1e-12);
  // The outlier filter drops the lone low point, keeps the pair at the top.
  o.min_occupied_neighbours = 1;
  g = PointCloudToGrid(camera, o, &info);
  EXPECT_EQ(info.outliers_removed, 1U);
  EXPECT_EQ(g.at(0, 0, 0), Cell::kFree);
  EXPECT_EQ(g.at(1, 0, 10), Cell::kOccupied);
  // Ground and ceiling: the lowest and highest layers.
  o.add_ground = true;
  o.add_ceiling = true;
  g = PointCloudToGrid(camera, o, &info);
  EXPECT_EQ(g.at(1, 0, 0), Cell::kOccupied);
  EXPECT_EQ(g.at(1, 0, 10), Cell::kOccupied);
  EXPECT_EQ(g.at(1, 0, 5), Cell::kFree);
  EXPECT_EQ(ParseUpAxis("-y"), UpAxis::kMinusY);
  EXPECT_EQ(ParseUpAxis("x"), UpAxis::kX);
  EXPECT_TRUE(ThrowsErrorWith([] { ParseUpAxis("up"); }, "up axis 'up' is none of z, -z"));
}

TEST(PointCloudToGrid, TransformMovesTheShiftNotTheGrid) {
  const std::vector<Vec3> pts = RoomCloud();
  PointCloudMapOptions o = FreeOptions();
  PointCloudMapInfo plain;
  const OccupancyGrid expected = PointCloudToGrid(pts, o, &plain);
  o.transform(0, 3) = 10.0;  // 10 m along x
  PointCloudMapInfo moved;
  ExpectSameGrid(PointCloudToGrid(pts, o, &moved), expected);
  EXPECT_NEAR(moved.shift.x() - plain.shift.x(), 10.0, 1e-9);
  o.transform(3, 0) = 1.0;  // not affine
  EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(pts, o); }, "last row (0, 0, 0, 1)"));
}

TEST(PointCloudToGrid, UnobservedPolicy) {
  const std::vector<Vec3> pts = RoomCloud();
  PointCloudMapOptions o;  // default: unobserved stays unknown, so a surface scan has no free voxel
  EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(pts, o); }, "no free voxel"));
  o.padding = 0.5;  // padding is unobserved as well
  EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(pts, o); }, "no free voxel"));
  o.unobserved = Unobserved::kOccupied;
  EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(pts, o); }, "no free voxel"));
  o.unobserved = Unobserved::kFree;
  PointCloudMapInfo info;
  PointCloudToGrid(pts, o, &info);
  EXPECT_EQ(info.voxels_unknown, 0U);
  EXPECT_GT(info.voxels_free, info.voxels_occupied);
}

TEST_F(PointCloudFiles, BadInputIsAnErrorNamingTheFileAndTheProblem) {
  const std::vector<Vec3> pts = RoomCloud();
  const PointCloudMapOptions o = FreeOptions();
  const auto fails = [&](const std::string& path,
                         const std::string& problem) -> ::testing::AssertionResult {
    const std::string message = dfsr::testing::ErrorMessage([&] { LoadPointCloudMap(path, o); });
    if (dfsr::testing::Contains(message, "'" + path + "': ") &&
        dfsr::testing::Contains(message, problem)) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "expected '" << problem << "' for " << path << ", got: " << message;
  };
  EXPECT_TRUE(fails(Path("missing.pcd"), "no such file"));
  EXPECT_TRUE(fails(Write("map.las", "x"), "unknown extension '.las'"));
  EXPECT_TRUE(fails(Write("empty.pcd", ""), "the file is empty"));
  EXPECT_TRUE(fails(Write("garbage.pcd", std::string(5000, '\x17')), "no DATA line"));
  EXPECT_TRUE(fails(Write("garbage.ply", "\x01\x02 not a ply\n"), "not a PLY file"));
  EXPECT_TRUE(
      fails(Write("garbage.obj", "\x01\x02\x03 no mesh here\n"), "the mesh has no triangles"));
  EXPECT_TRUE(fails(Write("garbage.stl", std::string(300, '\x05')), "could not read the mesh"));
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100\nHEIGHT 1\n"
      "POINTS 100\nDATA ascii\n";
  EXPECT_TRUE(fails(Write("lying.pcd", header + "0.1 0.1 0.1\n0.2 0.2 0.2\n"),
                    "header says 100 points, the data holds 2"));
  EXPECT_TRUE(fails(Write("zero.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                          "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n"),
                    "the point cloud is empty"));
  EXPECT_TRUE(fails(Write("nan.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                          "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nnan nan nan\n1 inf 2\n"),
                    "all 2 points are non-finite"));
  EXPECT_TRUE(fails(Write("noz.pcd",
                          "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                          "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n"),
                    "FIELDS has no 'z'"));
  // Header numbers whose products overflow a 64-bit integer (undefined behaviour before).
  EXPECT_TRUE(fails(Write("huge.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                          "WIDTH 4611686018427387904\nHEIGHT 4\nDATA binary\n"),
                    "WIDTH x HEIGHT is too large"));
  EXPECT_TRUE(fails(Write("wide.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                          "COUNT 1 1 4611686018427387904\nWIDTH 1\nHEIGHT 1\nDATA binary\n"),
                    "SIZE x COUNT is too large"));
  // Binary and compressed files cut short, and a compressed block whose size words lie.
  for (const auto& [name, compressed] :
       {std::pair{"binary.pcd", false}, std::pair{"comp.pcd", true}}) {
    SCOPED_TRACE(name);
    const std::string whole = dfsr::testing::ReadFile(WriteCloud(name, pts, false, compressed));
    const std::string cut = Write(std::string("cut_") + name, whole.substr(0, whole.size() - 100));
    EXPECT_TRUE(fails(
        cut, compressed ? "binary_compressed data truncated" : "(truncated file or lying header)"));
  }
  std::string whole = dfsr::testing::ReadFile(WriteCloud("comp2.pcd", pts, false, true));
  const std::size_t data = whole.find("DATA binary_compressed\n") + 23;
  const std::uint32_t wrong = 12;
  std::memcpy(whole.data() + data + 4, &wrong, 4);
  EXPECT_TRUE(fails(Write("lying_comp.pcd", whole), "unpacks to 12 bytes"));
  // Corrupt compressed payload with honest sizes: Open3D's decoder refuses it.
  whole = dfsr::testing::ReadFile(WriteCloud("comp3.pcd", pts, false, true));
  for (std::size_t i = data + 8; i < whole.size(); ++i) whole[i] = static_cast<char>(0xff);
  EXPECT_TRUE(fails(Write("corrupt_comp.pcd", whole), "Open3D could not read"));
  // PLY: a binary file cut short, an ascii header promising more vertices than it holds.
  const std::string ply = dfsr::testing::ReadFile(WriteCloud("cloud.ply", pts, false, false));
  EXPECT_TRUE(
      fails(Write("cut.ply", ply.substr(0, ply.size() / 2)), "could not read the point cloud"));
  EXPECT_TRUE(fails(Write("lying.ply",
                          "ply\nformat ascii 1.0\nelement vertex 50\nproperty float x\n"
                          "property float y\nproperty float z\nend_header\n0 0 0\n1 1 1\n"),
                    "could not read the point cloud"));
  // Bad options are named too.
  PointCloudMapOptions bad = o;
  bad.resolution = 0;
  EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(pts, bad); }, "resolution must be"));
  // Found by fuzz/point_cloud_fuzzer.cpp (fuzz/regressions/point_cloud/): a padding whose voxel
  // count is no 64-bit integer was converted anyway (undefined behaviour).
  for (const double padding : {1e300, 1e30}) {
    PointCloudMapOptions far = o;
    far.padding = padding;
    EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(pts, far); }, "padding too large"));
  }
  bad = o;
  bad.max_voxels = 1000;
  EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(pts, bad); }, "more than max_voxels"));
  bad = o;
  bad.crop = Aabb{Vec3(10, 10, 10), Vec3(11, 11, 11)};
  EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(pts, bad); }, "lie outside the crop box"));
  EXPECT_TRUE(ThrowsErrorWith([&] { PointCloudToGrid(std::vector<Vec3>{}, o); }, "is empty"));
}

}  // namespace
}  // namespace dfsr::datasets
