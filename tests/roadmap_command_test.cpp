// `dfsr roadmap` as a user runs it: Debian's real geb079.bt scan (a low coverage, so it takes
// seconds) and a raw voxel map in, statistics out, and a roadmap file that reads back.
#include <gtest/gtest.h>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "support/real_maps.hpp"
#include "support/run_dfsr.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr {
namespace {

namespace fs = std::filesystem;

using testing::kGeb079;

using Output = testing::DfsrOutput;
using testing::Contains;

class RoadmapCommand : public testing::ScratchDir {
 protected:
  /// Runs `dfsr roadmap ARGS`.
  Output Roadmap(const std::string& args) const {
    return testing::RunDfsr("roadmap " + args, dir_ / "run");
  }
};

TEST_F(RoadmapCommand, RealScanToJsonAndBinary) {
  DFSR_SKIP_WITHOUT(kGeb079);
  for (const char* name : {"geb.json", "geb.dfsrmap"}) {
    const Output o = Roadmap("--map " + kGeb079 + " --res 0.1 --radius 0.2 --coverage 0.2 " +
                             "--threads 2 --quiet --out " + Path(name));
    ASSERT_EQ(o.code, 0) << o.out << o.err;
    EXPECT_TRUE(Contains(o.out, "grid 390 x 150 x 32 at 0.1 m")) << o.out;
    EXPECT_TRUE(Contains(o.out, "voxels: free ")) << o.out;
    EXPECT_TRUE(Contains(o.out, "static safety: passed")) << o.out;
    EXPECT_TRUE(Contains(o.out, "wrote " + Path(name))) << o.out;
    const datasets::RoadmapFile f = datasets::ReadRoadmapFile(Path(name));
    EXPECT_EQ(f.map.source, kGeb079);
    EXPECT_EQ(f.map.resolution, 0.1);
    EXPECT_EQ(f.map.dims, (std::array<int, 3>{390, 150, 32}));
    EXPECT_EQ(f.map.robot_radius, 0.2);
    EXPECT_GT(f.nodes.size(), 5U);
    EXPECT_GT(f.edges.size(), 0U);
    EXPECT_GE(f.statistics.at("coverage"), 0.2);
    EXPECT_EQ(f.statistics.at("static_violations"), 0.0);
    EXPECT_TRUE(Contains(o.out, "roadmap: " + std::to_string(f.nodes.size()) + " polytopes, " +
                                    std::to_string(f.edges.size()) + " edges"))
        << o.out;
  }
  // Both forms hold the same roadmap (the build is deterministic).
  EXPECT_TRUE(datasets::ReadRoadmapFile(Path("geb.json")).nodes ==
              datasets::ReadRoadmapFile(Path("geb.dfsrmap")).nodes);
}

TEST_F(RoadmapCommand, VoxelMapAndScenario) {
  OccupancyGrid g(Index3(30, 20, 10), Vec3(1, 2, 0), 0.1);
  g.FillBox(Aabb{Vec3(2, 2, 0), Vec3(2.5, 3, 1)}, Cell::kOccupied);
  datasets::WriteVoxelFile(Path("room.voxels"), g);
  Output o = Roadmap("--map " + Path("room.voxels") + " --quiet --out " + Path("room.json"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_EQ(datasets::ReadRoadmapFile(Path("room.json")).map.checksum, g.Checksum());
  o = Roadmap("--scenario cluster --coverage 0.3 --quiet --out " + Path("cluster.bin"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_EQ(datasets::ReadRoadmapFile(Path("cluster.bin")).map.source, "scenario:cluster");
}

// A georeferenced point cloud: the roadmap is built in a local frame, and the file records the
// world offset (world = file frame + offset), which the command also prints.
TEST_F(RoadmapCommand, GeoreferencedCloudRecordsItsWorldOffset) {
  std::string body;
  int points = 0;
  for (int i = 0; i < 20; ++i)      // A wall 2 m long, 1 m high, at 0.1 m spacing,
    for (int k = 0; k < 10; ++k) {  // 5e5 m east and 4e6 m north of the origin.
      body += std::to_string(5e5 + 0.05 + 0.1 * i) + " 4000000.05 " +
              std::to_string(100.05 + 0.1 * k) + "\n";
      ++points;
    }
  for (int i = 0; i < 20; ++i) {  // and a second wall 1.5 m away, so there is room between.
    for (int k = 0; k < 10; ++k) {
      body += std::to_string(5e5 + 0.05 + 0.1 * i) + " 4000001.55 " +
              std::to_string(100.05 + 0.1 * k) + "\n";
      ++points;
    }
  }
  const std::string n = std::to_string(points);
  std::ofstream(Path("far.pcd")) << "VERSION .7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\n"
                                    "COUNT 1 1 1\nWIDTH "
                                 << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n
                                 << "\nDATA ascii\n"
                                 << body;
  const Output o =
      Roadmap("--map " + Path("far.pcd") +
              " --unknown-as free --res 0.1 --radius 0.1 --coverage 0.5 --out " + Path("far.json"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_TRUE(Contains(o.out, "local frame: world = grid frame + (")) << o.out;
  const datasets::RoadmapFile f = datasets::ReadRoadmapFile(Path("far.json"));
  // The shift is a whole number of voxels that brings the cloud near the origin.
  EXPECT_NEAR(f.map.world_offset[0], 5e5, 1.0);
  EXPECT_NEAR(f.map.world_offset[1], 4e6, 1.0);
  EXPECT_NEAR(f.map.world_offset[2], 100.0, 1.0);
  for (int a = 0; a < 3; ++a) EXPECT_LT(std::abs(f.map.origin[a]), 10.0) << a;
  EXPECT_GT(f.nodes.size(), 0U);
}

TEST_F(RoadmapCommand, BadInputIsAClearError) {
  Output o = Roadmap("--map /nonexistent/room.bt --out " + Path("x.json"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "/nonexistent/room.bt")) << o.err;
  std::ofstream(Path("scan.abc")) << "1 2 3\n";
  o = Roadmap("--map " + Path("scan.abc") + " --out " + Path("x.json"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "supported: .bt")) << o.err;
  o = Roadmap("--out " + Path("x.json"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "--map or --scenario")) << o.err;
  o = Roadmap("--scenario cluster --out " + Path("x.txt"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, ".dfsrmap")) << o.err;
  o = Roadmap("--scenario cluster --res 0.1 --out " + Path("x.json"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "excludes")) << o.err;
  EXPECT_FALSE(fs::exists(Path("x.json")));
}

// Map preparation on the command line: crop, outlier filter, ground and ceiling, printed and
// recorded in the file's map; bad values are usage errors naming the option and the fault.
TEST_F(RoadmapCommand, PreparationOptionsAndTheirRefusals) {
  OccupancyGrid g(Index3(30, 20, 10), Vec3(1, 2, 0), 0.1);  // 3 x 2 x 1 m at (1, 2, 0)
  g.FillBox(Aabb{Vec3(2, 2, 0), Vec3(2.5, 3, 1)}, Cell::kOccupied);
  g.set(25, 15, 5, Cell::kOccupied);  // a lone voxel
  datasets::WriteVoxelFile(Path("room.voxels"), g);
  const std::string map = "--map " + Path("room.voxels");
  Output o = Roadmap(map + " --crop 1.5,2,0,4,4,1 --outlier-neighbours 1 --ground 0.15 " +
                     "--ceiling 0.85 --quiet --out " + Path("room.json"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_TRUE(Contains(o.out, "crop to (1.5, 2, 0) - (4, 4, 1) m: 1000 voxels cut")) << o.out;
  EXPECT_TRUE(Contains(o.out, "1 voxels dropped")) << o.out;
  EXPECT_TRUE(Contains(o.out, "ground below 0.15 m: 900 voxels")) << o.out;  // 2 layers of 25 x 20,
  EXPECT_TRUE(Contains(o.out, "ceiling above 0.85 m: 900 voxels")) << o.out;  // less the block
  const datasets::RoadmapFile f = datasets::ReadRoadmapFile(Path("room.json"));
  EXPECT_EQ(f.map.dims, (std::array<int, 3>{25, 20, 10}));
  EXPECT_NEAR(f.map.origin[0], 1.5, 1e-12);
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--crop 1,2,0,4,4,nan", "--crop: crop box (1, 2, 0) to (4, 4, nan) is not finite"},
           {"--crop 4,2,0,1,4,1", "is inverted along x"},
           {"--crop 1,2,0,4,4,0", "is empty (no thickness along z)"},
           {"--crop 1,2,3", "expected X0,Y0,Z0,X1,Y1,Z1, six numbers"},
           {"--outlier-neighbours 27", "--outlier-neighbours"},
           {"--ground nan", "--ground"}}) {
    o = Roadmap(map + " " + args + " --quiet --out " + Path("x.json"));
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_TRUE(Contains(o.err, message)) << args << ": " << o.err;
  }
  // Judged against the map: a box beside it, a ground above it, a ground over the ceiling.
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--crop 10,10,10,11,11,11", "holds none of the map"},
           {"--ground 3", "ground height 3 m lies outside the map (z 0 to 1 m"},
           {"--ground 0.6 --ceiling 0.4", "must lie below the ceiling"}}) {
    o = Roadmap(map + " " + args + " --quiet --out " + Path("x.json"));
    EXPECT_NE(o.code, 0) << args;
    EXPECT_NE(o.code, 3) << args;
    EXPECT_TRUE(Contains(o.err, Path("room.voxels")) && Contains(o.err, message))
        << args << ": " << o.err;
  }
  EXPECT_FALSE(fs::exists(Path("x.json")));
  o = Roadmap("--scenario cluster --ground 0.2 --quiet --out " + Path("x.json"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "--ground requires --map")) << o.err;
}

}  // namespace
}  // namespace dfsr
