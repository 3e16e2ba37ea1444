// From a start and a goal point to a corridor of the roadmap: the leaves that contain them
// (found with the roadmap's stabbing index), the path search between them, and the polyline
// through the corridor's doors.
#pragma once

#include <string>
#include <vector>

#include "dfsr/planning/path_search.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"

namespace dfsr::planning {

/// The leaf whose rows hold p with the largest slack (the deepest inside), or kNoNode: the
/// roots the stabbing index returns for p's point box, descended through the hierarchy. A
/// point on a shared face belongs to both leaves; the deeper one is the steadier choice.
/// Throws dfsr::Error if p is not finite.
NodeId LocateLeaf(const DynamicRoadmap& roadmap, const Vec3& p);

enum class CorridorStatus {
  kFound,
  kStartInNoLeaf,  ///< The start is in no free polytope (blocked, uncovered or off the map).
  kGoalInNoLeaf,
  kUnreachable,  ///< Both are in leaves, but no path of doors joins them.
};
const char* ToString(CorridorStatus s);

struct Corridor {
  CorridorStatus status = CorridorStatus::kUnreachable;
  std::vector<NodeId> leaves;   ///< The corridor: leaf polytopes, start's first.
  std::vector<Vec3> waypoints;  ///< start, the doors between consecutive leaves, goal.
  double length = 0.0;          ///< Length of the waypoint polyline (m).
  std::size_t expanded = 0;     ///< The search's work counter.
  bool ok() const { return status == CorridorStatus::kFound; }
};

/// Finds the corridor from start to goal on the roadmap's current graph. Segment i of the
/// polyline (waypoints[i] to waypoints[i+1]) lies in leaves[i], as both ends do and a leaf is
/// convex. Throws dfsr::Error if start or goal is not finite.
Corridor FindCorridor(const DynamicRoadmap& roadmap, const PathSearch& search, const Vec3& start,
                      const Vec3& goal);

}  // namespace dfsr::planning
