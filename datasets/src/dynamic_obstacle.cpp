// DynamicObstacle::PoseAt: constant speed along the closed waypoint polygon, or a replayed
// track interpolated between its timed poses.
#include <algorithm>
#include <cmath>
#include <string>

#include "dfsr/datasets/scenario.hpp"

namespace dfsr::datasets {
namespace {

/// The track's pose at t, clamped to its time span.
Obb TrackPoseAt(const std::vector<TrackPose>& track, double t) {
  // The first pose after t; the pose before it and this one bracket t.
  const auto next = std::upper_bound(track.begin(), track.end(), t,
                                     [](double time, const TrackPose& p) { return time < p.t; });
  const TrackPose& a = next == track.begin() ? *next : *(next - 1);
  const TrackPose& b = next == track.end() ? track.back() : *next;
  const double u = b.t > a.t ? std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
  // Normalised lerp along the shorter arc (q and -q are the same rotation).
  const double sign = a.rotation.dot(b.rotation) < 0.0 ? -1.0 : 1.0;
  Eigen::Quaterniond q(a.rotation.coeffs() * (1.0 - u) + sign * b.rotation.coeffs() * u);
  q.normalize();
  Obb pose;
  pose.center = a.center + u * (b.center - a.center);
  pose.half = a.half + u * (b.half - a.half);
  pose.rotation = q.toRotationMatrix();
  return pose;
}

}  // namespace

std::optional<Obb> DynamicObstacle::PlacedAt(double t) const {
  if (!track.empty() && std::isfinite(t) && (t < track.front().t || t > track.back().t))
    return std::nullopt;
  return PoseAt(t);
}

Obb DynamicObstacle::PoseAt(double t) const {
  if (!std::isfinite(t) || t < 0.0) {
    throw Error("DynamicObstacle::PoseAt: time must be finite and >= 0, got " + std::to_string(t));
  }
  if (!track.empty()) return TrackPoseAt(track, t);
  if (waypoints.empty()) throw Error("DynamicObstacle::PoseAt: no waypoints");
  Obb pose;
  pose.half = half;
  pose.center = waypoints.front();
  const std::size_t n = waypoints.size();
  double loop = 0.0;
  for (std::size_t i = 0; i < n; ++i) loop += (waypoints[(i + 1) % n] - waypoints[i]).norm();
  if (n < 2 || !(loop > 0.0) || !(speed > 0.0)) return pose;  // stationary obstacle

  // Arc length along the loop; fmod is exact, so the pose is a pure function of t.
  double s = std::fmod(t * speed, loop);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = waypoints[i];
    const Vec3& b = waypoints[(i + 1) % n];
    const double len = (b - a).norm();
    if (s > len && i + 1 < n) {
      s -= len;
      continue;
    }
    const double u = len > 0.0 ? std::min(1.0, s / len) : 0.0;
    pose.center = a + u * (b - a);
    // Yaw along the horizontal motion, built from the direction itself (no trig, so no libm
    // differences between platforms). Yaw jumps at waypoints; the position is continuous.
    const double dx = b.x() - a.x();
    const double dy = b.y() - a.y();
    const double h = std::sqrt(dx * dx + dy * dy);  // sqrt is correctly rounded; hypot not
    if (h > 1e-12) {
      const double c = dx / h;
      const double sn = dy / h;
      pose.rotation << c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0;
    }
    break;
  }
  return pose;
}

}  // namespace dfsr::datasets
