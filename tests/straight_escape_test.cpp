// The straight escape in velocity space (bench/straight_escape.hpp): within both limits,
// reaching max_speed · direction, and its tracker reference follows it and comes to rest.
#include <gtest/gtest.h>

#include <cmath>

#include "dfsr/bench/straight_escape.hpp"

namespace dfsr::bench {
namespace {

TEST(StraightEscape, StaysWithinTheLimitsAndItsReferenceFollowsItToRest) {
  const double vmax = 1.0, amax = 3.0;
  const Vec3 p0(1, 2, 3), v0(0.9, -0.8, 0.0);  // Over vmax: clamped.
  for (const Vec3& d : FibonacciDirections(16)) {
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    const StraightEscape e = StraightEscape::Toward(p0, v0, d, vmax, amax);
    EXPECT_LE(e.v0.norm(), vmax + 1e-12);
    EXPECT_LE(e.accel.norm(), amax + 1e-9);
    EXPECT_LT((e.Velocity(e.ramp + 0.1) - d * vmax).norm(), 1e-12);
    const planning::PiecewiseBezier ref = e.Reference(2.0, amax);
    for (double tau = 0.0; tau <= 2.0; tau += 0.05) {
      EXPECT_LT((ref.Evaluate(tau) - e.Position(tau)).norm(), 1e-9) << tau;
      EXPECT_LT((ref.Evaluate(tau, 1) - e.Velocity(tau)).norm(), 1e-9) << tau;
      EXPECT_LE(e.Velocity(tau).norm(), vmax + 1e-12);
      // The position integrates the velocity (a finite difference of it; until session 19 the
      // witness's position added v0 · (tau - ramp) on top, flying up to 2 v_max).
      const Vec3 fd = (e.Position(tau + 1e-6) - e.Position(tau)) / 1e-6;
      EXPECT_LT((fd - e.Velocity(tau)).norm(), 1e-4) << tau;
    }
    EXPECT_NEAR(ref.duration(), 2.0 + vmax / amax, 1e-9);
    EXPECT_LT(ref.Evaluate(ref.duration(), 1).norm(), 1e-9);
  }
  // Contact steps: the escape along +x meets a wall at x = 1.5 (p0.x + 0.5 m).
  const StraightEscape e = StraightEscape::Toward(p0, Vec3::Zero(), Vec3::UnitX(), vmax, amax);
  auto wall = [&](const Vec3& x, double) { return x.x() >= 1.5; };
  const int clear = e.ClearSteps(wall, 0.0, 2.0, 200);
  EXPECT_GT(clear, 0);
  EXPECT_LT(clear, 200);
  EXPECT_LT(e.Position(0.01 * clear).x(), 1.5);
  EXPECT_GE(e.Position(0.01 * (clear + 1)).x(), 1.5);
  EXPECT_THROW(StraightEscape::Toward(p0, v0, Vec3::UnitX(), 0.0, amax), Error);
}

}  // namespace
}  // namespace dfsr::bench
