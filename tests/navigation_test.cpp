// The flight simulation on the reduced cluster map: the blocked-path case (the planner must go
// another way, with no collision), random trials, the exact collision checks, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "dfsr/bench/named_configs.hpp"
#include "dfsr/bench/navigation_experiments.hpp"
#include "support/expect_error.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr::bench {
namespace {

// A box of half extents `half` driven through the pair's start at `speed` (m/s), level and
// across the start-goal line, from `reach` m on one side to `reach` m on the other.
datasets::DynamicObstacle RammerAcross(const RandomPair& pair, const Vec3& half, double reach,
                                       double speed) {
  Vec3 across = Vec3::UnitZ().cross(pair.goal - pair.start);
  across.z() = 0.0;
  across.normalize();
  datasets::DynamicObstacle rammer;
  rammer.kind = "rammer";
  rammer.half = half;
  rammer.waypoints = {pair.start + reach * across, pair.start - reach * across};
  rammer.speed = speed;
  return rammer;
}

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

// The classification's definitions, case by case (collision_cause.hpp).
TEST(CollisionCause, AnObstacleDrivenIntoAHoveringRobotIsTheObstacles) {
  CollisionFacts f;
  f.in_corridor = true;
  f.covered_at_tick = false;
  f.obstacle_normal_speed = 1.2;  // The box's face comes at the robot,
  f.robot_normal_speed = 0.0;     // which hovers.
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kObstacleOvertookRobot);
  EXPECT_FALSE(CausedByNavigation(ClassifyCollision(f)));
  f.holding = true;  // Stopped without a plan: still the obstacle's.
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kObstacleOvertookRobot);
  f.holding = false;
  f.robot_normal_speed = 0.4;  // Fleeing, but slower than the box.
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kObstacleOvertookRobot);
  f.robot_normal_speed = -0.3;  // The robot flew at it: the navigation's.
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kStaleTick);
  f.covered_at_tick = true;
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kStalePlan);
  f.holding = true;
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kNoPlan);
  f.at_start = true;  // In collision at the first sample: the trial placed it there.
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kStartInCollision);
  EXPECT_FALSE(CausedByNavigation(CollisionCause::kStartInCollision));
  f.at_start = false;
  for (CollisionCause c :
       {CollisionCause::kStaleTick, CollisionCause::kStalePlan, CollisionCause::kNoPlan,
        CollisionCause::kLeftCorridor, CollisionCause::kRoadmapNotFree})
    EXPECT_TRUE(CausedByNavigation(c)) << ToString(c);
}

TEST(CollisionCause, ATrajectoryLeavingItsCorridorIsTheTrajectorys) {
  CollisionFacts f;
  f.in_corridor = false;
  f.obstacle_normal_speed = 1.0;  // Even with the obstacle closing: the robot was elsewhere.
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kLeftCorridor);
  f.static_hit = true;
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kLeftCorridor);
  f.in_corridor = true;  // A static hit inside the corridor: a polytope was not free.
  EXPECT_EQ(ClassifyCollision(f), CollisionCause::kRoadmapNotFree);
}

