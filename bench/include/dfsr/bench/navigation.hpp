// Flying through the roadmap: a point mass tracks a corridor trajectory from start to goal
// while the scenario's obstacles move; the roadmap is updated at the scenario's tick rate
// (10 Hz), the corridor is re-planned when one of its remaining polytopes was decomposed or
// restored in the last 0.2 s (the paper's rule, at most 10 Hz), and collisions are checked
// exactly against the true geometry at the simulation rate.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dfsr/bench/collision_cause.hpp"
#include "dfsr/bench/flight_pictures.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/bench/unavoidable_collision.hpp"
#include "dfsr/planning/corridor.hpp"
#include "dfsr/planning/corridor_trajectory.hpp"
#include "dfsr/planning/nav_seams.hpp"

namespace dfsr::bench {

/// When a flight replans.
enum class ReplanTrigger {
  /// The paper's: a polytope of the remaining corridor was decomposed or restored within
  /// replan_window_s (a moving box recuts the same leaves nearly every tick).
  kCorridorChanged,
  /// Ours: the remaining trajectory, sampled every 0.02 m at v_max, comes within the robot
  /// radius of an obstacle box as the new tick placed it (with any prediction or tick
  /// margin); the only thing that can invalidate it, since the map is static. Restored
  /// polytopes (a shorter way opening) do not trigger.
  kTrajectoryInvalid,
};
const char* ToString(ReplanTrigger t);
/// "corridor_changed" or "trajectory_invalid"; throws dfsr::Error otherwise.
ReplanTrigger ParseReplanTrigger(const std::string& s);

struct NavigationConfig {
  std::string config = "default";  ///< Name in results.
  /// The roadmap's variants and options (a named configuration; RunConfig's event-loop fields
  /// are not used).
  RunConfig roadmap;
  planning::NavSpecs nav;  ///< Path search and QP linear solver.
  planning::TrajectoryOptions trajectory;
  double sim_hz = 100.0;  ///< Tracking and collision checks (Hz).
  /// The paper's replanning rule: a remaining corridor polytope changed within this window (s).
  double replan_window_s = 0.2;
  double max_replan_hz = 10.0;   ///< At most this many replans per second.
  double goal_tolerance = 0.15;  ///< m: reached when this close and slower than 0.1 m/s.
  /// Give up after initial polyline duration · this + 20 s (without an initial plan: the
  /// straight distance at cruise speed instead of the polyline's duration).
  double time_limit_factor = 3.0;
  /// Obstacle prediction (beyond the paper; 0 = off, the paper's): each obstacle is placed in
  /// the roadmap as the box swept by its constant-velocity motion over this horizon (s), the
  /// velocity estimated from its last two observed poses (one tick apart).
  double prediction_horizon_s = 0.0;
  /// Warm start of each replan from the plan it replaces (ours, not the paper's; off = every
  /// plan cold, the measurement's baseline): the stretch of the durations the previous
  /// trajectory needed, and its control points for the corridor polytopes both plans share.
  bool warm_start = true;
  /// The replanning rule (the paper's by default).
  ReplanTrigger replan_trigger = ReplanTrigger::kCorridorChanged;
  /// Tick margin (ours, not the paper's; off = the paper's): each moving box is placed in the
  /// roadmap inflated by the largest distance a corner of it moved over the last tick, so a
  /// box that keeps its speed (in any direction) stays inside its placement until the next
  /// tick. Applied after the prediction sweep.
  bool tick_margin = false;
  /// Evasion (ours, not the paper's; off = the paper's protocol, which only stops): when a
  /// replan finds no corridor and the robot is inside an obstacle box as the roadmap placed it
  /// (start in no leaf), the robot flies straight, rest to rest within the limits, to the
  /// nearest exit of that box (5 cm beyond a face, in no placed box, the move checked exactly
  /// clear of the map), preferring exits not along the box's observed motion; it replans each
  /// tick as after any stop.
  bool evade = false;
  /// Exits against the sweep (ours, with `evade`; off = the nearest exit above): each exit
  /// lies beyond where its face will be when the robot gets there (the box moving at its
  /// observed velocity) and a tick later, so the next tick's box does not swallow it and the
  /// evasion does not restart from rest; faces that outrun the move have none; the exit
  /// reached soonest (rest to rest within the limits) is taken.
  bool evade_against_sweep = false;
  /// Predictive evasion (dfsr's, not the paper's; with `evade`, instead of the sweep; off =
  /// the paper's protocol): at each failed replan (the robot holds or brakes with no plan)
  /// each box is predicted at constant velocity from its last two observed poses, and the
  /// tracked robot (the flight's Tracker flown from its measured state, ForecastTracked) is
  /// forecast along its reference (the rest of its brake or evasion, then its hold point); if
  /// it comes within the robot radius of a predicted box or meets the map within
  /// `evade_horizon_s`, the robot flies the straight escape (StraightEscape, 64 directions,
  /// each forecast the same way and clear of the map until it rests) chosen by ChooseEscape:
  /// clear of the predicted boxes over the horizon and moving least along the box's motion,
  /// or, when contact is predicted every way, the least closing speed at the contact within
  /// a tick of the longest clear (the current reference included). Otherwise the exit of
  /// `evade` applies, taken only if its forecast is clear of the map and of the boxes as long
  /// as holding on.
  bool evade_predicted = false;
  /// s: how far ahead the predictive evasion looks (2 s: a box at v_max closes ~2 m, about
  /// a box's size plus the robot's way out of it; beyond that constant velocity is a guess).
  double evade_horizon_s = 2.0;
  /// The unavoidability certificate of each collision episode (analysis only: it changes no
  /// flight; an empty ladder skips it).
  UnavoidableCollisionOptions unavoidable;
  /// Tracking gains of the point mass (1/s², 1/s): critically damped at 5 rad/s.
  double kp = 25.0, kd = 10.0;
};

/// One obstacle of a flight: the scenario's motion (DynamicObstacle::PoseAt) from time offset
/// t0, frozen after `stop_after` s of flight (the blocked-path case parks its obstacle).
struct FlightObstacle {
  const datasets::DynamicObstacle* motion = nullptr;
  double t0 = 0.0;
  double stop_after = std::numeric_limits<double>::infinity();
  Obb PoseAt(double t) const { return motion->PoseAt(t0 + std::min(t, stop_after)); }
};

struct FlightResult {
  bool reached = false;        ///< Arrived at the goal within the time limit.
  std::size_t collisions = 0;  ///< Collision episodes (static map or obstacles).
  std::size_t static_collisions = 0, obstacle_collisions = 0;
  double time_s = 0.0;              ///< Time to the goal (or to the limit).
  double flown_m = 0.0;             ///< Length flown.
  double initial_corridor_m = 0.0;  ///< Door polyline of the first corridor.
  double shortest_m = 0.0;  ///< Voxel A* on the c-space, obstacles frozen at start (inf: none).
  std::size_t replans = 0;
  std::size_t replan_failures = 0;  ///< A replan that found no corridor or no trajectory.
  std::size_t stops = 0;      ///< Emergency stops (no valid trajectory), a failed start included.
  std::size_t fallbacks = 0;  ///< Trajectories that fell back to the door polyline.
  std::size_t evasions = 0;   ///< Evasive moves started (NavigationConfig::evade).
  /// Replans whose reference lay in a first polytope that did not hold the robot, made again
  /// from the robot's measured state (a plan starts where its corridor holds the robot).
  std::size_t plans_from_robot = 0;
  /// Replans adopted although their first polytope did not hold the robot (the check of the
  /// rule above: 0).
  std::size_t plans_not_holding_robot = 0;
  /// The farthest a stopped robot got from where it stopped, beyond its braking distance at
  /// the tracker's authority (m; 0 if never more): over each stop until it ends or an evasion
  /// starts. A stop brakes from the robot's measured state, so this is 0 up to rounding.
  double stop_overrun_m = 0.0;
  /// Per replan: roadmap update of the triggering tick, search and trajectory (ms).
  std::vector<double> update_ms, search_ms, trajectory_ms;
  /// Per replan: ADMM iterations and QP attempts (retimes + 1) of its trajectory.
  std::vector<int> qp_iterations, qp_attempts;
  std::string failure;  ///< Why not reached (empty if reached).
  /// Every collision episode at its first sample, with its cause (collision_cause.hpp).
  std::vector<CollisionEpisode> episodes;
  /// Episodes charged to the roadmap, the planner or the trajectory (CausedByNavigation).
  std::size_t navigation_collisions() const;
  /// The flown positions at 10 Hz and each plan's door polyline (for pictures).
  std::vector<Vec3> track;
  std::vector<std::vector<Vec3>> plans;
  FlightPictures pictures;  ///< Snapshots of chosen plans and the map near them (keep_track).
  bool success() const { return reached && collisions == 0; }
};

/// The static roadmap of a scenario for one configuration, reused by every flight: built once
/// (polyhedronization, graph), returned to its initial state after each flight (every placed
/// obstacle restored; the door-LP warm-start memory emptied when the next flight starts), so a
/// flight's result does not depend on the flights before it.
class NavigationWorld {
 public:
  /// Throws dfsr::Error for bad variants or combinations (as RunScenario does).
  NavigationWorld(const datasets::Scenario& scenario, NavigationConfig config);
  ~NavigationWorld();

