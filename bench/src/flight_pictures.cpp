#include "dfsr/bench/flight_pictures.hpp"

#include <algorithm>
#include <cmath>

#include "dfsr/geometry/polytope_geometry.hpp"

namespace dfsr::bench {

FlightSnapshot FlightPictureRecorder::Capture(double t, const Vec3& robot, const PlanView& plan,
                                              const char* role, const std::vector<Obb>& obstacles,
                                              const std::vector<Obb>& inflated) const {
  FlightSnapshot s;
  s.role = role;
  s.time_s = t;
  s.robot = robot;
  s.corridor = *plan.corridor;
  s.doors = *plan.doors;
  s.obstacles = obstacles;
  s.inflated = inflated;
  const double T = plan.trajectory->duration();
  const int cap = std::max(2, limits_.max_trajectory_samples);
  const int n =
      std::clamp(static_cast<int>(std::ceil(T / limits_.trajectory_spacing_s)) + 1, 2, cap);
  for (int i = 0; i < n; ++i)
    s.trajectory.push_back(plan.trajectory->Evaluate(T * static_cast<double>(i) / (n - 1)));
  return s;
}

void FlightPictureRecorder::OnPlan(double t, const Vec3& robot, const PlanView* before,
                                   const PlanView& after, const std::vector<Obb>& obstacles,
                                   const std::vector<Obb>& inflated, bool parked) {
  if (events_ >= limits_.max_events) return;
  std::vector<FlightSnapshot> snaps;
  if (before) snaps.push_back(Capture(t, robot, *before, "before", obstacles, inflated));
  snaps.push_back(Capture(t, robot, after, before ? "after" : "plan", obstacles, inflated));
  std::string reason;
  if (events_ == 0 && !before) {
    reason = "first plan";
  } else if (!first_replan_kept_) {
    reason = "first replan";
    first_replan_kept_ = true;
  } else if (parked && !parked_kept_) {
    reason = "first replan after an obstacle parked";
  }
  pending_ = std::move(snaps);  // Not kept now: kept if a collision follows, or if the last.
  if (reason.empty()) return;
  if (parked) parked_kept_ = true;  // This event already shows the parked obstacle.
  KeepPending(reason);
}

void FlightPictureRecorder::KeepPending(const std::string& reason) {
  if (pending_.empty() || events_ >= limits_.max_events) return;
  for (FlightSnapshot& s : pending_) {
    s.event = events_;
    s.reason = reason;
    kept_.push_back(std::move(s));
  }
  pending_.clear();
  ++events_;
}

void FlightPictureRecorder::OnCollision() { KeepPending("last replan before a collision"); }

FlightPictures FlightPictureRecorder::Finish(const OccupancyGrid& map,
                                             const std::vector<Vec3>& track, double robot_radius) {
  KeepPending("last replan of the flight");
  FlightPictures out;
  out.snapshots = std::move(kept_);
  kept_.clear();
  pending_.clear();
  if (out.snapshots.empty()) return out;
  // The region: everything drawn (corridors, trajectories, track, obstacles), the band of
  // heights the robot flew through.
  Aabb region, band;
  for (const Vec3& p : track) region.Extend(p), band.Extend(p);
  for (const FlightSnapshot& s : out.snapshots) {
    for (const Vec3& p : s.trajectory) region.Extend(p), band.Extend(p);
    for (const Vec3& p : s.doors) region.Extend(p);
    region.Extend(s.robot);
    for (const Polytope& poly : s.corridor) {
      const PolytopeGeometry g = ComputeGeometry(poly);
      if (!g.empty()) region.Extend(g.aabb);
    }
    for (const Obb& b : s.inflated) region.Extend(b.Bounds());
  }
  region.lo -= Vec3::Constant(limits_.map_margin_m);
  region.hi += Vec3::Constant(limits_.map_margin_m);
  region.lo.z() = band.lo.z() - robot_radius;
  region.hi.z() = band.hi.z() + robot_radius;
  out.map = MapSliceOf(map, region, limits_.max_map_cells);
  return out;
}

FlightMapSlice MapSliceOf(const OccupancyGrid& map, const Aabb& region, std::size_t max_cells) {
  FlightMapSlice s;
  const Aabb r = region.Intersection(map.bounds());
  if (r.IsEmpty()) return s;
  const double res = map.resolution();
  const Index3 lo = map.VoxelOf(r.lo).cwiseMax(Index3::Zero());
  const Index3 hi = map.VoxelOf(r.hi).cwiseMin(map.dims() - Index3::Ones());
  const long cols = hi.x() - lo.x() + 1, rows = hi.y() - lo.y() + 1;
  int step = 1;
  while (static_cast<std::size_t>((cols + step - 1) / step) *
             static_cast<std::size_t>((rows + step - 1) / step) >
         std::max<std::size_t>(max_cells, 1))
    ++step;
  s.resolution = res * step;
  s.x0 = map.origin().x() + res * lo.x();
  s.y0 = map.origin().y() + res * lo.y();
  s.z_lo = r.lo.z();
  s.z_hi = r.hi.z();
  s.nx = static_cast<int>((cols + step - 1) / step);
  s.ny = static_cast<int>((rows + step - 1) / step);
  s.occupied.assign(static_cast<std::size_t>(s.nx) * static_cast<std::size_t>(s.ny), 0);
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i)
        if (map.IsBlocked(i, j, k))
          s.occupied[static_cast<std::size_t>((j - lo.y()) / step) *
                         static_cast<std::size_t>(s.nx) +
                     static_cast<std::size_t>((i - lo.x()) / step)] = 1;
  return s;
}

}  // namespace dfsr::bench