TEST(CollisionCause, ContactKinematicsGiveTheNormalAndThePointVelocity) {
  const Obb before = Obb::FromYaw(Vec3(0, 0, 0), 0.0, Vec3(0.5, 0.5, 0.5));
  Obb now = before;
  now.center.x() += 0.01;  // 1 m/s along +x over 0.01 s.
  Vec3 n, u;
  ContactKinematics(before, now, 0.01, Vec3(0.8, 0.0, 0.0), n, u);
  EXPECT_NEAR((n - Vec3::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((u - Vec3::UnitX()).norm(), 0.0, 1e-9);
  // A box turning about its centre: the nearest point's velocity is tangential.
  const Obb turned = Obb::FromYaw(Vec3(0, 0, 0), 0.01, Vec3(0.5, 0.5, 0.5));
  ContactKinematics(before, turned, 0.01, Vec3(0.8, 0.0, 0.0), n, u);
  EXPECT_GT(u.y(), 0.3);
}

// A box that moved and then stood was kept placed with its last margin (or sweep) for good:
// real's blocked case held its robot for 200 s, the parked blocker's margin closing the way
// around it. Once it stands it is placed as it is, and then left alone.
TEST(BoxToPlace, AStoppedBoxIsPlacedAsItStands) {
  NavigationConfig cfg;
  cfg.tick_margin = true;
  cfg.prediction_horizon_s = 1.0;
  const Obb before = Obb::FromYaw(Vec3(1, 2, 1), 0.3, Vec3(0.6, 0.4, 1.0));
  const Obb now = Obb::FromYaw(Vec3(1.08, 2.05, 1), 0.3, Vec3(0.6, 0.4, 1.0));
  const std::optional<Obb> moving = BoxToPlace(now, before, false, 0.1, cfg);
  ASSERT_TRUE(moving.has_value());
  EXPECT_GT(moving->half.minCoeff() - now.half.minCoeff(), 0.05);  // Swept and grown.
  const std::optional<Obb> stopped = BoxToPlace(now, now, true, 0.1, cfg);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_EQ(stopped->center, now.center);
  EXPECT_EQ(stopped->half, now.half);
  EXPECT_EQ(stopped->rotation, now.rotation);
  EXPECT_FALSE(BoxToPlace(now, now, false, 0.1, cfg).has_value());          // Stands as placed.
  EXPECT_TRUE(BoxToPlace(now, std::nullopt, false, 0.1, cfg).has_value());  // First seen.
}

TEST(PlacedBox, TheTickMarginHoldsTheBoxUntilTheNextTick) {
  NavigationConfig paper, margin;
  margin.tick_margin = true;
  const Obb before = Obb::FromYaw(Vec3(1, 2, 1), 0.3, Vec3(0.6, 0.4, 1.0));
  Obb now = Obb::FromYaw(Vec3(1.08, 2.05, 1), 0.32, Vec3(0.6, 0.4, 1.0));
  const Obb placed_paper = PlacedBox(now, before, 0.1, paper);
  const Obb placed = PlacedBox(now, before, 0.1, margin);
  EXPECT_EQ(placed_paper.half, now.half);  // The paper's: the pose as observed.
  EXPECT_EQ(PlacedBox(now, std::nullopt, 0.1, margin).half, now.half);  // Seen once.
  // The same motion once more (any direction at the same speed): still inside.
  const Vec3 step = now.center - before.center;
  for (const Vec3& dir : std::vector<Vec3>{step, Vec3(-step.y(), step.x(), 0.0), Vec3(-step)})
    for (int k = 0; k <= 10; ++k) {
      Obb next = now;
      next.center += dir * k / 10.0;
      for (const Vec3& c : next.Corners()) {
        EXPECT_TRUE(placed.Contains(c, 1e-9)) << k;
      }
    }
  Obb far = now;
  far.center += 3.0 * step;
  bool outside = false;
  for (const Vec3& c : far.Corners()) outside |= !placed.Contains(c, 1e-9);
  EXPECT_TRUE(outside);
}

// A box driven across the start faster than the robot can fly: whatever the planner does,
// the collision is charged to the obstacle.
TEST_F(NavigationTest, AnObstacleDrivenIntoTheRobotIsTheObstacles) {
  const RandomPair pair = DrawRandomPairs(*world_, 1, 11, 4.0).front();
  const datasets::DynamicObstacle rammer = RammerAcross(pair, Vec3(0.6, 0.6, 1.5), 4.0, 8.0);
  FlightObstacle o;
  o.motion = &rammer;
  o.stop_after = 1.0;  // Past the start and gone before it turns back.
  const FlightResult f = world_->Fly(pair.start, pair.goal, {o});
  ASSERT_GE(f.episodes.size(), 1U);
  const CollisionEpisode& e = f.episodes.front();
  EXPECT_EQ(e.obstacle, 0);
  EXPECT_EQ(e.cause, CollisionCause::kObstacleOvertookRobot)
      << ToString(e.cause) << " robot normal speed " << e.facts.robot_normal_speed;
  EXPECT_NEAR(e.obstacle_speed, 8.0, 1e-6);
  EXPECT_GT(e.closing_speed, 1.0);
  EXPECT_EQ(f.navigation_collisions(), 0U);
  EXPECT_EQ(f.collisions, f.episodes.size());
}

// The random pairs start and end clear of the scenario's moving obstacles over the first
// kPairClearanceS of the flight (DrawRandomPairs' rule): a start in a box's path at take-off
// was a collision no planner could avoid (cluster pair 75, real pair 14 of 100).
TEST_F(NavigationTest, RandomPairsStartClearOfTheMovingObstacles) {
  ASSERT_FALSE(scenario_->obstacles.empty());
  const std::vector<RandomPair> pairs = DrawRandomPairs(*world_, 60, 1, 4.0);
  const double r = scenario_->robot_radius;
  for (const RandomPair& pair : pairs)
    for (const datasets::DynamicObstacle& d : scenario_->obstacles)
      for (int k = 0; k <= 287; ++k) {  // Not the draw's own 10 ms samples.
        const double t = pair.t0 + kPairClearanceS * k / 287.0;
        EXPECT_GT(DistanceToBox(d.PoseAt(t), pair.start), r) << pair.index << " t " << t;
        EXPECT_GT(DistanceToBox(d.PoseAt(t), pair.goal), r) << pair.index << " t " << t;
      }
  // The draw is sequential: the first N pairs do not depend on how many are drawn.
  const std::vector<RandomPair> fewer = DrawRandomPairs(*world_, 20, 1, 4.0);
  for (std::size_t i = 0; i < fewer.size(); ++i) {
    EXPECT_EQ(fewer[i].start, pairs[i].start) << i;
    EXPECT_EQ(fewer[i].goal, pairs[i].goal) << i;
    EXPECT_EQ(fewer[i].t0, pairs[i].t0) << i;
  }
}

// The replanning switch: the same pairs, far fewer replans when only an invalidated
// trajectory triggers one, and no collision the navigation caused with the switches on.
TEST_F(NavigationTest, TheValidityTriggerReplansLessAndTheSwitchesFlySafely) {
  const std::vector<RandomPair> pairs = DrawRandomPairs(*world_, 2, 5, 4.0);
  std::size_t paper_replans = 0, ours_replans = 0;
  for (const RandomPair& pair : pairs) {
    world_->SetReplanning(ReplanTrigger::kCorridorChanged, false);
    const FlightResult paper = FlyRandomPair(*world_, pair).flight;
    world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, true);
    const FlightResult ours = FlyRandomPair(*world_, pair).flight;
    world_->SetReplanning(ReplanTrigger::kCorridorChanged, false);
    paper_replans += paper.replans;
    ours_replans += ours.replans;
    EXPECT_TRUE(ours.reached) << pair.index << ": " << ours.failure;
    EXPECT_EQ(ours.navigation_collisions(), 0U) << pair.index;
    EXPECT_EQ(ours.static_collisions, 0U) << pair.index;
  }
  EXPECT_LT(2 * ours_replans, paper_replans);
}

// The evasion switch: a robot that starts inside a (parked) box has no corridor; the paper's
// stop keeps it there, the evasion flies it out and on to the goal.
TEST_F(NavigationTest, EvasionLeavesABoxTheRobotIsInWhereThePaperStops) {
  const RandomPair pair = DrawRandomPairs(*world_, 1, 13, 4.0).front();
  datasets::DynamicObstacle parked;
  parked.kind = "parked";
  parked.half = Vec3(0.3, 0.3, 0.3);
  parked.waypoints = {pair.start, pair.start + Vec3(0.1, 0, 0)};
  FlightObstacle o;
  o.motion = &parked;
  o.stop_after = 0.0;
  world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, false, false);
  const FlightResult stopped = world_->Fly(pair.start, pair.goal, {o});
  world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, false, true);
  const FlightResult evaded = world_->Fly(pair.start, pair.goal, {o});
  world_->SetReplanning(ReplanTrigger::kCorridorChanged, false, false);
  EXPECT_FALSE(stopped.reached);
  EXPECT_EQ(stopped.evasions, 0U);
  EXPECT_TRUE(evaded.reached) << evaded.failure;
  EXPECT_GE(evaded.evasions, 1U);
  EXPECT_EQ(evaded.collisions, 1U);  // Inside the box from the start, then out of it.
  ASSERT_EQ(evaded.episodes.size(), 1U);
  EXPECT_EQ(evaded.episodes[0].cause, CollisionCause::kStartInCollision);
}

