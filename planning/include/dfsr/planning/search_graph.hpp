// The graph a path search runs on: the navigation graph's leaves ("rooms") and doors, with the
// start and goal points standing in for the rooms of the leaves that contain them.
#pragma once

#include <cstddef>
#include <vector>

#include "dfsr/geometry/types.hpp"
#include "dfsr/roadmap/navigation_graph.hpp"

namespace dfsr::planning {

/// A compact graph of rooms (points) joined through doors (points). Moving from room u to room
/// v through door d costs |pos(u) - d| + |d - pos(v)| (m), so the Euclidean distance to the
/// goal's room is an admissible, consistent heuristic (triangle inequality).
struct SearchGraph {
  struct Edge {
    int to = -1;
    Vec3 door = Vec3::Zero();
  };
  std::vector<Vec3> position;            ///< Room of each vertex (m).
  std::vector<std::vector<Edge>> edges;  ///< Out-edges of each vertex.
  std::vector<NodeId> leaf;              ///< The roadmap leaf of each vertex (kNoNode: none).

  std::size_t size() const { return position.size(); }
  int AddVertex(const Vec3& p, NodeId id = kNoNode);
  /// Adds u-v through `door`, both directions. Throws dfsr::Error on a bad vertex.
  void AddEdge(int u, int v, const Vec3& door);
  static double Cost(const Vec3& from, const Vec3& door, const Vec3& to) {
    return (door - from).norm() + (to - door).norm();
  }

  /// The navigation graph's vertices and edges, with `start` as the room of `start_leaf` and
  /// `goal` as the room of `goal_leaf` (the same leaf: the goal). Vertex i is graph vertex
  /// leaf[i]; `index_of` (by NodeId, -1 for none) is filled for the caller's look-ups.
  static SearchGraph FromNavigation(const NavigationGraph& g, NodeId start_leaf, const Vec3& start,
                                    NodeId goal_leaf, const Vec3& goal,
                                    std::vector<int>* index_of = nullptr);
};

}  // namespace dfsr::planning
