// A straight escape in velocity space: from a state (p0, v0), the velocity changes along a
// straight line toward max_speed · direction at max_acceleration, then holds. Speed and
// acceleration stay within both limits throughout, so the configured robot can fly it. Both
// the avoidability witness (EscapableFrom) and the predictive evasion of a flight
// (NavigationConfig::evade_predicted) are built from it.
#pragma once

#include <functional>
#include <vector>

#include "dfsr/geometry/types.hpp"
#include "dfsr/planning/bezier.hpp"

namespace dfsr::bench {

struct StraightEscape {
  Vec3 p0 = Vec3::Zero();
  Vec3 v0 = Vec3::Zero();     ///< The start velocity, clamped to max_speed.
  Vec3 accel = Vec3::Zero();  ///< m/s², over [0, ramp].
  double ramp = 0.0;          ///< s to the escape velocity.

  /// Throws dfsr::Error unless both limits are positive and the state and direction finite.
  static StraightEscape Toward(const Vec3& p0, const Vec3& v0, const Vec3& direction,
                               double max_speed, double max_acceleration);
  Vec3 Position(double tau) const;
  Vec3 Velocity(double tau) const;
  /// How many of the instants t0 + (t_end - t0)·k / steps, k = 1..steps, pass before the first
  /// with in_contact(Position(t - t0), t); steps if none is in contact.
  int ClearSteps(const std::function<bool(const Vec3& p, double t)>& in_contact, double t0,
                 double t_end, int steps) const;
  /// The escape flown until `cruise_until` (s, >= ramp or cut inside the ramp), then braked
  /// straight to rest at `deceleration`: a reference a tracker can follow.
  planning::PiecewiseBezier Reference(double cruise_until, double deceleration) const;
};

/// n unit directions spread evenly over the sphere (a Fibonacci sphere; the same list for
/// the same n).
std::vector<Vec3> FibonacciDirections(int n);

}  // namespace dfsr::bench
