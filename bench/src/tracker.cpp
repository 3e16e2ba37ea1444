#include "dfsr/bench/tracker.hpp"

namespace dfsr::bench {

void Tracker::Step(const Vec3& pr, const Vec3& vr, const Vec3& ar, Vec3& p, Vec3& v) const {
  Vec3 a = ar + kp * (pr - p) + kd * (vr - v);
  if (a.norm() > a_cap) a *= a_cap / a.norm();
  v += a * dt;
  p += v * dt;
}

void TrackForward(const Tracker& tracker, Vec3 p, Vec3 v, double t0, int steps,
                  const ReferenceAt& reference,
                  const std::function<bool(int j, double t, const Vec3& p, const Vec3& v)>& visit) {
  Vec3 pr, vr, ar;
  for (int j = 1; j <= steps; ++j) {
    // The flight's clock: step k ends at k dt (t0 is a step's end).
    const double t = t0 + j * tracker.dt;
    reference(t, pr, vr, ar);
    tracker.Step(pr, vr, ar, p, v);
    if (!visit(j, t, p, v)) return;
  }
}

}  // namespace dfsr::bench
