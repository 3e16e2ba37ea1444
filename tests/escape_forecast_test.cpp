// Judging escapes by the tracked robot (bench/escape_forecast.hpp): the forecast flies the
// simulation's tracker, so it sees the lag a reference hides; the choice flees when contact
// is predicted for every escape.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "dfsr/bench/escape_forecast.hpp"
#include "dfsr/bench/tracker.hpp"
#include "dfsr/planning/corridor_trajectory.hpp"

namespace dfsr::bench {
namespace {

// The flight's tracker (NavigationConfig's gains, a_cap = 2 a_max, 100 Hz).
Tracker FlightTracker() { return Tracker{25.0, 10.0, 6.0, 0.01}; }

ReferenceAt Along(const planning::PiecewiseBezier& m, const Vec3& rest) {
  return [&m, rest](double t, Vec3& pr, Vec3& vr, Vec3& ar) {
    ManoeuvreStateAt(m, 0.0, rest, t, pr, vr, ar);
  };
}

// The lag of real pair 38 (session 19): a rest-to-rest move away from a wall, started while
// the robot still flies toward it at v_max. Every point of the reference is clear of the
// wall; the tracked robot overshoots into it (it cannot stop in less than v^2 / (2 a_cap)).
TEST(EscapeForecast, ALaggingTrackerMeetsAWallItsReferenceMisses) {
  const Vec3 p(0, 0, 0), v(1, 0, 0);
  const Vec3 exit(-0.3, 0, 0);
  const std::array<Vec3, 2> move = {p, exit};
  const planning::PiecewiseBezier ref =
      planning::PolylineTrajectory(move, planning::TrajectoryOptions{});
  auto wall = [](const Vec3& x) { return x.x() > 0.06; };  // 6 cm ahead of the robot.
  for (double t = 0.0; t <= ref.duration(); t += 0.001) EXPECT_FALSE(wall(ref.Evaluate(t)));
  const Tracker tracker = FlightTracker();
  const int steps = static_cast<int>(std::ceil(ref.duration() / tracker.dt)) + 50;
  const EscapeForecast f =
      ForecastTracked(tracker, p, v, 0.0, steps, 200, Along(ref, exit), wall, {}, 0.2);
  EXPECT_FALSE(f.map_clear);
  EXPECT_LT(f.clear_steps, 10);  // Within 0.1 s.
  EXPECT_EQ(f.box, -1);
  // With the wall farther than the overshoot the tracked robot stays clear and comes to rest
  // at the exit; the forecast is the tracker stepped by hand.
  auto far_wall = [](const Vec3& x) { return x.x() > 0.5; };
  const EscapeForecast clear =
      ForecastTracked(tracker, p, v, 0.0, steps, 200, Along(ref, exit), far_wall, {}, 0.2);
  EXPECT_TRUE(clear.map_clear);
  EXPECT_EQ(clear.clear_steps, 200);
  Vec3 x = p, u = v, pr, vr, ar;
  double farthest = 0.0;
  const ReferenceAt reference = Along(ref, exit);
  for (int j = 1; j <= steps; ++j) {
    reference(j * tracker.dt, pr, vr, ar);
    tracker.Step(pr, vr, ar, x, u);
    farthest = std::max(farthest, x.x());
  }
  // Past the near wall: about v^2 / (2 a_cap) = 8.3 cm, less a step of the 100 Hz Euler.
  EXPECT_GT(farthest, 0.06);
  EXPECT_LT(farthest, 1.0 / (2 * tracker.a_cap));
  EXPECT_LT((x - exit).norm(), 0.01);
  EXPECT_LT(u.norm(), 0.05);
}

// A box driven at a holding robot: the first contact, its step and its closing speed.
TEST(EscapeForecast, ABoxMetGivesItsStepAndClosingSpeed) {
  const Vec3 p = Vec3::Zero();
  const ReferenceAt hold = [&](double, Vec3& pr, Vec3& vr, Vec3& ar) {
    pr = p;
    vr = ar = Vec3::Zero();
  };
  Obb box;
  box.center = Vec3(2.0, 0, 0);
  box.half = Vec3::Constant(0.5);
  box.rotation = Mat3::Identity();
  const std::vector<PredictedBox> boxes = {
      {box, Vec3(0, 5, 0), 0.0},    // Moving across, never near.
      {box, Vec3(-1, 0, 0), 0.0}};  // At 1 m/s toward the robot: its face at 0.2 m after 1.3 s.
  auto no_map = [](const Vec3&) { return false; };
  const Tracker tracker = FlightTracker();
  const EscapeForecast f =
      ForecastTracked(tracker, p, Vec3::Zero(), 0.0, 200, 200, hold, no_map, {boxes[1]}, 0.2);
  EXPECT_TRUE(f.map_clear);
  EXPECT_EQ(f.box, 0);
  EXPECT_NEAR(f.clear_steps, 130, 1);
  EXPECT_NEAR(f.closing_speed, 1.0, 1e-9);
  const EscapeForecast both =
      ForecastTracked(tracker, p, Vec3::Zero(), 0.0, 200, 200, hold, no_map, boxes, 0.2);
  EXPECT_EQ(both.box, 1);
  EXPECT_EQ(both.clear_steps, f.clear_steps);
  // Beyond the horizon a contact is not looked for.
  const EscapeForecast short_horizon =
      ForecastTracked(tracker, p, Vec3::Zero(), 0.0, 200, 100, hold, no_map, boxes, 0.2);
  EXPECT_EQ(short_horizon.box, -1);
  EXPECT_EQ(short_horizon.clear_steps, 100);
}

constexpr double kInfinity = std::numeric_limits<double>::infinity();

EscapeForecast Forecast(int clear, bool map_clear, double closing, double along) {
  EscapeForecast f;
  f.clear_steps = clear;
  f.map_clear = map_clear;
  f.closing_speed = closing;
  f.along = along;
  return f;
}

TEST(ChooseEscape, ClearEscapesMoveLeastAlongTheBox) {
  // Two clear for the whole horizon (200): the one moving less along the box; one into the
  // map and a shorter one are not flown.
  const std::vector<EscapeForecast> some_clear = {
      Forecast(200, true, 0.0, 0.9), Forecast(200, false, 0.0, 0.0), Forecast(200, true, 0.0, 0.2),
      Forecast(150, true, -1.0, 0.0)};
  EXPECT_EQ(ChooseEscape(some_clear, Forecast(20, true, 1.0, 0.0), 200, 10), 2);
  // None: the current reference goes on.
  EXPECT_EQ(ChooseEscape({}, Forecast(20, true, 1.0, 0.0), 200, 10), -1);
  // Only into the map, or no better than going on: the current reference goes on.
  const std::vector<EscapeForecast> worse = {Forecast(200, false, 0.0, 0.0),
                                             Forecast(20, true, 1.0, 0.0)};
  EXPECT_EQ(ChooseEscape(worse, Forecast(20, true, 1.0, 0.0), 200, 10), -1);
}

// Contact predicted every way (a person faster than v_max): the longest clear escape, toward
// the box (the rule until session 20: the longest, then the least along), loses to one
// within a tick of it that flees; so does a current reference (a stop's brake toward the box)
// that closes faster.
TEST(ChooseEscape, WhenContactIsPredictedEveryWayTheLeastClosingWithinATickIsFlown) {
  const std::vector<EscapeForecast> all_met = {
      Forecast(50, true, 1.5, 0.0),    // Longest, the robot closing on the box.
      Forecast(45, true, 0.3, 0.0),    // Within 10 steps, fleeing.
      Forecast(30, true, -0.5, 0.0),   // Fleeing faster, but contact much sooner.
      Forecast(60, false, 0.0, 0.0)};  // Longer but into the map.
  const EscapeForecast braking_at_it = Forecast(20, true, 1.3, 0.0);
  EXPECT_EQ(ChooseEscape(all_met, braking_at_it, 200, 10), 1);
  EXPECT_EQ(ChooseEscape(all_met, braking_at_it, 200, 0), 0);   // No window: the longest.
  EXPECT_EQ(ChooseEscape(all_met, braking_at_it, 200, 20), 2);  // A wider one reaches the third.
  EXPECT_EQ(ChooseEscape(all_met, braking_at_it, 200, 40), 2);
  // The current reference within the window and closing least goes on; closing as fast as
  // the best escape too (a tie keeps it); closing faster, or meeting the map, it is replaced.
  EXPECT_EQ(ChooseEscape(all_met, Forecast(48, true, 0.1, 0.0), 200, 10), -1);
  EXPECT_EQ(ChooseEscape(all_met, Forecast(48, true, 0.3, 0.0), 200, 10), -1);
  EXPECT_EQ(ChooseEscape(all_met, Forecast(48, true, 0.4, 0.0), 200, 10), 1);
  EXPECT_EQ(ChooseEscape(all_met, Forecast(48, false, kInfinity, 0.0), 200, 10), 1);
}

}  // namespace
}  // namespace dfsr::bench
