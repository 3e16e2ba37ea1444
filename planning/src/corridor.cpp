#include "dfsr/planning/corridor.hpp"

#include <limits>

namespace dfsr::planning {

NodeId LocateLeaf(const DynamicRoadmap& roadmap, const Vec3& p) {
  if (!p.allFinite()) throw Error("LocateLeaf: the point is not finite");
  // A box query with the point's box: every index answers it (point queries are optional).
  std::vector<int> roots;
  roadmap.stabbing().QueryBox(Aabb::FromCorners(p, p), roots);
  const Hierarchy& h = roadmap.hierarchy();
  NodeId best = kNoNode;
  double best_slack = 0.0;
  std::vector<NodeId> stack;
  for (int r : roots) {
    stack.assign(1, static_cast<NodeId>(r));
    while (!stack.empty()) {
      const NodeId id = stack.back();
      stack.pop_back();
      const Node& node = h[id];
      const double violation = node.piece.poly.MaxViolation(p);
      if (violation > Tolerance::kContain) continue;  // Its pieces are inside it.
      if (node.state == NodeState::kDecomposed) {
        stack.insert(stack.end(), node.children.begin(), node.children.end());
      } else if (best == kNoNode || -violation > best_slack) {
        best = id;
        best_slack = -violation;
      }
    }
  }
  return best;
}

const char* ToString(CorridorStatus s) {
  switch (s) {
    case CorridorStatus::kFound:
      return "found";
    case CorridorStatus::kStartInNoLeaf:
      return "start in no leaf";
    case CorridorStatus::kGoalInNoLeaf:
      return "goal in no leaf";
    case CorridorStatus::kUnreachable:
      return "unreachable";
  }
  return "?";
}

Corridor FindCorridor(const DynamicRoadmap& roadmap, const PathSearch& search, const Vec3& start,
                      const Vec3& goal) {
  if (!start.allFinite()) throw Error("FindCorridor: the start is not finite");
  if (!goal.allFinite()) throw Error("FindCorridor: the goal is not finite");
  Corridor c;
  const NodeId a = LocateLeaf(roadmap, start);
  if (a == kNoNode) {
    c.status = CorridorStatus::kStartInNoLeaf;
    return c;
  }
  const NodeId b = LocateLeaf(roadmap, goal);
  if (b == kNoNode) {
    c.status = CorridorStatus::kGoalInNoLeaf;
    return c;
  }
  std::vector<int> index;
  const SearchGraph g = SearchGraph::FromNavigation(roadmap.graph(), a, start, b, goal, &index);
  const SearchResult r =
      search.Search(g, index[static_cast<std::size_t>(a)], index[static_cast<std::size_t>(b)]);
  c.expanded = r.expanded;
  if (!r.found) {
    c.status = CorridorStatus::kUnreachable;
    return c;
  }
  c.status = CorridorStatus::kFound;
  c.waypoints.push_back(start);
  for (std::size_t i = 0; i < r.vertices.size(); ++i) {
    const auto u = static_cast<std::size_t>(r.vertices[i]);
    c.leaves.push_back(g.leaf[u]);
    if (i + 1 == r.vertices.size()) break;
    // The cheapest door to the next vertex (the one the search's cost used).
    const int v = r.vertices[i + 1];
    double best = std::numeric_limits<double>::infinity();
    Vec3 door = Vec3::Zero();
    for (const SearchGraph::Edge& e : g.edges[u]) {
      if (e.to != v) continue;
      const double cost =
          SearchGraph::Cost(g.position[u], e.door, g.position[static_cast<std::size_t>(v)]);
      if (cost < best) {
        best = cost;
        door = e.door;
      }
    }
    c.waypoints.push_back(door);
  }
  c.waypoints.push_back(goal);
  for (std::size_t i = 0; i + 1 < c.waypoints.size(); ++i)
    c.length += (c.waypoints[i + 1] - c.waypoints[i]).norm();
  return c;
}

}  // namespace dfsr::planning
