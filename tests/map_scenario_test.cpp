// The dynamic benchmark's scenario on a map file: obstacles on seeded loops that are free of
// the map's blocked voxels along their whole motion (checked here by sampling the motion
// finely, with none of the picker's code), deterministic from the seed, refused with the
// reason when the map has no room; replayed CSV tracks; the `real` scenario's person on
// another map (the floor where it fits).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <string>

#include "dfsr/datasets/map_scenario.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "support/expect_error.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr::datasets {
namespace {

using testing::ThrowsErrorWith;

/// Blocked voxels (or voxels outside the grid) that the pose's axis-aligned bounds meet.
int BlockedUnder(const OccupancyGrid& g, const Obb& pose) {
  const Aabb b = pose.Bounds();
  const double r = g.resolution();
  int blocked = 0;
  constexpr double kTouch = 1e-7;  // Voxels the box only touches do not count.
  for (double x = std::floor(b.lo.x() / r) * r; x < b.hi.x() - kTouch; x += r)
    for (double y = std::floor(b.lo.y() / r) * r; y < b.hi.y() - kTouch; y += r)
      for (double z = std::floor(b.lo.z() / r) * r; z < b.hi.z() - kTouch; z += r) {
        // The voxel [x, x + r) x ... that holds the bounds' part from (x, y, z) on.
        const Vec3 c = Vec3(std::max(x, b.lo.x()), std::max(y, b.lo.y()), std::max(z, b.lo.z())) +
                       Vec3::Constant(kTouch);
        const Index3 v = ((c - g.origin()) / r).array().floor().cast<int>();
        if (!g.InBounds(v.x(), v.y(), v.z()) || g.IsBlocked(v.x(), v.y(), v.z())) ++blocked;
      }
  return blocked;
}

/// Loop length / speed: one full period of a waypoint obstacle.
double Period(const DynamicObstacle& ob) {
  double loop = 0.0;
  for (std::size_t i = 0; i < ob.waypoints.size(); ++i)
    loop += (ob.waypoints[(i + 1) % ob.waypoints.size()] - ob.waypoints[i]).norm();
  return loop / ob.speed;
}

class MapScenario : public testing::ScratchDir {
 protected:
  /// A 12 x 8 x 3 m room at 0.1 m: floor and walls occupied, four pillars, the rest free.
  std::string Room(const std::string& name = "room.voxels") const {
    OccupancyGrid g(Index3(120, 80, 30), Vec3(0, 0, 0), 0.1);
    g.FillBox(Aabb{Vec3(0, 0, 0), Vec3(12, 8, 0.1)}, Cell::kOccupied);
    for (const double x : {3.0, 6.0, 9.0})
      g.FillBox(Aabb{Vec3(x, 3, 0), Vec3(x + 0.4, 3.4, 3)}, Cell::kOccupied);
    g.FillBox(Aabb{Vec3(5, 6, 0), Vec3(7, 6.3, 3)}, Cell::kUnknown);
    WriteVoxelFile(Path(name), g);
    return Path(name);
  }
};

TEST_F(MapScenario, ObstaclesAreFreeAlongTheirWholeMotion) {
  MapScenarioSpec spec;
  spec.path = Room();
  for (const bool ground : {true, false}) {
    spec.obstacles.on_ground = ground;
    spec.obstacles.count = 3;
    spec.obstacles.size = Vec3(0.6, 0.4, ground ? 1.7 : 0.5);
    const Scenario sc = MakeMapScenario(spec, 5);
    EXPECT_EQ(sc.name, "map:room");
    ASSERT_EQ(sc.obstacles.size(), 3U);
    for (const DynamicObstacle& ob : sc.obstacles) {
      ASSERT_GE(ob.waypoints.size(), 2U) << "a loop, not a still box";
      if (ground) {
        for (const Vec3& w : ob.waypoints) EXPECT_NEAR(w.z(), 0.1 + 0.85, 1e-9) << "on the floor";
      }
      // Every pose over a whole period, every centimetre of motion: nothing blocked under it.
      const double period = Period(ob);
      int blocked = 0;
      for (double t = 0.0; t <= period; t += 0.01 / ob.speed)
        blocked += BlockedUnder(sc.map, ob.PoseAt(t));
      EXPECT_EQ(blocked, 0) << (ground ? "ground" : "flying") << " obstacle, period " << period;
    }
  }
}

TEST_F(MapScenario, DeterministicFromTheSeedAndIdentifiedByTheFileContent) {
  MapScenarioSpec spec;
  spec.path = Room();
  const Scenario a = MakeMapScenario(spec, 1);
  const Scenario b = MakeMapScenario(spec, 1);
  const Scenario c = MakeMapScenario(spec, 2);
  ASSERT_EQ(a.obstacles.size(), 2U);
  EXPECT_EQ(a.obstacles[0].waypoints, b.obstacles[0].waypoints);
  EXPECT_NE(a.obstacles[0].waypoints, c.obstacles[0].waypoints);
  EXPECT_EQ(a.ticks, 300);
  EXPECT_EQ(a.parameters.at("map"), spec.path);
  EXPECT_EQ(a.parameters.at("map_hash"), FileHash(spec.path));
  EXPECT_EQ(a.parameters.at("obstacle_size"), "0.5x0.5x1.8");
  EXPECT_EQ(a.parameters.at("obstacles"), "2");
  // Overriding the count keeps the first obstacles; the speed factor keeps the paths.
  ScenarioOptions o;
  o.obstacles = 1;
  o.obstacle_speed = 2.0;
  const Scenario one = MakeMapScenario(spec, 1, o);
  ASSERT_EQ(one.obstacles.size(), 1U);
  EXPECT_EQ(one.obstacles[0].waypoints, a.obstacles[0].waypoints);
  EXPECT_DOUBLE_EQ(one.obstacles[0].speed, 2.0 * a.obstacles[0].speed);
  // Another file content, another hash.
  const std::string before = FileHash(spec.path);
  std::ofstream(spec.path, std::ios::app) << " ";
  EXPECT_NE(FileHash(spec.path), before);
  EXPECT_EQ(FileHash(spec.path).rfind("fnv1a:", 0), 0U);
}

TEST_F(MapScenario, NoRoomIsRefusedWithTheReason) {
  // 1 m high: a person (1.8 m) fits nowhere.
  OccupancyGrid low(Index3(50, 50, 10), Vec3(0, 0, 0), 0.1);
  WriteVoxelFile(Path("low.voxels"), low);
  MapScenarioSpec spec;
  spec.path = Path("low.voxels");
  EXPECT_TRUE(ThrowsErrorWith([&] { MakeMapScenario(spec, 1); },
                              "dynamic obstacle: no free place for a box of half-extents (0.25, "
                              "0.25, 0.9) m in map " +
                                  spec.path));
  // Cells of 1.2 m with walls between them: the box fits in each, but can move nowhere.
  OccupancyGrid cells(Index3(64, 64, 20), Vec3(0, 0, 0), 0.1);
  for (int w = 0; w <= 4; ++w) {
    cells.FillBox(Aabb{Vec3(1.3 * w, 0, 0), Vec3(1.3 * w + 0.1, 6.4, 2)}, Cell::kOccupied);
    cells.FillBox(Aabb{Vec3(0, 1.3 * w, 0), Vec3(6.4, 1.3 * w + 0.1, 2)}, Cell::kOccupied);
  }
  WriteVoxelFile(Path("cells.voxels"), cells);
  spec.path = Path("cells.voxels");
  spec.obstacles.size = Vec3(0.5, 0.5, 0.5);
  EXPECT_TRUE(ThrowsErrorWith(
      [&] { MakeMapScenario(spec, 1); },
      "no free path for a box of half-extents (0.25, 0.25, 0.25) m in map " + spec.path));
  EXPECT_TRUE(ThrowsErrorWith([&] { MakeMapScenario(spec, 1); }, "the box fits, but no leg of"));
}

TEST_F(MapScenario, BadOptionsAreRefused) {
  MapScenarioSpec spec;
  spec.path = Room();
  ScenarioOptions o;
  o.scale = 0.5;
  EXPECT_TRUE(ThrowsErrorWith([&] { MakeMapScenario(spec, 1, o); }, "scale must be 1"));
  spec.obstacles.size = Vec3(0.5, -1, 1);
  EXPECT_TRUE(ThrowsErrorWith([&] { MakeMapScenario(spec, 1); }, "size must be three finite"));
  spec.obstacles = {};
  spec.obstacles.speed = 0;
  EXPECT_TRUE(ThrowsErrorWith([&] { MakeMapScenario(spec, 1); }, "speed must be finite"));
  spec.obstacles = {};
  spec.path = Path("absent.bt");
  EXPECT_TRUE(ThrowsErrorWith([&] { MakeMapScenario(spec, 1); }, Path("absent.bt")));
}

TEST_F(MapScenario, ReplaysACsvForItsTimeSpan) {
  MapScenarioSpec spec;
  spec.path = Room();
  spec.obstacle_csv = Write("walk.csv",
                            "t,id,x,y,z\n"
                            "0.5,p,1,1,1\n"
                            "2.35,p,4,1,1\n");
  const Scenario sc = MakeMapScenario(spec, 1);
  ASSERT_EQ(sc.obstacles.size(), 1U);
  EXPECT_EQ(sc.ticks, 24) << "ticks 0..23 cover 0 to 2.3 s, the last before 2.35 s";
  EXPECT_EQ(sc.obstacles[0].PlacedAt(1.0)->half, Vec3(0.25, 0.25, 0.9)) << "the default size";
  EXPECT_EQ(sc.parameters.at("obstacle_csv_hash"), FileHash(spec.obstacle_csv));
  ScenarioOptions o;
  o.obstacle_speed = 2;
  EXPECT_TRUE(ThrowsErrorWith([&] { MakeMapScenario(spec, 1, o); }, "obstacle_speed must be 1"));
}

// The `real` scenario's person on a map whose most common floor level is under a low
// mezzanine (1 m of headroom): it stands where it fits, on the raised platform beside it.
TEST_F(MapScenario, RealScenarioPersonStandsWhereItFits) {
  octomap::OcTree tree(0.1);
  for (double x = 0.05; x < 10.0; x += 0.1)
    for (double y = 0.05; y < 4.0; y += 0.1)
      for (double z = 0.05; z < 2.5; z += 0.1) {
        const bool under_mezzanine = x < 6.0;
        const bool occupied = under_mezzanine ? z > 1.0 && z < 1.1 : z < 0.5;
        if (under_mezzanine && z > 1.1) continue;  // above the mezzanine: unknown
        tree.updateNode(x, y, z, occupied);
      }
  ASSERT_TRUE(tree.writeBinary(Path("mezzanine.bt")));
  ScenarioOptions o;
  o.real_map_path = Path("mezzanine.bt");
  const Scenario sc = MakeScenario("real", 1, o);
  ASSERT_EQ(sc.obstacles.size(), 1U);
  const Obb person = sc.obstacles[0].PoseAt(0.0);
  EXPECT_NEAR(person.center.z(), 0.5 + 0.9, 0.051) << "on the platform";
  EXPECT_GT(person.center.x(), 6.0);
  EXPECT_EQ(BlockedUnder(sc.map, person), 0);
  // A map with no room for a person at all names the map.
  octomap::OcTree low(0.1);
  for (double x = 0.05; x < 3.0; x += 0.1)
    for (double y = 0.05; y < 3.0; y += 0.1)
      for (double z = 0.05; z < 1.0; z += 0.1) low.updateNode(x, y, z, false);
  ASSERT_TRUE(low.writeBinary(Path("low.bt")));
  o.real_map_path = Path("low.bt");
  EXPECT_TRUE(ThrowsErrorWith(
      [&] { MakeScenario("real", 1, o); },
      "no free place for a box of half-extents (0.25, 0.25, 0.9) m in map " + Path("low.bt")));
}

}  // namespace
}  // namespace dfsr::datasets
