// The polytope hierarchy of the dynamic roadmap: roots from Algorithm 1, children from
// decompositions. Leaves (complete nodes) are the roadmap's current free polytopes.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "dfsr/roadmap/piece.hpp"

namespace dfsr {

using NodeId = std::int32_t;
inline constexpr NodeId kNoNode = -1;

enum class NodeState : std::uint8_t { kComplete, kDecomposed };

/// Every field of a Node but its arrays, with its default: the one place the defaults live.
/// A recycled node is reset by assigning a default NodeFields (Node::ResetKeepingStorage), so a
/// field added here is reset with the others.
struct NodeFields {
  NodeId parent = kNoNode;
  NodeId root = kNoNode;  ///< The root this node descends from (itself for a root).
  NodeState state = NodeState::kComplete;
  int cut_by = -1;    ///< Obstacle that decomposed this node (state kDecomposed).
  int cut_slot = -1;  ///< Position in that obstacle's cut list (O(1) removal).
  int face = -1;      ///< Face of the cutting box that made this piece (-1: root).
  /// The half-space that made this piece (valid when face >= 0): piece = parent ∩ cut.
  Halfspace cut;
  int depth = 0;
  /// CentroidDepth(piece), the radius of the ball at the centroid inside the piece's rows,
  /// kept so the tests that read it (a piece's radius, the meet certificates) do not recompute
  /// it; nullopt if not computed (a configuration that reads none).
  std::optional<double> centroid_depth;
  bool alive = false;
  bool readable = false;  ///< Alive, or deleted but not yet released.
};

/// A node's arrays: a recycled node keeps their storage.
struct NodeArrays {
  Piece piece;
  std::vector<NodeId> children;
};

/// A node: its fields and its arrays, and no member of its own (hierarchy.cpp checks it): a
/// new field goes in NodeFields, where ResetKeepingStorage resets it.
struct Node : NodeFields, NodeArrays {
  /// Node{}'s fields and no children, keeping the children's storage (for the children the
  /// node may get): no temporary Node, no free. The piece is left as it is (a released node's
  /// is a Piece{} already: Hierarchy::ReleaseFreed).
  void ResetKeepingStorage() {
    // Default-initialised, not `NodeFields{}`: value-initialisation zero-fills the temporary
    // first (a dead 88-byte store the compiler keeps) before the defaults are written.
    const NodeFields defaults;
    static_cast<NodeFields&>(*this) = defaults;
    children.clear();
  }
};

/// Node storage with stable ids. A deleted node keeps its piece, and its id is recycled only
/// after ReleaseFreed(): a graph update replays a sequence of steps in which a node may have
/// been added and deleted again, and reads every such node's piece.
class Hierarchy {
 public:
  NodeId AddRoot(Piece piece);
  /// `centroid_depth`: the piece's (Node::centroid_depth), or nullopt if not computed.
  NodeId AddChild(NodeId parent, Piece&& piece, int face, const Halfspace& cut,
                  std::optional<double> centroid_depth);

  /// Deletes every descendant of id (not id itself), appending deleted leaf ids to
  /// `removed_leaves`; calls on_decomposed(node) for each deleted decomposed node first.
  template <class OnDecomposed>
  void DeleteDescendants(NodeId id, std::vector<NodeId>& removed_leaves,
                         OnDecomposed&& on_decomposed);

  /// Makes a leaf deleted in the current event (not yet released) alive again, as a child of
  /// its parent, which must be alive; its piece, face and cut are as they were. Throws
  /// dfsr::Error otherwise.
  void Revive(NodeId id);

  /// Makes freed ids reusable. Call when nothing refers to removed nodes any more.
  void ReleaseFreed();

  const Node& operator[](NodeId id) const { return nodes_[static_cast<std::size_t>(id)]; }
  Node& operator[](NodeId id) { return nodes_[static_cast<std::size_t>(id)]; }
  std::size_t capacity() const { return nodes_.size(); }
  std::size_t root_count() const { return roots_; }
  std::size_t alive_count() const { return alive_; }
  /// Alive, or deleted in the current event (its piece still readable).
  bool Readable(NodeId id) const {
    return id >= 0 && static_cast<std::size_t>(id) < nodes_.size() &&
           nodes_[static_cast<std::size_t>(id)].readable;
  }

  /// Ids of all complete alive nodes, ascending.
  std::vector<NodeId> Leaves() const;
  /// Complete alive descendants of id (id itself if complete).
  void LeavesUnder(NodeId id, std::vector<NodeId>& out) const;

 private:
  NodeId Allocate();
  std::vector<Node> nodes_;
  std::vector<NodeId> free_;  ///< Reusable ids.
  /// Freed in the current event; a revived node's entry is overwritten with kNoNode (a hole
  /// ReleaseFreed skips) rather than erased, so no search and no shift.
  std::vector<NodeId> pending_;
  /// Per node id, the index of its latest entry in pending_ (valid only while that entry
  /// holds the id: the vector is never cleared).
  std::vector<std::size_t> pending_slot_;
  std::size_t roots_ = 0;
  std::size_t alive_ = 0;
};

template <class OnDecomposed>
void Hierarchy::DeleteDescendants(NodeId id, std::vector<NodeId>& removed_leaves,
                                  OnDecomposed&& on_decomposed) {
  std::vector<NodeId> stack((*this)[id].children);
  (*this)[id].children.clear();
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    Node& node = (*this)[n];
    if (node.state == NodeState::kDecomposed) {
      on_decomposed(n);
      stack.insert(stack.end(), node.children.begin(), node.children.end());
    } else {
      removed_leaves.push_back(n);
    }
    node.children.clear();
    node.alive = false;
    --alive_;
    pending_slot_[static_cast<std::size_t>(n)] = pending_.size();
    pending_.push_back(n);
  }
}

}  // namespace dfsr
