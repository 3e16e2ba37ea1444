#include "dfsr/bench/straight_escape.hpp"

#include <algorithm>
#include <cmath>

#include "dfsr/bench/navigation.hpp"

namespace dfsr::bench {

StraightEscape StraightEscape::Toward(const Vec3& p0, const Vec3& v0, const Vec3& direction,
                                      double max_speed, double max_acceleration) {
  if (!(max_speed > 0) || !(max_acceleration > 0))
    throw Error("escape search: speed and acceleration limits must be positive");
  if (!p0.allFinite() || !v0.allFinite() || !direction.allFinite())
    throw Error("escape search: the state and the direction must be finite");
  StraightEscape e;
  e.p0 = p0;
  const double speed0 = v0.norm();
  e.v0 = speed0 > max_speed ? Vec3(v0 * (max_speed / speed0)) : v0;
  const Vec3 change = direction * max_speed - e.v0;
  e.ramp = change.norm() / max_acceleration;
  e.accel = e.ramp > 0 ? Vec3(change / e.ramp) : Vec3(Vec3::Zero());
  return e;
}

Vec3 StraightEscape::Position(double tau) const {
  const double a = std::min(tau, ramp);
  return p0 + v0 * a + 0.5 * accel * a * a + (v0 + accel * a) * (tau - a);
}

Vec3 StraightEscape::Velocity(double tau) const { return v0 + accel * std::min(tau, ramp); }

int StraightEscape::ClearSteps(const std::function<bool(const Vec3& p, double t)>& in_contact,
                               double t0, double t_end, int steps) const {
  for (int k = 1; k <= steps; ++k) {
    const double t = t0 + (t_end - t0) * k / steps;
    if (in_contact(Position(t - t0), t)) return k - 1;
  }
  return steps;
}

planning::PiecewiseBezier StraightEscape::Reference(double cruise_until,
                                                    double deceleration) const {
  const double end = std::max(cruise_until, 0.0), a = std::min(end, ramp);
  std::vector<planning::BezierPiece> pieces;
  // Constant acceleration: a quadratic whose first control leg is v0 · a / 2.
  if (a > 0) pieces.push_back({a, {p0, p0 + v0 * (0.5 * a), Position(a)}});
  if (end > a) pieces.push_back({end - a, {Position(a), Position(end)}});
  // Bound to a name: a range-for over a temporary's member would dangle.
  const planning::PiecewiseBezier brake = StraightBrake(Position(end), Velocity(end), deceleration);
  for (const planning::BezierPiece& b : brake.pieces()) pieces.push_back(b);
  if (pieces.empty()) return {};
  return planning::PiecewiseBezier(std::move(pieces));
}

std::vector<Vec3> FibonacciDirections(int n) {
  std::vector<Vec3> dirs;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, rho = std::sqrt(1.0 - z * z);
    const double az = i * 2.399963229728653;  // The golden angle.
    dirs.emplace_back(rho * std::cos(az), rho * std::sin(az), z);
  }
  return dirs;
}

}  // namespace dfsr::bench
