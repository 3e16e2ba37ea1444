// Why a flight collided: the facts at the first sample of a collision episode and the cause
// they give, so a collision is charged to the obstacle (it drove into a robot that was not
// closing on it) or to the navigation stack (the roadmap's 10 Hz view, the replanning rule,
// a missing plan, or the trajectory leaving its corridor).
#pragma once

#include <string>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/types.hpp"

namespace dfsr::bench {

enum class CollisionCause {
  /// In collision at the flight's first sample: the trial placed the robot inside an
  /// obstacle (starts are drawn on the static map, the boxes at their time offset). The
  /// trial's; no roadmap or trajectory caused it.
  kStartInCollision,
  /// The obstacle closed the gap: its contact point moved toward the robot along the contact
  /// normal while the robot did not move toward it (robot normal speed >= -kClosingTolerance).
  /// The obstacle's; no roadmap or trajectory caused it.
  kObstacleOvertookRobot,
  /// The robot flew into the obstacle inside its corridor, but the box as the last roadmap
  /// tick placed it (inflated by the robot radius, with any prediction or tick margin) did not
  /// hold the robot: the box moved into the corridor since the tick (the roadmap's rate).
  kStaleTick,
  /// The robot flew into the obstacle inside its corridor and the last tick's box already held
  /// it: the roadmap knew, the plan flown was not replaced in time (the replanning rule).
  kStalePlan,
  /// The robot had no plan (stopped after a failed replan, or never planned) and closed on
  /// the obstacle or the map while braking: the planner found no corridor.
  kNoPlan,
  /// The robot was outside every polytope of the corridor it was flying: the trajectory or
  /// its tracking left the corridor.
  kLeftCorridor,
  /// A static collision inside the corridor: a corridor polytope was not free (the roadmap).
  kRoadmapNotFree,
};

/// m/s: a robot moving toward the obstacle slower than this along the normal counts as not
/// closing (tracking noise around a hover).
inline constexpr double kClosingTolerance = 0.05;

const char* ToString(CollisionCause c);
/// True for every cause but kObstacleOvertookRobot and kStartInCollision.
bool CausedByNavigation(CollisionCause c);

/// The facts at the first sample of a collision episode (all the classification reads).
struct CollisionFacts {
  bool at_start = false;         ///< The flight's first sample.
  bool static_hit = false;       ///< Met the map (a blocked voxel or its bounds).
  bool holding = false;          ///< No plan: stopped or waiting at the start.
  bool in_corridor = false;      ///< Inside a polytope of the corridor flown (as planned).
  bool covered_at_tick = false;  ///< The obstacle as last placed in the roadmap held the robot.
  /// Speeds along the contact normal n (unit, from the obstacle's nearest point to the robot):
  /// the obstacle's contact point (> 0: toward the robot) and the robot (< 0: toward it).
  double obstacle_normal_speed = 0.0, robot_normal_speed = 0.0;
};

/// The cause, in this order: kStartInCollision, kLeftCorridor (a plan, robot outside its corridor),
/// kRoadmapNotFree / kNoPlan for a static hit (with / without a plan), then for an obstacle:
/// kObstacleOvertookRobot (obstacle closing, robot not), kNoPlan (holding), kStaleTick (not
/// covered at the tick), kStalePlan.
CollisionCause ClassifyCollision(const CollisionFacts& f);

/// One collision episode of a flight, at its first sample.
struct CollisionEpisode {
  double t = 0.0;                                         ///< Flight time (s).
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();  ///< The robot's.
  int obstacle = -1;  ///< Index of the flight's obstacle met; -1: the static map.
  Obb obstacle_pose;  ///< Its true pose at t.
  Vec3 obstacle_velocity = Vec3::Zero();  ///< Of its point nearest the robot.
  double since_tick_s = 0.0;              ///< Since the last roadmap tick.
  double since_replan_s = 0.0;            ///< Since the plan flown was made (inf: none).
  bool in_roadmap_leaf = false;           ///< The robot's point in a leaf of the current roadmap.
  /// The obstacle's normal speed minus the robot's (m/s, > 0: closing).
  double closing_speed = 0.0;
  double obstacle_speed = 0.0;  ///< |obstacle_velocity|.
  /// The largest look-back (s) of the ladder from which the contact is certified unavoidable
  /// at v_max (unavoidable_collision.hpp); 0: none certified.
  double unavoidable_from_s = 0.0;
  /// The smallest look-back (s) of the ladder from which a sampled straight escape within
  /// v_max and the trajectory's max_acceleration, from the robot's velocity, exists
  /// (EscapableFrom); 0: none found, or not searched (unavoidable_from_s > 0).
  double escapable_from_s = 0.0;
  double certificate_ms = 0.0;  ///< Wall time the certificate and the escape search took.
  CollisionFacts facts;
  CollisionCause cause = CollisionCause::kObstacleOvertookRobot;
};

/// The facts' normal: the unit vector from the box's nearest point to p (from the box centre
/// if p is inside it), and the velocity of that nearest point between two poses dt apart.
void ContactKinematics(const Obb& before, const Obb& now, double dt, const Vec3& p, Vec3& normal,
                       Vec3& point_velocity);

}  // namespace dfsr::bench