  /// Another cell on the same roadmap: the navigation seams, the prediction horizon and the
  /// warm-start switch (the roadmap's variants stay). Throws dfsr::Error for a bad spec.
  void Reconfigure(const planning::NavSpecs& nav, double prediction_horizon_s, bool warm_start);
  /// The replanning rule, the tick margin and the evasion (and its exits) of the next flights.
  void SetReplanning(ReplanTrigger trigger, bool tick_margin, bool evade = false,
                     bool evade_against_sweep = false, bool evade_predicted = false);

  /// Flies start -> goal with these obstacles. Throws dfsr::Error if start or goal is not
  /// finite or outside the map.
  FlightResult Fly(const Vec3& start, const Vec3& goal,
                   const std::vector<FlightObstacle>& obstacles, bool keep_track = false);

  /// Shortest free path (m) between two points: 26-connected A* over free c-space voxels with
  /// the inflated obstacle boxes at their poses blocked; infinity if none.
  double ShortestFreePath(const Vec3& start, const Vec3& goal, const std::vector<Obb>& boxes) const;

  /// The first corridor and trajectory of a flight without obstacles (the blocked-path case's
  /// plan, and a check that the pair is plannable).
  planning::Corridor PlanStatic(const Vec3& start, const Vec3& goal);

  /// True if the robot sphere at p meets a blocked voxel of the (uninflated) map, or leaves it.
  bool HitsStatic(const Vec3& p) const;