// Predictive evasion (`--evade predicted`, NavigationConfig::evade_predicted): a robot that
// holds with no plan (its goal lies in a blocked voxel) in the open, a box driven at it at
// 0.8 m/s. The exit of `--evade on` acts only once the robot is inside the placed box, too
// late; the predicted box reaches the robot within the horizon ticks before, and the robot
// flees. The same flight twice is the same flight.
TEST_F(NavigationTest, PredictiveEvasionFleesABoxDrivenAtAHoldingRobot) {
  const RandomPair pair = DrawRandomPairs(*world_, 1, 11, 4.0).front();
  const OccupancyGrid& g = scenario_->map;
  std::optional<Vec3> blocked;
  for (std::size_t i = 0; i < g.size() && !blocked; ++i)
    if (g.IsBlocked(i) && g.bounds().Contains(g.VoxelCenter(i))) blocked = g.VoxelCenter(i);
  ASSERT_TRUE(blocked.has_value());
  const datasets::DynamicObstacle rammer = RammerAcross(pair, Vec3(0.4, 0.4, 0.4), 3.0, 0.8);
  FlightObstacle o;
  o.motion = &rammer;
  o.stop_after = 7.0;  // Past the start, before it turns back.
  world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, true);
  const FlightResult on = world_->Fly(pair.start, *blocked, {o});
  world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, true, false, true);
  const FlightResult predicted = world_->Fly(pair.start, *blocked, {o});
  const FlightResult again = world_->Fly(pair.start, *blocked, {o});
  world_->SetReplanning(ReplanTrigger::kCorridorChanged, false, false);
  EXPECT_FALSE(on.reached);
  EXPECT_GE(on.obstacle_collisions, 1U);
  EXPECT_FALSE(predicted.reached);
  EXPECT_GE(predicted.evasions, 1U);
  EXPECT_EQ(predicted.collisions, 0U);
  EXPECT_EQ(again.collisions, predicted.collisions);
  EXPECT_EQ(again.evasions, predicted.evasions);
  EXPECT_EQ(again.flown_m, predicted.flown_m);
  EXPECT_EQ(again.time_s, predicted.time_s);
  // Predicted evasion needs the exit of `evade` and excludes the sweep.
  EXPECT_THROW(world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, false, false, true),
               Error);
  EXPECT_THROW(world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, true, true, true),
               Error);
}

