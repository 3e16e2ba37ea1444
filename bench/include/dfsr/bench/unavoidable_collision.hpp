// A certificate that a collision could not have been avoided: from the robot's position at
// t0, no trajectory with speed <= v_max (any acceleration) stays out of contact with the true
// geometry until t_c + horizon_s (t_c the contact time). Not "until t_c": a robot that flees
// from a box it cannot outrun meets it later than the robot that stood still, so contact by
// t_c itself is almost never forced; the claim is that contact was forced, by t_c + horizon_s
// at the latest. Contact is the simulation's (navigation.cpp's Fly): the robot sphere meets a
// blocked voxel of the uninflated map or the centre leaves the map (HitsStatic), or the centre
// lies closer than the robot radius to a true obstacle box (DistanceToBox). Not the c-space
// grid's occupied voxels: DilateForRobot blocks a voxel when some point of it is in contact,
// not every point, so taking them as contact would be unsound.
//
// Method: a sound over-approximation of the reachable set, time-expanded on a grid of cells
// (the map's voxels subdivided) around p(t0). A cell is reachable at step k+1 if it is within
// v_max·dt (box-to-box distance) of a cell reachable at step k, within v_max·(t_{k+1} - t0) of
// p(t0), (every `anchor_every` steps) within v_max·(anchor_every·dt) of a cell reachable
// `anchor_every` steps before, and not entirely in contact at t_{k+1}. Each condition holds
// for the cell holding the position of any avoiding trajectory, so an empty set at some step
// proves that no avoiding trajectory exists. "Entirely in contact" is exact and conservative:
// the 8 corners of the cell lie strictly (by `margin_m`) inside the robot-radius neighbourhood
// of one blocked voxel or of one box; that neighbourhood is convex, so then the whole cell is.
// Contact between the steps is ignored (only enlarges the set). So a certified trajectory
// meets the geometry at one of the step instants (every <= step_s from t0 to t_c +
// horizon_s); whether the simulation's own 100 Hz samples would see that contact is not
// claimed.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/occupancy_grid.hpp"
#include "dfsr/geometry/types.hpp"

namespace dfsr::bench {

struct UnavoidableCollisionOptions {
  /// s: the look-back times tried, ascending; the report names the largest certified one.
  std::vector<double> ladder_s = {0.1, 0.25, 0.5, 1.0, 2.0, 4.0};
  /// s: how long after t_c every trajectory must have met the geometry (fleeing postpones a
  /// contact; 1 s: the time a box at v_max needs to cross its own size and the robot's).
  double horizon_s = 1.0;
  /// m: the cell edge wanted; the map's voxel is split into round(resolution / cell_m) cells per
  /// axis (cells nest in voxels: a cell inside a blocked voxel is certainly in contact).
  double cell_m = 0.1;
  /// s: the longest time step (the simulation's 100 Hz step: contact checked as often).
  double step_s = 0.01;
  /// Steps between the long-reach checks that bound the grid's drift (a cell's robot may sit
  /// anywhere in it each step: without them the set would spread one cell per step).
  int anchor_every = 50;
  /// m: corners count as inside a neighbourhood only this far inside it (rounding).
  double margin_m = 1e-9;
  /// Cell visits allowed per look-back time (the cost cap); over it, not certified (sound).
  std::size_t max_cell_visits = 4'000'000;
};

/// The true geometry of a flight, as the simulation checks contact.
struct ContactGeometry {
  const OccupancyGrid* map = nullptr;  ///< Uninflated; blocked = occupied or unknown.
  double robot_radius = 0.0;           ///< m.
  double max_speed = 0.0;              ///< m/s: v_max of the trajectories considered.
  /// The true obstacle boxes at flight time t (s), replacing `boxes`.
  std::function<void(double t, std::vector<Obb>& boxes)> boxes_at;
};

/// True if every trajectory from p0 at t0 with speed <= max_speed is in contact at some step
/// instant in (t0, tc + horizon_s] (the certificate above found the reachable set empty). False is
/// no claim (the set stayed nonempty, p0 was outside the map, or the cost cap was hit). Throws
/// dfsr::Error on a missing map, non-positive speed, radius or options, or tc < t0.
bool CertifyUnavoidable(const ContactGeometry& geometry, const Vec3& p0, double t0, double tc,
                        const UnavoidableCollisionOptions& options = {});

/// The largest look-back T of options.ladder_s (ascending, T <= tc, the flight's start) such
/// that the collision at tc is certified unavoidable from robot_at(tc - T) and from every
/// shorter rung; 0 if the first rung is not. Rungs are tried shortest first and the search
/// stops at the first uncertified one (a longer rung can certify where a shorter does not:
/// the robot's own path between them need not be collision free; not tried, for cost).
/// robot_at(t) gives the robot's true position at flight time t (t a rung's t0).
double UnavoidableFrom(const ContactGeometry& geometry,
                       const std::function<Vec3(double t)>& robot_at, double tc,
                       const UnavoidableCollisionOptions& options = {});

/// The robot's true state at a flight time (the escape search starts from it).
struct RobotState {
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
};

/// The other side, a witness that the collision was avoidable over the same window: the
/// smallest look-back T of options.ladder_s (T <= tc) from whose robot_at(tc - T) a straight
/// escape in one of `directions` (a Fibonacci sphere) is out of contact at every step instant
/// of (tc - T, tc + horizon_s] as `in_contact(p, t)` (the simulation's own test) says; 0 if
/// none found. The escape changes the robot's velocity (clamped to max_speed) toward
/// max_speed · direction at max_acceleration (a straight line in velocity space, so speed and
/// acceleration stay within both limits), then holds it: a flight the configured robot can
/// fly. Sampled: a witness shows escape at the samples, not between them.
double EscapableFrom(const std::function<bool(const Vec3& p, double t)>& in_contact,
                     double max_speed, double max_acceleration,
                     const std::function<RobotState(double t)>& robot_at, double tc,
                     const UnavoidableCollisionOptions& options = {}, int directions = 64);

}  // namespace dfsr::bench
