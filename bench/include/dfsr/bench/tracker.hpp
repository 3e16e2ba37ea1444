// The simulation's tracker: the point mass a flight flies (NavigationWorld::Fly), a PD law on
// a reference (position, velocity, acceleration) with its acceleration clamped to the
// tracker's authority, integrated at the simulation rate. The flight's integration and the
// predictive evasion's forecast of the tracked robot (NavigationConfig::evade_predicted) both
// step it, so the forecast is the flight, not a copy of its law.
#pragma once

#include <functional>

#include "dfsr/geometry/types.hpp"

namespace dfsr::bench {

struct Tracker {
  double kp = 25.0, kd = 10.0;  ///< 1/s², 1/s.
  double a_cap = 6.0;           ///< m/s²: the acceleration clamp (2 a_max in a flight).
  double dt = 0.01;             ///< s: one simulation step.

  /// One step from (p, v) toward the reference state (pr, vr, ar): the clamped PD
  /// acceleration, then v += a dt, p += v dt.
  void Step(const Vec3& pr, const Vec3& vr, const Vec3& ar, Vec3& p, Vec3& v) const;
};

/// The reference state at time t (s): position, velocity, acceleration.
using ReferenceAt = std::function<void(double t, Vec3& pr, Vec3& vr, Vec3& ar)>;

/// The tracked robot from (p, v) at t0 along `reference`, one Tracker::Step per dt: after
/// step j (time t0 + j dt, j = 1..steps) visit(j, t, p, v); stops early when visit returns
/// false.
void TrackForward(const Tracker& tracker, Vec3 p, Vec3 v, double t0, int steps,
                  const ReferenceAt& reference,
                  const std::function<bool(int j, double t, const Vec3& p, const Vec3& v)>& visit);

}  // namespace dfsr::bench
