// What a flight keeps for its pictures (bench/flight_pictures.hpp): which plans the recorder
// keeps and how many, the trajectory sampling bound, and the map slice's band and region.
#include <gtest/gtest.h>

#include "dfsr/bench/flight_pictures.hpp"
#include "dfsr/planning/corridor_trajectory.hpp"

namespace dfsr::bench {
namespace {

struct Plans {
  std::vector<Polytope> corridor = {Polytope::FromAabb({Vec3(0, 0, 0), Vec3(10, 2, 2)})};
  std::vector<Vec3> doors = {Vec3(1, 1, 1), Vec3(9, 1, 1)};
  planning::PiecewiseBezier trajectory =
      planning::PolylineTrajectory(doors, planning::TrajectoryOptions{});
  PlanView View() const { return {&corridor, &trajectory, &doors}; }
};

TEST(FlightPictures, TheRecorderKeepsTheChosenPlansAndNoMore) {
  const Plans a;
  const PlanView v = a.View();
  const std::vector<Obb> none;
  FlightPictureLimits limits;
  limits.max_trajectory_samples = 50;
  FlightPictureRecorder rec(limits);
  rec.OnPlan(0.0, Vec3(1, 1, 1), nullptr, v, none, none, false);  // 0: first plan.
  rec.OnPlan(1.0, Vec3(2, 1, 1), &v, v, none, none, false);       // 1: first replan.
  rec.OnPlan(2.0, Vec3(3, 1, 1), &v, v, none, none, false);       // Aside, replaced by...
  rec.OnPlan(3.0, Vec3(4, 1, 1), &v, v, none, none, false);       // ... this, and
  rec.OnCollision();                                              // 2: kept.
  rec.OnCollision();                                              // Nothing aside: nothing.
  rec.OnPlan(4.0, Vec3(5, 1, 1), &v, v, none, none, true);        // 3: obstacle parked.
  rec.OnPlan(5.0, Vec3(6, 1, 1), &v, v, none, none, true);        // Aside, replaced:
  rec.OnPlan(6.0, Vec3(7, 1, 1), &v, v, none, none, true);
  rec.OnCollision();  // 4: the 6 s replan.
  rec.OnPlan(7.0, Vec3(8, 1, 1), &v, v, none, none, true);
  rec.OnCollision();                                        // 5: the 7 s replan.
  rec.OnPlan(8.0, Vec3(9, 1, 1), &v, v, none, none, true);  // Over the limit of 6.
  OccupancyGrid map(Index3(40, 10, 10), Vec3::Zero(), 0.25);
  const FlightPictures p = rec.Finish(map, {Vec3(1, 1, 1), Vec3(8, 1, 1)}, 0.2);
  ASSERT_EQ(p.snapshots.size(), 11u);  // 1 + 5 replans x (before, after).
  EXPECT_EQ(p.snapshots[0].role, "plan");
  EXPECT_EQ(p.snapshots[0].reason, "first plan");
  EXPECT_EQ(p.snapshots[1].role, "before");
  EXPECT_EQ(p.snapshots[2].role, "after");
  EXPECT_EQ(p.snapshots[2].reason, "first replan");
  EXPECT_EQ(p.snapshots[4].reason, "last replan before a collision");
  EXPECT_DOUBLE_EQ(p.snapshots[4].time_s, 3.0);
  EXPECT_EQ(p.snapshots[6].reason, "first replan after an obstacle parked");
  EXPECT_EQ(p.snapshots[8].reason, "last replan before a collision");
  EXPECT_DOUBLE_EQ(p.snapshots[8].time_s, 6.0);
  EXPECT_DOUBLE_EQ(p.snapshots[10].time_s, 7.0);
  EXPECT_EQ(p.snapshots[10].event, 5);
  EXPECT_EQ(p.snapshots[10].robot, Vec3(8, 1, 1));
  for (const FlightSnapshot& s : p.snapshots) {
    EXPECT_LE(s.trajectory.size(), 50u);
    EXPECT_GE(s.trajectory.size(), 2u);
    EXPECT_TRUE(s.trajectory.front().isApprox(Vec3(1, 1, 1), 1e-9));
    EXPECT_TRUE(s.trajectory.back().isApprox(Vec3(9, 1, 1), 1e-9));
    EXPECT_EQ(s.corridor.size(), 1u);
  }
  ASSERT_TRUE(p.map.has_value());
}

TEST(FlightPictures, TheLastReplanIsKeptWhenThereIsRoom) {
  const Plans a;
  const PlanView v = a.View();
  FlightPictureRecorder rec;
  rec.OnPlan(0.0, Vec3(1, 1, 1), nullptr, v, {}, {}, false);
  rec.OnPlan(1.0, Vec3(2, 1, 1), &v, v, {}, {}, false);
  rec.OnPlan(2.0, Vec3(3, 1, 1), &v, v, {}, {}, false);
  rec.OnPlan(2.5, Vec3(4, 1, 1), nullptr, v, {}, {}, false);  // After a stop: no "before".
  OccupancyGrid map(Index3(40, 10, 10), Vec3::Zero(), 0.25);
  const FlightPictures p = rec.Finish(map, {}, 0.2);
  ASSERT_EQ(p.snapshots.size(), 4u);
  EXPECT_EQ(p.snapshots[3].reason, "last replan of the flight");
  EXPECT_EQ(p.snapshots[3].role, "plan");
  EXPECT_DOUBLE_EQ(p.snapshots[3].time_s, 2.5);
  // Nothing planned: nothing kept, no map.
  FlightPictureRecorder empty;
  EXPECT_TRUE(empty.Finish(map, {}, 0.2).empty());
}

TEST(FlightPictures, TheMapSliceProjectsTheBandOverTheRegion) {
  OccupancyGrid map(Index3(40, 20, 20), Vec3(-1, -1, 0), 0.25);
  map.set(8, 4, 4, Cell::kOccupied);    // x [1, 1.25], y [0, 0.25], z [1, 1.25]: in the band.
  map.set(12, 4, 12, Cell::kOccupied);  // z [3, 3.25]: above it.
  const FlightMapSlice s = MapSliceOf(map, {Vec3(0, -0.5, 0.5), Vec3(4, 2, 1.5)}, 1'000'000);
  EXPECT_DOUBLE_EQ(s.resolution, 0.25);
  EXPECT_DOUBLE_EQ(s.x0, 0.0);
  EXPECT_DOUBLE_EQ(s.y0, -0.5);
  EXPECT_EQ(s.nx, 17);  // Voxels 4..20 (the upper bound's voxel included).
  EXPECT_EQ(s.ny, 11);
  ASSERT_EQ(s.occupied.size(), 17u * 11u);
  std::size_t n = 0;
  for (auto c : s.occupied) n += c;
  EXPECT_EQ(n, 1u);
  EXPECT_EQ(s.occupied[2 * 17 + 4], 1);  // Voxel (8, 4) is cell (4, 2).
  // Too many cells: coarsened by whole voxels.
  const FlightMapSlice c = MapSliceOf(map, {Vec3(0, -0.5, 0.5), Vec3(4, 2, 1.5)}, 50);
  EXPECT_LE(static_cast<std::size_t>(c.nx) * c.ny, 50u);
  EXPECT_GT(c.resolution, 0.25);
  std::size_t m = 0;
  for (auto v : c.occupied) m += v;
  EXPECT_EQ(m, 1u);
}

}  // namespace
}  // namespace dfsr::bench