// Predictive evasion against a box crossing the robot's way faster than v_max (1.2 m/s, the
// real scan's people), no obstacle prediction in the roadmap: the replan fails 0.04 s before
// contact and the robot brakes straight along its velocity. Until session 20 no escape
// counted as better than that brake (each had to stay clear longer), and the robot met the
// box still moving toward it at 0.14 m/s along the contact normal (`no_plan`); now the brake
// competes with the escapes by closing speed at the predicted contact, and the escape taken
// instead sheds most of that (0.04 m/s at contact, under the classifier's 0.05 m/s
// tolerance, so the box's).
TEST_F(NavigationTest, PredictiveEvasionTurnsAwayWhereItsBrakeWouldCloseOnTheBox) {
  const RandomPair pair = DrawRandomPairs(*world_, 1, 11, 4.0).front();
  const Vec3 mid = 0.5 * (pair.start + pair.goal);
  Vec3 across = Vec3::UnitZ().cross(pair.goal - pair.start);
  across.z() = 0.0;
  across.normalize();
  datasets::DynamicObstacle crosser;
  crosser.kind = "crosser";
  crosser.half = Vec3(0.4, 0.4, 0.4);
  crosser.waypoints = {mid + 4.0 * across, mid - 4.0 * across};
  crosser.speed = 1.2;
  FlightObstacle o;
  o.motion = &crosser;
  o.t0 = 8.0 / crosser.speed - 3.0;  // On its way back, across the robot's way 3 s in.
  world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, true, false, true);
  const FlightResult f = world_->Fly(pair.start, pair.goal, {o});
  world_->SetReplanning(ReplanTrigger::kCorridorChanged, false, false);
  EXPECT_TRUE(f.reached) << f.failure;
  EXPECT_GE(f.evasions, 2U);
  ASSERT_GE(f.episodes.size(), 1U);
  EXPECT_GT(f.episodes[0].facts.robot_normal_speed, -0.1);  // 0.14 m/s toward it before.
  EXPECT_EQ(f.navigation_collisions(), 0U);
}

