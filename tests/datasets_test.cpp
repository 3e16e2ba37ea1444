// Scenarios: determinism (pinned checksums = the cross-machine test), map statistics,
// obstacle motion, and errors on bad names, options and map files.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>

#include "dfsr/datasets/cluster_map.hpp"
#include "dfsr/datasets/garage_map.hpp"
#include "dfsr/datasets/octomap_loader.hpp"
#include "dfsr/datasets/perlin_noise.hpp"
#include "dfsr/datasets/random_field_map.hpp"
#include "dfsr/datasets/scenario.hpp"
#include "support/expect_error.hpp"
#include "support/real_maps.hpp"

namespace dfsr::datasets {
namespace {

// Debian's liboctomap-dev location (the library's DFSR_DEFAULT_GEB079); tests that need the
// file skip when it is absent.
using testing::kGeb079;

bool HaveGeb079() { return testing::MissingRealMap(kGeb079).empty(); }

double LargestFreeShare(const OccupancyGrid& g) {
  const FreeComponents fc = ComputeFreeComponents(g);
  std::size_t total = 0;
  std::size_t largest = 0;
  for (const std::size_t s : fc.sizes) {
    total += s;
    largest = std::max(largest, s);
  }
  return total == 0 ? 0.0 : static_cast<double>(largest) / static_cast<double>(total);
}

// Scenarios are built once per test binary: the full-size maps take ~0.2-0.5 s each.
const Scenario& Built(const std::string& name) {
  static std::map<std::string, Scenario> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, MakeScenario(name, 1)).first;
  return it->second;
}

using testing::ErrorMessage;

TEST(Scenario, NamesAndUnknownNameListsThem) {
  EXPECT_EQ(ScenarioNames(), (std::vector<std::string>{"cluster", "sparse", "real", "cluster_paper",
                                                       "sparse_paper"}));
  for (const auto& n : ScenarioNames())
    EXPECT_EQ(ScenarioDescription(n).rfind(n + ": ", 0), 0U) << ScenarioDescription(n);
  EXPECT_THROW(ScenarioDescription("forest"), Error);
  EXPECT_THROW(ScenarioRoadmapOf("forest"), Error);
  const std::string msg = ErrorMessage([] { MakeScenario("forest", 1); });
  EXPECT_NE(msg.find("forest"), std::string::npos) << msg;
  for (const auto& n : ScenarioNames()) EXPECT_NE(msg.find(n), std::string::npos) << msg;
}

TEST(Scenario, BadOptionsThrow) {
  for (const double scale :
       {0.0, -1.0, 4.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    ScenarioOptions o;
    o.scale = scale;
    EXPECT_THROW(MakeScenario("cluster", 1, o), Error) << scale;
  }
  ScenarioOptions o;
  o.ticks = -1;
  EXPECT_THROW(MakeScenario("sparse", 1, o), Error);
  o = {};
  o.obstacles = -2;
  EXPECT_THROW(MakeScenario("sparse", 1, o), Error);
}

// Pinned on the development machine. These are the cross-machine determinism test: the
// generators use dfsr::Rng and integer noise only, so every platform must reproduce them.
TEST(Scenario, PinnedChecksums) {
  EXPECT_EQ(Built("cluster").map.Checksum(), 0xb580c2abdded4dc3ULL);
  EXPECT_EQ(Built("sparse").map.Checksum(), 0x4d7717bba047fe89ULL);
  if (HaveGeb079()) {
    EXPECT_EQ(Built("real").map.Checksum(), 0x0ad13fe1190c7d30ULL);
  }
}

TEST(Scenario, SameSeedSameScenarioOtherSeedOtherCluster) {
  ScenarioOptions small;
  small.scale = 0.3;
  for (const std::string name : {"cluster", "sparse"}) {
    const Scenario a = MakeScenario(name, 7, small);
    const Scenario b = MakeScenario(name, 7, small);
    EXPECT_EQ(a.map.Checksum(), b.map.Checksum()) << name;
    ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
    for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
      EXPECT_EQ(a.obstacles[i].waypoints, b.obstacles[i].waypoints);
      EXPECT_EQ(a.obstacles[i].speed, b.obstacles[i].speed);
    }
    const Scenario c = MakeScenario(name, 8, small);
    EXPECT_NE(a.obstacles[0].waypoints, c.obstacles[0].waypoints) << name;
  }
  EXPECT_NE(MakeScenario("cluster", 7, small).map.Checksum(),
            MakeScenario("cluster", 8, small).map.Checksum());
}

// The paper-scale variants: their own coverage and local box, the paper's map size and
// resolution, and today's scenarios without settings of their own.
TEST(Scenario, PaperScaleVariantsCarryTheirRoadmapSettings) {
  for (const std::string name : {"cluster_paper", "sparse_paper"}) {
    const ScenarioRoadmap r = ScenarioRoadmapOf(name);
    ASSERT_TRUE(r.target_coverage.has_value()) << name;
    EXPECT_GT(*r.target_coverage, 0.9) << name;
    EXPECT_LE(*r.target_coverage, 1.0) << name;
    ASSERT_TRUE(r.box_half.has_value()) << name;
    EXPECT_TRUE((r.box_half->array() > 0.0).all()) << name;
    const Scenario& sc = Built(name);
    EXPECT_EQ(sc.map.dims(), Index3(250, 250, 25)) << name;
    EXPECT_DOUBLE_EQ(sc.map.resolution(), 0.2);
    EXPECT_EQ(sc.obstacles.size(), 4U);  // The paper's four dynamic obstacles.
    EXPECT_EQ(sc.roadmap.target_coverage, r.target_coverage);
  }
  for (const std::string name : {"cluster", "sparse", "real"}) {
    EXPECT_FALSE(ScenarioRoadmapOf(name).target_coverage.has_value()) << name;
    EXPECT_FALSE(ScenarioRoadmapOf(name).box_half.has_value()) << name;
  }
  // The garage variant is today's garage plus what the paper's needs: more is occupied.
  EXPECT_GT(Built("sparse_paper").map.Count(Cell::kOccupied),
            Built("sparse").map.Count(Cell::kOccupied));
}

TEST(RandomFieldMap, ManySmallObstaclesDeterministicAndValidated) {
  RandomFieldMapOptions o;
  o.size = Vec3(10.0, 10.0, 3.0);
  o.pillars = 12;
  o.boxes = 12;
  const OccupancyGrid a = MakeRandomFieldMap(o, 5);
  EXPECT_EQ(a.dims(), Index3(50, 50, 15));
  EXPECT_EQ(a.Checksum(), MakeRandomFieldMap(o, 5).Checksum());
  EXPECT_NE(a.Checksum(), MakeRandomFieldMap(o, 6).Checksum());
  // 12 pillars of at most 1.2 m and 12 boxes of at most 1.6 m: occupied, but far from full.
  const double fill = static_cast<double>(a.Count(Cell::kOccupied)) / static_cast<double>(a.size());
  EXPECT_GT(fill, 0.01);
  EXPECT_LT(fill, 0.25);
  // A pillar spans floor to ceiling: some column is blocked over the whole height.
  RandomFieldMapOptions pillars_only = o;
  pillars_only.boxes = 0;
  const OccupancyGrid p = MakeRandomFieldMap(pillars_only, 5);
  bool full_column = false;
  for (int j = 0; j < 50 && !full_column; ++j)
    for (int i = 0; i < 50 && !full_column; ++i) {
      bool all = true;
      for (int k = 0; k < 15; ++k) all = all && p.at(i, j, k) == Cell::kOccupied;
      full_column = all;
    }
  EXPECT_TRUE(full_column);
  RandomFieldMapOptions none = o;
  none.pillars = none.boxes = 0;
  EXPECT_EQ(MakeRandomFieldMap(none, 5).Count(Cell::kOccupied), 0U);
  RandomFieldMapOptions bad = o;
  bad.pillars = -1;
  EXPECT_THROW(MakeRandomFieldMap(bad, 1), Error);
  bad = o;
  bad.box_side_min = 2.0;
  bad.box_side_max = 1.0;
  EXPECT_THROW(MakeRandomFieldMap(bad, 1), Error);
  bad = o;
  bad.pillar_diameter_min = std::nan("");
  EXPECT_THROW(MakeRandomFieldMap(bad, 1), Error);
}

TEST(GarageMap, BeamsHangUnderTheCeilingAndKeepTheLayout) {
  GarageMapOptions o;
  o.size = Vec3(20.0, 20.0, 5.0);
  const OccupancyGrid flat = MakeGarageMap(o, 3);
  o.beam_depth = 0.6;
  const OccupancyGrid beams = MakeGarageMap(o, 3);
  // Every voxel occupied without beams stays occupied; the new ones are under the ceiling.
  std::size_t added = 0;
  for (std::size_t i = 0; i < flat.size(); ++i) {
    if (flat.at(i) == Cell::kOccupied) {
      EXPECT_EQ(beams.at(i), Cell::kOccupied);
    }
    if (flat.at(i) != beams.at(i)) {
      ++added;
      EXPECT_GE(beams.Unindex(i).z(), 24 - 3) << i;  // 0.6 m = 3 voxels under the slab.
    }
  }
  EXPECT_GT(added, 0U);
  o.beam_depth = 5.0;  // As deep as the garage is high.
  EXPECT_THROW(MakeGarageMap(o, 3), Error);
}

TEST(Scenario, ClusterStatistics) {
  const Scenario& sc = Built("cluster");
  EXPECT_EQ(sc.map.dims(), Index3(250, 250, 25));
  EXPECT_EQ(sc.map.origin(), Vec3::Zero());
  EXPECT_DOUBLE_EQ(sc.map.resolution(), 0.2);
  EXPECT_EQ(sc.map.Count(Cell::kOccupied), static_cast<std::size_t>(0.3 * 250 * 250 * 25));
  EXPECT_GT(LargestFreeShare(sc.map), 0.99);
  EXPECT_GT(LargestFreeShare(DilateForRobot(sc.map, sc.robot_radius)), 0.95);
  EXPECT_EQ(sc.obstacles.size(), 4U);
  EXPECT_EQ(sc.ticks, 300);
  EXPECT_DOUBLE_EQ(sc.tick_hz, 10.0);
}

TEST(Scenario, SparseStatistics) {
  const Scenario& sc = Built("sparse");
  const OccupancyGrid& m = sc.map;
  EXPECT_EQ(m.dims(), Index3(250, 250, 25));
  // Floor and ceiling slabs.
  for (const int k : {0, 24}) {
    for (int j = 0; j < 250; j += 7) {
      for (int i = 0; i < 250; i += 7) EXPECT_TRUE(m.IsBlocked(i, j, k));
    }
  }
  const double occ = static_cast<double>(m.Count(Cell::kOccupied)) / static_cast<double>(m.size());
  EXPECT_GT(occ, 0.10);
  EXPECT_LT(occ, 0.25);
  EXPECT_GT(LargestFreeShare(m), 0.99);
  EXPECT_GT(LargestFreeShare(DilateForRobot(m, sc.robot_radius)), 0.95);
  EXPECT_EQ(sc.obstacles.size(), 4U);
  EXPECT_EQ(sc.ticks, 300);
}

TEST(Scenario, RealMapLoads) {
  if (!HaveGeb079()) GTEST_SKIP() << kGeb079 << " not installed";
  const Scenario& sc = Built("real");
  EXPECT_EQ(sc.map.dims(), Index3(390, 150, 32));
  EXPECT_DOUBLE_EQ(sc.map.resolution(), 0.1);
  EXPECT_GT(sc.map.Count(Cell::kFree), 300000U);
  EXPECT_GT(sc.map.Count(Cell::kUnknown), 0U);
  EXPECT_GT(LargestFreeShare(sc.map), 0.95);
  EXPECT_GT(LargestFreeShare(DilateForRobot(sc.map, sc.robot_radius)), 0.7);
  EXPECT_EQ(sc.obstacles.size(), 1U);
  EXPECT_EQ(sc.ticks, 1000);
}

TEST(Scenario, OptionsScaleTicksObstacles) {
  ScenarioOptions o;
  o.scale = 0.3;
  o.ticks = 12;
  o.obstacles = 2;
  const Scenario sc = MakeScenario("cluster", 3, o);
  EXPECT_EQ(sc.map.dims(), Index3(75, 75, 25));
  EXPECT_EQ(sc.ticks, 12);
  EXPECT_EQ(sc.obstacles.size(), 2U);
  o.obstacles = 0;
  EXPECT_TRUE(MakeScenario("sparse", 3, o).obstacles.empty());
  // Obstacle i depends only on (seed, i): the first ones survive a larger count.
  o.obstacles = 3;
  EXPECT_EQ(MakeScenario("cluster", 3, o).obstacles[1].waypoints, sc.obstacles[1].waypoints);
}

void CheckObstacles(const Scenario& sc) {
  const Aabb bounds = sc.map.bounds();
  const double dt = 1.0 / sc.tick_hz;
  for (const DynamicObstacle& ob : sc.obstacles) {
    EXPECT_GE(ob.speed, 0.5);
    EXPECT_LE(ob.speed, 2.0);
    EXPECT_GE(ob.waypoints.size(), 2U) << sc.name << " " << ob.kind;
    Vec3 prev = ob.PoseAt(0.0).center;
    for (int t = 0; t <= sc.ticks; ++t) {
      const Obb pose = ob.PoseAt(t * dt);
      ASSERT_TRUE(AllFinite(pose.center) && pose.rotation.allFinite());
      EXPECT_TRUE((pose.rotation.transpose() * pose.rotation).isIdentity(1e-12));
      EXPECT_NEAR(pose.rotation.determinant(), 1.0, 1e-12);
      EXPECT_EQ(pose.half, ob.half);
      // The box (any yaw) stays inside the map.
      const Vec3 reach = pose.rotation.cwiseAbs() * pose.half;
      EXPECT_TRUE(bounds.Contains(pose.center - reach, 1e-9) &&
                  bounds.Contains(pose.center + reach, 1e-9))
          << sc.name << " t=" << t * dt;
      // Continuity: one tick moves at most speed * dt.
      EXPECT_LE((pose.center - prev).norm(), ob.speed * dt + 1e-9);
      prev = pose.center;
    }
  }
}

TEST(DynamicObstacle, PosesFiniteInsideAndContinuous) {
  CheckObstacles(Built("cluster"));
  CheckObstacles(Built("sparse"));
  if (HaveGeb079()) {
    CheckObstacles(Built("real"));
  }
}

TEST(DynamicObstacle, PoseAtFollowsTheLoop) {
  DynamicObstacle ob;
  ob.half = Vec3(0.3, 0.2, 0.1);
  ob.speed = 2.0;
  ob.waypoints = {Vec3(0, 0, 1), Vec3(4, 0, 1), Vec3(4, 3, 1)};  // loop length 4 + 3 + 5 = 12
  EXPECT_TRUE(ob.PoseAt(0.0).center.isApprox(Vec3(0, 0, 1)));
  EXPECT_TRUE(ob.PoseAt(1.0).center.isApprox(Vec3(2, 0, 1)));
  const Obb up = ob.PoseAt(2.5);  // 5 m: 1 m up the second leg, heading +y
  EXPECT_TRUE(up.center.isApprox(Vec3(4, 1, 1)));
  EXPECT_TRUE(up.rotation.col(0).isApprox(Vec3(0, 1, 0)));
  EXPECT_TRUE(ob.PoseAt(6.0).center.isApprox(Vec3(0, 0, 1), 1e-12));  // one loop
  EXPECT_TRUE(ob.PoseAt(7.0).center.isApprox(ob.PoseAt(1.0).center));
  EXPECT_THROW(ob.PoseAt(-1.0), Error);
  EXPECT_THROW(ob.PoseAt(NAN), Error);
  ob.waypoints.resize(1);
  EXPECT_TRUE(ob.PoseAt(3.0).center.isApprox(Vec3(0, 0, 1)));  // stationary
}

TEST(PerlinNoise, DeterministicBoundedAndSmooth) {
  const PerlinNoise3 a(5, 33);
  const PerlinNoise3 b(5, 33);
  const PerlinNoise3 c(6, 33);
  bool differs = false;
  for (int i = 0; i < 40; ++i) {
    const std::int64_t v = a.At(i, 2 * i, 3);
    EXPECT_EQ(v, b.At(i, 2 * i, 3));
    differs = differs || v != c.At(i, 2 * i, 3);
    EXPECT_LE(std::abs(static_cast<double>(v)) / a.Scale(), 2.0);
    // Neighbouring voxels differ by a small fraction of the range: blobs, not speckle.
    EXPECT_LE(std::abs(static_cast<double>(a.At(i + 1, 2 * i, 3) - v)) / a.Scale(), 0.2);
  }
  EXPECT_TRUE(differs);
  EXPECT_THROW(PerlinNoise3(1, 1), Error);
  EXPECT_THROW(PerlinNoise3(1, 2000), Error);
}

TEST(ClusterMap, FillIsExact) {
  ClusterMapOptions o;
  o.size = Vec3(6, 5, 2);
  for (const double fill : {0.0, 0.1, 0.333, 1.0}) {
    o.fill = fill;
    const OccupancyGrid g = MakeClusterMap(o, 2);
    EXPECT_EQ(g.Count(Cell::kOccupied), static_cast<std::size_t>(std::llround(fill * g.size())));
  }
  o.fill = 1.5;
  EXPECT_THROW(MakeClusterMap(o, 2), Error);
}

class BadFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("dfsr_datasets_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& bytes) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  static std::string Geb079Bytes() {
    std::ifstream in(kGeb079, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  std::filesystem::path dir_;
};

void ExpectLoadError(const std::string& path, const std::string& problem) {
  const std::string msg = ErrorMessage([&] { LoadOctomap(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(problem), std::string::npos) << msg;
}

TEST_F(BadFiles, MissingGarbageTruncated) {
  ExpectLoadError((dir_ / "missing.bt").string(), "cannot open");
  ExpectLoadError(Write("garbage.bt", "hello, this is not a tree\n\x01\x02"), "not an OctoMap");
  ExpectLoadError(Write("empty.bt", ""), "not an OctoMap");
  ExpectLoadError(Write("header.bt", "# Octomap OcTree binary file\nid OcTree\nsize 10\n"),
                  "no 'data'");
  ExpectLoadError(Write("other.bt",
                        "# Octomap OcTree binary file\nid ColorOcTree\nsize 1\n"
                        "res 0.1\ndata\n\x00\x00"),
                  "not OcTree");
  if (!HaveGeb079()) GTEST_SKIP() << kGeb079 << " not installed";
  const std::string full = Geb079Bytes();
  for (const double frac : {0.001, 0.5, 0.999}) {
    const auto cut = static_cast<std::size_t>(frac * static_cast<double>(full.size()));
    ExpectLoadError(Write("cut.bt", full.substr(0, cut)), "");
  }
  ExpectLoadError(Write("cut_data.bt", full.substr(0, full.size() - 1)), "truncated");
  // Corrupt node bits (every child "has children"): too deep, not a crash.
  std::string corrupt = full;
  const std::size_t data = corrupt.find("data\n") + 5;
  for (std::size_t i = data; i < corrupt.size(); ++i) corrupt[i] = '\xff';
  ExpectLoadError(Write("corrupt.bt", corrupt), "corrupt");
  ScenarioOptions o;
  o.real_map_path = (dir_ / "missing.bt").string();
  EXPECT_THROW(MakeScenario("real", 1, o), Error);
}

TEST(OctomapLoader, NativeResolutionIsExact) {
  if (!HaveGeb079()) GTEST_SKIP() << kGeb079 << " not installed";
  LoadOptions o;
  o.crop = Aabb::FromCorners(Vec3(0, -1.5, 0), Vec3(4, 1.5, 2.4));  // a piece of corridor
  const OccupancyGrid g = LoadOctomap(kGeb079, o);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.08);
  EXPECT_EQ(g.dims(), Index3(50, 38, 30));
  EXPECT_GT(g.Count(Cell::kFree), 10000U);
  o.unknown_as = Cell::kOccupied;
  const OccupancyGrid merged = LoadOctomap(kGeb079, o);
  EXPECT_EQ(merged.Count(Cell::kUnknown), 0U);
  EXPECT_EQ(merged.Count(Cell::kFree), g.Count(Cell::kFree));
  o.resolution = 0.16;  // coarser: conservative, so free can only shrink (per volume)
  const OccupancyGrid coarse = LoadOctomap(kGeb079, o);
  EXPECT_LE(coarse.Count(Cell::kFree) * 8, g.Count(Cell::kFree));
  o.crop = Aabb{};
  EXPECT_THROW(LoadOctomap(kGeb079, o), Error);
  o.crop.reset();
  o.resolution = -1.0;
  EXPECT_THROW(LoadOctomap(kGeb079, o), Error);
}

}  // namespace
}  // namespace dfsr::datasets
