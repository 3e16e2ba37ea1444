// The navigation graph: vertices are leaf polytopes ("rooms", at their centroids), edges join
// leaves whose intersection holds a ball of radius >= edge_epsilon; the edge's "door" is the
// centre of that ball (or another point of the intersection: the `door` seam). Edge cost:
// |room_a - door| + |door - room_b|. The doors themselves come from DoorBuilder
// (door_builder.hpp); graphs are compared by CompareGraphs (graph_compare.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dfsr/roadmap/hierarchy.hpp"

namespace dfsr {

struct GraphEdge {
  NodeId other = kNoNode;
  /// NavigationGraph's bookkeeping (in what would be padding): in a graph's list, where this
  /// edge's reverse entry sits in other's list, so that RemoveVertex costs the degree, not a
  /// scan of each neighbour's list. AddEdge sets it; it means nothing outside a graph.
  std::uint32_t twin = 0;
  Vec3 door = Vec3::Zero();
  double width = 0.0;  ///< Chebyshev radius of the intersection (m); < 0: a candidate edge.
  double cost = 0.0;   ///< m.
  /// A candidate edge: the pair may be adjacent (no LP was run). Updaters use them between
  /// leaves that a later step of the same update removes; none is left after an update.
  bool candidate() const { return width < 0.0; }
};

class NavigationGraph {
 public:
  void Reset(std::size_t root_count);
  void AddVertex(const Hierarchy& h, NodeId id);
  /// Removes the vertex and its edges; with `former_edges`, returns the edges (ascending by
  /// neighbour). Each neighbour's list loses its entry for id by moving its last entry into that
  /// place (callers see that order). Costs the degree (no list is built that nobody asked for).
  void RemoveVertex(NodeId id, std::vector<GraphEdge>* former_edges = nullptr);
  /// Adds the edge a-b (both directions) from edge = DoorBuilder::Compute(a, b). Inlined for
  /// the usual case, both lists with room (~200 k calls in cluster_paper's 84 updates); GCC
  /// left it a call without the attribute, and the call's prologue was most of the saving.
  [[gnu::always_inline]] void AddEdge(NodeId a, const GraphEdge& edge_from_a) {
    auto& from = adj_[static_cast<std::size_t>(a)];
    auto& to = adj_[static_cast<std::size_t>(edge_from_a.other)];
    if (from.size() == from.capacity() || to.size() == to.capacity()) {
      AddEdgeGrowing(a, edge_from_a);
      return;
    }
    // Each entry's twin is where the other list's new entry sits: its size before the push.
    // No push reallocates, so edge_from_a stays valid even if it is an entry of a list.
    const auto at_from = static_cast<std::uint32_t>(from.size());
    const auto at_to = static_cast<std::uint32_t>(to.size());
    from.push_back(edge_from_a);
    from.back().twin = at_to;
    to.push_back(edge_from_a);
    to.back().other = a;
    to.back().twin = at_from;
    ++edges_;
  }

  bool HasVertex(NodeId id) const {
    return static_cast<std::size_t>(id) < present_.size() && present_[static_cast<std::size_t>(id)];
  }
  std::span<const GraphEdge> Neighbors(NodeId id) const {
    return adj_[static_cast<std::size_t>(id)];
  }
  const Vec3& Room(NodeId id) const { return room_[static_cast<std::size_t>(id)]; }
  /// Vertices that descend from root r (any order).
  std::span<const NodeId> VerticesOfRoot(NodeId r) const {
    return by_root_[static_cast<std::size_t>(r)];
  }
  std::size_t vertex_count() const { return vertices_; }
  std::size_t edge_count() const { return edges_; }
  std::vector<NodeId> Vertices() const;

  /// Sorted edge list (a < b) with doors, for comparisons.
  struct EdgeRecord {
    NodeId a, b;
    Vec3 door;
    double width;
  };
  std::vector<EdgeRecord> EdgeList() const;

 private:
  void Grow(NodeId id);
  /// AddEdge when a list is full: grows it as push_back would, then adds the edge.
  void AddEdgeGrowing(NodeId a, const GraphEdge& edge_from_a);
  std::vector<std::vector<GraphEdge>> adj_;  ///< adj_[a][k].twin: see GraphEdge::twin.
  std::vector<Vec3> room_;
  std::vector<std::uint8_t> present_;
  std::vector<NodeId> root_of_;
  std::vector<int> slot_in_root_;
  std::vector<std::vector<NodeId>> by_root_;
  std::vector<std::uint64_t> sort_keys_;  ///< RemoveVertex's scratch: (neighbour, position).
  std::size_t vertices_ = 0;
  std::size_t edges_ = 0;
};

}  // namespace dfsr
