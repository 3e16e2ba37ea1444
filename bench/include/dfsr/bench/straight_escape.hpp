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

/// What the forecast of the tracked robot flying one escape gives (the predictive evasion,
/// NavigationConfig::evade_predicted).
struct EscapeForecast {
  /// Simulation steps before the tracked robot first meets a predicted box or the map (the
  /// horizon's steps if it meets none within it).
  int clear_steps = 0;
  /// The tracked robot meets the map nowhere until it rests at the escape's end.
  bool map_clear = false;
  /// At the first predicted contact with a box: the box's speed along the contact normal
  /// minus the robot's (m/s, > 0: closing); 0 if none.
  double closing_speed = 0.0;
  /// |direction · the threatening box's direction of motion| (0 for a standing box).
  double along = 0.0;
};

/// The escape to fly (an index of `forecasts`), or -1 if none is clear of the map and stays
/// clear of the boxes longer than `kept` steps (holding on). If some stay clear for all
/// `full_steps`: among them the one moving least along the box. Otherwise contact is
/// predicted for every one: among those within `tie_steps` of the longest clear, the one with
/// the least closing speed at its contact (fleeing lessens an impact it cannot avoid), then
/// the longest clear, then the first.
int ChooseEscape(const std::vector<EscapeForecast>& forecasts, int kept, int full_steps,
                 int tie_steps);

/// n unit directions spread evenly over the sphere (a Fibonacci sphere; the same list for
/// the same n).
std::vector<Vec3> FibonacciDirections(int n);

}  // namespace dfsr::bench
