#include "dfsr/bench/collision_cause.hpp"

#include "dfsr/reports/navigation_record.hpp"

namespace dfsr::bench {

const char* ToString(CollisionCause c) {
  switch (c) {
    case CollisionCause::kStartInCollision:
      return "start_in_collision";
    case CollisionCause::kObstacleOvertookRobot:
      return "obstacle_overtook_robot";
    case CollisionCause::kStaleTick:
      return "stale_tick";
    case CollisionCause::kStalePlan:
      return "stale_plan";
    case CollisionCause::kNoPlan:
      return "no_plan";
    case CollisionCause::kLeftCorridor:
      return "left_corridor";
    case CollisionCause::kRoadmapNotFree:
      return "roadmap_not_free";
  }
  return "?";
}

bool CausedByNavigation(CollisionCause c) { return reports::CausedByNavigation(ToString(c)); }

CollisionCause ClassifyCollision(const CollisionFacts& f) {
  if (f.at_start) return CollisionCause::kStartInCollision;
  if (!f.holding && !f.in_corridor) return CollisionCause::kLeftCorridor;
  if (f.static_hit) return f.holding ? CollisionCause::kNoPlan : CollisionCause::kRoadmapNotFree;
  if (f.obstacle_normal_speed > 0 && f.robot_normal_speed >= -kClosingTolerance)
    return CollisionCause::kObstacleOvertookRobot;
  if (f.holding) return CollisionCause::kNoPlan;
  return f.covered_at_tick ? CollisionCause::kStalePlan : CollisionCause::kStaleTick;
}

void ContactKinematics(const Obb& before, const Obb& now, double dt, const Vec3& p, Vec3& normal,
                       Vec3& point_velocity) {
  const Vec3 local = now.rotation.transpose() * (p - now.center);
  const Vec3 nearest = local.cwiseMax(-now.half).cwiseMin(now.half);
  const Vec3 world = now.center + now.rotation * nearest;
  Vec3 n = p - world;
  if (n.norm() < 1e-12) n = p - now.center;
  if (n.norm() < 1e-12) n = Vec3::UnitX();
  normal = n.normalized();
  // The same material point (box coordinates) one step earlier.
  point_velocity = (world - (before.center + before.rotation * nearest)) / dt;
}

}  // namespace dfsr::bench