// A plan starts where its corridor holds the robot. The robot tracks its reference with a
// lag (an evasion whose reference has left the box first; until session 19 also a stop's
// overshoot), and a plan made from the reference alone began in a polytope the robot was not
// in (cluster pair 90's `left_corridor`). Pair 29 of this draw met that case once while a stop
// held the robot at its reference; a stop now brakes from the robot's measured state, the
// case arises on it no more (2 of the 600 random trials at scale 0.5; none in pairs 0-85 of
// this draw without prediction, 0-40 with 1 s), so this checks the invariant only.
TEST_F(NavigationTest, EveryPlanStartsInAPolytopeHoldingTheRobot) {
  const RandomPair pair = DrawRandomPairs(*world_, 30, 3, 4.0).back();
  world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, true);
  const FlightResult f = FlyRandomPair(*world_, pair).flight;
  world_->SetReplanning(ReplanTrigger::kCorridorChanged, false, false);
  EXPECT_EQ(f.plans_not_holding_robot, 0U);
  EXPECT_EQ(f.navigation_collisions(), 0U);
}

// A failed replan stops the robot from its measured state: it brakes straight at the
// tracker's authority and holds at its stopping point, never farther from where it stopped
// than its braking distance. Holding at the reference instead (the robot lags it, and the
// point often lies toward the obstacle that blocked the plan) took it farther: cluster pair
// 90 and real pair 44 of the 100 random trials drifted into the box that way. The only slack
// is the 100 Hz tracker's: it applies the reference's acceleration at each step's end, so a
// brake can end with up to one step of deceleration left (a_cap dt), which the critically
// damped PD (natural frequency sqrt(kp)) removes with an overshoot of at most
// a_cap dt / (e sqrt(kp)) = 4.4 mm. With the old rule 3 of these 13 pairs (5, 10, 12)
// overran by 6.7-8.9 mm; with the brake the largest overrun is 1.7 mm (pair 12).
TEST_F(NavigationTest, AStoppedRobotComesToRestWithinItsBrakingDistance) {
  const NavigationConfig cfg;
  const double a_cap = 2.0 * cfg.trajectory.max_acceleration;
  const double slack = a_cap / cfg.sim_hz / (std::exp(1.0) * std::sqrt(cfg.kp));
  const std::vector<RandomPair> pairs = DrawRandomPairs(*world_, 13, 3, 4.0);
  world_->SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, true);
  std::size_t stops = 0;
  for (const RandomPair& pair : pairs) {
    const FlightResult f = FlyRandomPair(*world_, pair).flight;
    stops += f.stops;
    EXPECT_LE(f.stop_overrun_m, slack + 1e-4) << pair.index;
  }
  world_->SetReplanning(ReplanTrigger::kCorridorChanged, false, false);
  EXPECT_GE(stops, 20U) << "the case this test is about did not arise";
}

TEST(StraightBrake, StopsAlongTheVelocityAtTheDecelerationAndRests) {
  const Vec3 p(1, 2, 3), v(0.6, -0.8, 0);  // 1 m/s.
  const planning::PiecewiseBezier b = StraightBrake(p, v, 4.0);
  ASSERT_EQ(b.pieces().size(), 1U);
  EXPECT_NEAR(b.duration(), 0.25, 1e-12);
  EXPECT_LT((b.Evaluate(0.0) - p).norm(), 1e-12);
  EXPECT_LT((b.Evaluate(0.0, 1) - v).norm(), 1e-12);
  EXPECT_LT(b.Evaluate(b.duration(), 1).norm(), 1e-12);
  EXPECT_LT((b.Evaluate(0.1, 2) + 4.0 * v).norm(), 1e-12);              // |v| = 1: -a v / |v|.
  EXPECT_LT((b.Evaluate(b.duration()) - (p + v / 8.0)).norm(), 1e-12);  // v^2 / (2 a).
  EXPECT_TRUE(StraightBrake(p, Vec3::Zero(), 4.0).empty());
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { StraightBrake(p, v, 0.0); }, "deceleration"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { StraightBrake(p, Vec3(nan, 0, 0), 4.0); }, "finite"));
}

