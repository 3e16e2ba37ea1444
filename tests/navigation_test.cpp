// The flight simulation on the reduced cluster map: the blocked-path case (the planner must go
// another way, with no collision), random trials, the exact collision checks, bad input.
#include <gtest/gtest.h>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/navigation_experiments.hpp"
#include "support/expect_error.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr::bench {
namespace {

class NavigationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new datasets::Scenario(testing::ReducedCluster(0.3));
    NavigationConfig cfg;
    cfg.roadmap = NamedConfig("default");
    world_ = new NavigationWorld(*scenario_, cfg);
  }
  static void TearDownTestSuite() {
    delete world_;
    delete scenario_;
  }
  static datasets::Scenario* scenario_;
  static NavigationWorld* world_;
};
datasets::Scenario* NavigationTest::scenario_ = nullptr;
NavigationWorld* NavigationTest::world_ = nullptr;

TEST_F(NavigationTest, BlockedPathIsFlownAroundWithoutCollision) {
  const std::size_t edges = world_->roadmap().graph().edge_count();
  for (std::uint64_t seed : {1ULL}) {
    const Trial t = RunBlockedPath(*world_, seed, 6.0, Vec3(0.6, 0.6, 1.5), true);
    const FlightResult& f = t.flight;
    EXPECT_TRUE(f.reached) << "seed " << seed << ": " << f.failure;
    EXPECT_EQ(f.collisions, 0U) << "seed " << seed;
    EXPECT_GE(f.replans, 1U) << "the blocker must force a replan";
    EXPECT_GE(f.plans.size(), 2U);
    EXPECT_GE(f.flown_m, (t.goal - t.start).norm() - 0.2);
    // Every flight leaves the roadmap as it found it.
    EXPECT_EQ(world_->roadmap().graph().edge_count(), edges);
  }
}

TEST_F(NavigationTest, TheBlockedPathKeepsPicturesOfItsPlans) {
  const Trial t = RunBlockedPath(*world_, 1, 6.0, Vec3(0.6, 0.6, 1.5), true);
  const FlightPictures& p = t.flight.pictures;
  ASSERT_GE(p.snapshots.size(), 3U);  // The first plan and at least one replan's pair.
  EXPECT_EQ(p.snapshots[0].role, "plan");
  EXPECT_EQ(p.snapshots[0].time_s, 0.0);
  EXPECT_EQ(p.snapshots[0].robot, t.start);
  EXPECT_LE(p.snapshots.size(), 11U);
  bool parked = false;
  for (const FlightSnapshot& s : p.snapshots) {
    // Each trajectory lies in its own snapshot's corridor (the capture pairs them right).
    ASSERT_FALSE(s.corridor.empty());
    for (const Vec3& x : s.trajectory) {
      bool inside = false;
      for (const Polytope& poly : s.corridor) inside |= poly.Contains(x, 1e-6);
      EXPECT_TRUE(inside) << s.reason << " at " << s.time_s << " s: " << x.transpose();
    }
    EXPECT_EQ(s.obstacles.size(), 1U);
    EXPECT_EQ(s.inflated.size(), 1U);
    if (s.reason == "first replan after an obstacle parked") {
      parked = true;
      EXPECT_GE(s.time_s, 3.0);
    }
  }
  EXPECT_TRUE(parked) << "the blocker parks after 3 s and forces a replan";
  ASSERT_TRUE(p.map.has_value());
  const FlightMapSlice& m = *p.map;
  EXPECT_EQ(m.occupied.size(), static_cast<std::size_t>(m.nx) * m.ny);
  EXPECT_LE(m.x0, t.start.x());
  EXPECT_GE(m.x0 + m.nx * m.resolution, t.start.x());
}

TEST_F(NavigationTest, RandomTrialsFlyWithoutStaticCollisions) {
  const std::vector<Trial> trials = RunRandomTrials(*world_, 2, 5, 4.0);
  ASSERT_EQ(trials.size(), 2U);
  for (const Trial& t : trials) {
    // The roadmap and the certified trajectory exclude static collisions; a moving box can
    // still drive into the robot between two roadmap ticks (counted, not excluded).
    EXPECT_EQ(t.flight.static_collisions, 0U) << t.index;
    EXPECT_TRUE(t.flight.reached) << t.index << ": " << t.flight.failure;
    // The voxel path is a lower bound up to the voxel discretisation.
    EXPECT_GE(t.flight.flown_m, 0.8 * t.flight.shortest_m);
  }
}

TEST_F(NavigationTest, CollisionChecksAreExact) {
  Obb box;
  box.center = Vec3(1, 1, 1);
  box.half = Vec3(0.5, 0.25, 0.25);
  EXPECT_DOUBLE_EQ(DistanceToBox(box, Vec3(1, 1, 1)), 0.0);
  EXPECT_NEAR(DistanceToBox(box, Vec3(2.5, 1, 1)), 1.0, 1e-12);
  EXPECT_NEAR(DistanceToBox(box, Vec3(1.5 + 3, 1.25 + 4, 1)), 5.0, 1e-12);
  box = Obb::FromYaw(Vec3::Zero(), M_PI / 2, Vec3(2, 0.5, 0.5));  // Long axis along y now.
  EXPECT_NEAR(DistanceToBox(box, Vec3(0, 3, 0)), 1.0, 1e-12);
  EXPECT_NEAR(DistanceToBox(box, Vec3(1.5, 0, 0)), 1.0, 1e-12);
  const OccupancyGrid& g = scenario_->map;
  EXPECT_TRUE(world_->HitsStatic(g.bounds().lo - Vec3::Ones()));  // Off the map.
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.IsBlocked(i)) {
      EXPECT_TRUE(world_->HitsStatic(g.VoxelCenter(i)));
      break;
    }
}

TEST(SweptBox, ContainsTheBoxAtEveryPointOfItsMotion) {
  const Obb box = Obb::FromYaw(Vec3(1, 2, 3), 0.7, Vec3(0.5, 0.2, 1.0));
  const Vec3 d(1.5, -0.8, 0.3);
  const Obb swept = SweptBox(box, d);
  for (int k = 0; k <= 10; ++k) {
    Obb moved = box;
    moved.center += d * k / 10.0;
    for (const Vec3& c : moved.Corners()) EXPECT_TRUE(swept.Contains(c, 1e-12)) << k;
  }
  EXPECT_FALSE(swept.Contains(box.center - d));
}

TEST_F(NavigationTest, BadInputIsAnError) {
  const Vec3 inside = scenario_->map.bounds().Center();
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [&] { world_->Fly(scenario_->map.bounds().hi + Vec3::Ones(), inside, {}); },
      "start lies outside the map"));
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { world_->Fly(inside, Vec3(std::nan(""), 0, 0), {}); },
                                       "not finite"));
}

}  // namespace
}  // namespace dfsr::bench