  const datasets::Scenario& scenario() const { return scenario_; }
  const NavigationConfig& config() const { return config_; }
  DynamicRoadmap& roadmap() { return *roadmap_; }
  const CspaceMap& cspace() const { return cspace_; }

 private:
  const datasets::Scenario& scenario_;
  NavigationConfig config_;
  CspaceMap cspace_;
  std::unique_ptr<DynamicRoadmap> roadmap_;
  std::unique_ptr<planning::PathSearch> search_;
  std::unique_ptr<planning::LinearSolver> solver_;
  std::vector<int> obstacle_ids_;
};

/// The box that contains `box` translated by every s·displacement, s in [0, 1] (same axes,
/// centre moved by half the displacement, each half extent grown by half its component).
Obb SweptBox(const Obb& box, const Vec3& displacement);

/// An obstacle as a tick places it in the roadmap: its observed pose, swept over the
/// prediction horizon at the velocity of its last two observations (one tick apart), then
/// inflated by the tick margin (the largest corner displacement since the last observation);
/// the pose itself when it was not observed before.
Obb PlacedBox(const Obb& pose, const std::optional<Obb>& before, double tick_s,
              const NavigationConfig& cfg);

/// What a tick places for one obstacle, given its pose now, its pose at the last tick and
/// whether the box placed then was grown beyond that pose (by the sweep or the margin): none
/// when it stands and was placed as it is (its pieces stay untouched); its pose when it stands
/// but was placed grown (the growth came from motion that has stopped: kept, a parked box's
/// margin closed the way around it for good); PlacedBox otherwise.
std::optional<Obb> BoxToPlace(const Obb& pose, const std::optional<Obb>& before, bool grown,
                              double tick_s, const NavigationConfig& cfg);

/// A stop's reference (ours: the paper does not describe stopping): from position p at
/// velocity v, a straight brake at constant deceleration `deceleration` (> 0) to rest at
/// p + v|v| / (2 deceleration), one quadratic piece; empty when v is zero (already at rest).
planning::PiecewiseBezier StraightBrake(const Vec3& p, const Vec3& v, double deceleration);

/// The distance from p to the closed box (0 inside): the exact obstacle check.
double DistanceToBox(const Obb& box, const Vec3& p);

}  // namespace dfsr::bench
