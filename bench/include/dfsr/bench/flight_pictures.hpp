// What a flight keeps for its pictures (`dfsr report` draws them): snapshots of the plan being
// flown at chosen moments (its corridor polytopes, trajectory, door polyline, the robot and
// the obstacles then), the flown track, and the map's occupied voxels near flight height over
// the region the flight spans. Bounded: at most FlightPictureLimits::max_events events, each
// with at most two snapshots (a replan's plan before and after), trajectories sampled at most
// max_trajectory_samples times.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/occupancy_grid.hpp"
#include "dfsr/geometry/polytope.hpp"
#include "dfsr/planning/bezier.hpp"

namespace dfsr::bench {

/// The plan a snapshot shows at one moment.
struct FlightSnapshot {
  int event = 0;  ///< Snapshots of one event share it: a replan's "before" and "after".
  /// "plan" (the first plan), "before" (the plan a replan replaced), "after" (the replan's).
  std::string role;
  /// Why the event was kept: "first plan", "first replan", "first replan after an obstacle
  /// parked", "last replan before a collision", "last replan of the flight".
  std::string reason;
  double time_s = 0.0;
  Vec3 robot = Vec3::Zero();       ///< The robot's position then.
  std::vector<Polytope> corridor;  ///< The plan's corridor polytopes (leaf rows).
  std::vector<Vec3> trajectory;    ///< The plan's whole trajectory, sampled.
  std::vector<Vec3> doors;         ///< Its door polyline.
  std::vector<Obb> obstacles;      ///< The true obstacle boxes then.
  std::vector<Obb> inflated;       ///< As placed in the roadmap then (inflated, maybe swept).
};

/// Occupied voxels of the (uninflated) map projected onto x-y: cell (i, j) covers
/// [x0 + i res, x0 + (i+1) res) x [y0 + j res, ...) and is occupied when a blocked voxel of its
/// column lies in [z_lo, z_hi].
struct FlightMapSlice {
  double x0 = 0.0, y0 = 0.0, resolution = 0.1, z_lo = 0.0, z_hi = 0.0;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> occupied;  ///< nx * ny, row j after row j - 1.
};

struct FlightPictures {
  std::vector<FlightSnapshot> snapshots;
  std::optional<FlightMapSlice> map;
  bool empty() const { return snapshots.empty(); }
};

struct FlightPictureLimits {
  int max_events = 6;                 ///< Events kept per flight (first plan included).
  int max_trajectory_samples = 300;   ///< Per snapshot.
  double trajectory_spacing_s = 0.1;  ///< Sample spacing, widened to respect the cap.
  double map_margin_m = 1.0;          ///< Around everything the pictures show.
  std::size_t max_map_cells = 1'000'000;
};

/// The plan a recorder is shown: its corridor, trajectory (time from its own start) and doors.
struct PlanView {
  const std::vector<Polytope>* corridor = nullptr;
  const planning::PiecewiseBezier* trajectory = nullptr;
  const std::vector<Vec3>* doors = nullptr;
};

/// Chooses and records the snapshots of one flight: the first plan; the first replan; the
/// first replan after an obstacle stopped moving (the blocked-path case's blocker arriving);
/// when a collision begins, the last replan before it; and the flight's last replan (each
/// replan not kept is set aside until the next, for the last two).
class FlightPictureRecorder {
 public:
  explicit FlightPictureRecorder(FlightPictureLimits limits = {}) : limits_(limits) {}

  /// A successful plan at time t: `before` is the plan it replaces (null at the start or after
  /// a stop); `parked`: some obstacle has stopped moving by now.
  void OnPlan(double t, const Vec3& robot, const PlanView* before, const PlanView& after,
              const std::vector<Obb>& obstacles, const std::vector<Obb>& inflated, bool parked);
  /// A collision episode began.
  void OnCollision();
  /// The recorded snapshots (the last replan among them, if set aside and room is left), with the
  /// map slice over what they and the track show.
  FlightPictures Finish(const OccupancyGrid& map, const std::vector<Vec3>& track,
                        double robot_radius);

 private:
  FlightSnapshot Capture(double t, const Vec3& robot, const PlanView& plan, const char* role,
                         const std::vector<Obb>& obstacles, const std::vector<Obb>& inflated) const;
  void KeepPending(const std::string& reason);
  FlightPictureLimits limits_;
  std::vector<FlightSnapshot> kept_;
  std::vector<FlightSnapshot> pending_;  ///< The last replan not kept (before, after).
  int events_ = 0;
  bool first_replan_kept_ = false, parked_kept_ = false;
};

/// The map slice over `region` (x-y; its z range is the band), clipped to the map; a region
/// of more than `max_cells` cells is coarsened by whole voxel multiples.
FlightMapSlice MapSliceOf(const OccupancyGrid& map, const Aabb& region, std::size_t max_cells);

}  // namespace dfsr::bench