// Evasion against the sweep (`--evade sweep`): on this pair the nearest exits lie where the
// box's next placement covers them, so the evasion restarts from rest and the box catches
// the robot; exits beyond where the face will be take it out of the way. Each variant on a
// roadmap of its own: a flight's result can depend on what the same world flew before.
TEST(NavigationEvasion, ExitsAgainstTheSweepLeaveTheBoxWhereTheNearestDoNot) {
  const datasets::Scenario sc = testing::ReducedCluster(0.3);
  auto fly = [&](bool against_sweep) {
    NavigationConfig cfg;
    cfg.roadmap = NamedConfig("default");
    NavigationWorld world(sc, cfg);
    const RandomPair pair = DrawRandomPairs(world, 4, 3, 4.0).back();
    world.SetReplanning(ReplanTrigger::kTrajectoryInvalid, true, true, against_sweep);
    return FlyRandomPair(world, pair).flight;
  };
  const FlightResult nearest = fly(false), against = fly(true);
  EXPECT_GE(nearest.evasions, 1U);
  EXPECT_GE(nearest.collisions, 1U);
  EXPECT_GE(against.evasions, 1U);
  EXPECT_EQ(against.collisions, 0U);
  EXPECT_TRUE(against.reached) << against.failure;
  EXPECT_LT(against.evasions, nearest.evasions);  // Fewer restarts.
}

// A flight starts from the state of a fresh world whatever the world flew before (the
// roadmap's warm-start memory, recycled node ids and graph order would otherwise carry over
// and change door points and search ties): a pair flown alone and after another pair give
// the same trial record, sample for sample.
TEST(NavigationWorldState, APairFlownAfterAnotherFliesAsItDoesAlone) {
  const datasets::Scenario sc = testing::ReducedCluster(0.3);
  NavigationConfig cfg;
  cfg.roadmap = NamedConfig("default");
  NavigationWorld after(sc, cfg), alone(sc, cfg);
  const std::vector<RandomPair> pairs = DrawRandomPairs(after, 2, 5, 4.0);
  const std::size_t edges = after.roadmap().graph().edge_count();
  FlyRandomPair(after, pairs[0]);
  EXPECT_EQ(after.roadmap().graph().edge_count(), edges);
  const FlightResult a = FlyRandomPair(after, pairs[1], true).flight;
  const FlightResult b = FlyRandomPair(alone, pairs[1], true).flight;
  EXPECT_EQ(a.reached, b.reached);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.flown_m, b.flown_m);
  EXPECT_EQ(a.initial_corridor_m, b.initial_corridor_m);
  EXPECT_EQ(a.replans, b.replans);
  EXPECT_EQ(a.replan_failures, b.replan_failures);
  EXPECT_EQ(a.stops, b.stops);
  EXPECT_EQ(a.fallbacks, b.fallbacks);
  EXPECT_EQ(a.qp_iterations, b.qp_iterations);
  EXPECT_EQ(a.qp_attempts, b.qp_attempts);
  EXPECT_EQ(a.track, b.track);
  EXPECT_EQ(a.plans, b.plans);
}

TEST(ReplanTrigger, NamesRoundTripAndABadOneIsAnError) {
  for (ReplanTrigger t : {ReplanTrigger::kCorridorChanged, ReplanTrigger::kTrajectoryInvalid})
    EXPECT_EQ(ParseReplanTrigger(ToString(t)), t);
  EXPECT_TRUE(testing::ThrowsErrorWith([] { ParseReplanTrigger("often"); }, "unknown replan"));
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
