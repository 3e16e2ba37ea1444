#include "dfsr/roadmap/hierarchy.hpp"

#include <algorithm>
#include <optional>
#include <string>

namespace dfsr {

// Node is NodeFields and NodeArrays, nothing else, so that ResetKeepingStorage resets every
// field: a member of Node's own would lie after NodeArrays, whose last member (a vector) leaves
// no tail padding to hide it in, and one of NodeArrays' after the Piece (none either).
static_assert(sizeof(NodeArrays) == sizeof(Piece) + sizeof(std::vector<NodeId>),
              "NodeArrays has a member beyond the piece and the children: put it in NodeFields");
static_assert(sizeof(Node) == sizeof(NodeFields) + sizeof(NodeArrays),
              "Node has a member of its own: put it in NodeFields");

NodeId Hierarchy::Allocate() {
  ++alive_;
  if (!free_.empty()) {
    const NodeId id = free_.back();
    free_.pop_back();
    // The piece is a Piece{} already: a free id comes from ReleaseFreed, which resets it.
    Node& n = nodes_[static_cast<std::size_t>(id)];
    n.ResetKeepingStorage();
    n.readable = true;
    return id;
  }
  nodes_.emplace_back();
  nodes_.back().readable = true;
  pending_slot_.push_back(0);
  return static_cast<NodeId>(nodes_.size() - 1);
}

NodeId Hierarchy::AddRoot(Piece piece) {
  if (alive_ != roots_) throw Error("Hierarchy::AddRoot: roots must be added before any child");
  const NodeId id = Allocate();
  Node& n = (*this)[id];
  n.piece = std::move(piece);
  if (!n.piece.empty()) n.centroid_depth = CentroidDepth(n.piece);
  n.root = id;
  n.alive = true;
  ++roots_;
  return id;
}

NodeId Hierarchy::AddChild(NodeId parent, Piece&& piece, int face, const Halfspace& cut,
                           std::optional<double> centroid_depth) {
  const NodeId id = Allocate();
  Node& n = (*this)[id];
  const Node& p = (*this)[parent];
  n.piece = std::move(piece);
  n.parent = parent;
  n.root = p.root;
  n.depth = p.depth + 1;
  n.face = face;
  n.cut = cut;
  n.centroid_depth = centroid_depth;
  n.alive = true;
  (*this)[parent].children.push_back(id);
  return id;
}

void Hierarchy::Revive(NodeId id) {
  if (!Readable(id) || (*this)[id].alive || (*this)[id].state != NodeState::kComplete ||
      (*this)[id].parent == kNoNode || !(*this)[(*this)[id].parent].alive)
    throw Error("Hierarchy::Revive: node " + std::to_string(id) +
                " is not a leaf deleted in this event under an alive parent");
  // Deleted in this event, so it is pending: its latest entry leaves the list (a hole).
  const std::size_t slot = pending_slot_[static_cast<std::size_t>(id)];
  if (slot >= pending_.size() || pending_[slot] != id)
    throw Error("Hierarchy::Revive: node " + std::to_string(id) + " is not pending");
  pending_[slot] = kNoNode;
  Node& n = (*this)[id];
  n.alive = true;
  ++alive_;
  (*this)[n.parent].children.push_back(id);
}

void Hierarchy::ReleaseFreed() {
  // Recycle in descending order so the smallest ids are reused first: deterministic, and it
  // keeps the id range compact.
  for (NodeId id : pending_) {
    if (id == kNoNode) continue;  // Revived.
    // The piece's arrays go to the clips' pool: the next decompositions' pieces reuse them.
    RecyclePieceStorage(std::move(nodes_[static_cast<std::size_t>(id)].piece));
    nodes_[static_cast<std::size_t>(id)].piece = Piece{};
    nodes_[static_cast<std::size_t>(id)].readable = false;
    free_.push_back(id);
  }
  std::sort(free_.begin(), free_.end(), std::greater<>());
  pending_.clear();
}

std::vector<NodeId> Hierarchy::Leaves() const {
  std::vector<NodeId> out;
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].alive && nodes_[i].state == NodeState::kComplete)
      out.push_back(static_cast<NodeId>(i));
  return out;
}

void Hierarchy::LeavesUnder(NodeId id, std::vector<NodeId>& out) const {
  std::vector<NodeId> stack{id};
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    const Node& node = (*this)[n];
    if (node.state == NodeState::kComplete)
      out.push_back(n);
    else
      stack.insert(stack.end(), node.children.begin(), node.children.end());
  }
}

}  // namespace dfsr
