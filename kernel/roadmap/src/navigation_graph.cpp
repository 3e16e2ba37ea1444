#include "dfsr/roadmap/navigation_graph.hpp"

#include <algorithm>

namespace dfsr {

void NavigationGraph::Reset(std::size_t root_count) {
  adj_.clear();
  room_.clear();
  present_.clear();
  root_of_.clear();
  slot_in_root_.clear();
  by_root_.assign(root_count, {});
  vertices_ = 0;
  edges_ = 0;
}

void NavigationGraph::Grow(NodeId id) {
  const auto n = static_cast<std::size_t>(id) + 1;
  if (adj_.size() >= n) return;
  adj_.resize(n);
  room_.resize(n, Vec3::Zero());
  present_.resize(n, 0);
  root_of_.resize(n, kNoNode);
  slot_in_root_.resize(n, -1);
}

void NavigationGraph::AddVertex(const Hierarchy& h, NodeId id) {
  Grow(id);
  const auto i = static_cast<std::size_t>(id);
  if (present_[i]) throw Error("NavigationGraph::AddVertex: vertex already present");
  present_[i] = 1;
  adj_[i].clear();
  room_[i] = h[id].piece.geometry.centroid;
  const NodeId r = h[id].root;
  root_of_[i] = r;
  auto& list = by_root_[static_cast<std::size_t>(r)];
  slot_in_root_[i] = static_cast<int>(list.size());
  list.push_back(id);
  ++vertices_;
}

void NavigationGraph::RemoveVertex(NodeId id, std::vector<GraphEdge>* former_edges) {
  if (former_edges) former_edges->clear();
  if (!HasVertex(id)) return;
  const auto i = static_cast<std::size_t>(id);
  const GraphEdge* const edges = adj_[i].data();
  const std::size_t degree = adj_[i].size();
  if (former_edges) {
    // Sorted as (neighbour, position) keys, then gathered: cheaper than sorting the edges
    // themselves (neighbours are distinct, so the order is the same).
    sort_keys_.resize(degree);
    for (std::size_t k = 0; k < degree; ++k)
      sort_keys_[k] =
          (static_cast<std::uint64_t>(static_cast<std::uint32_t>(edges[k].other)) << 32) | k;
    std::sort(sort_keys_.begin(), sort_keys_.end());
    for (const std::uint64_t key : sort_keys_) former_edges->push_back(edges[key & 0xffffffffU]);
  }
  // Each back edge is removed as the former scan did (the last entry of the neighbour's list
  // moves into its place), found through its twin instead of a scan: in a simple graph the twin
  // is the only entry naming id, so every list keeps the order the scan left. No neighbour is
  // id, so edges stays valid.
  for (std::size_t k = 0; k < degree; ++k) {
    auto& back = adj_[static_cast<std::size_t>(edges[k].other)];
    const std::uint32_t at = edges[k].twin;
    const std::size_t last = back.size() - 1;
    if (at != last) {
      back[at] = back[last];
      // The moved entry's own twin now points at its new place.
      adj_[static_cast<std::size_t>(back[at].other)][back[at].twin].twin = at;
    }
    back.pop_back();
  }
  edges_ -= degree;
  adj_[i].clear();
  present_[i] = 0;
  auto& list = by_root_[static_cast<std::size_t>(root_of_[i])];
  const int slot = slot_in_root_[i];
  list[static_cast<std::size_t>(slot)] = list.back();
  slot_in_root_[static_cast<std::size_t>(list.back())] = slot;
  list.pop_back();
  --vertices_;
}

void NavigationGraph::AddEdgeGrowing(NodeId a, const GraphEdge& e) {
  const GraphEdge edge = e;  // e may be an entry of a list that moves.
  for (auto* list : {&adj_[static_cast<std::size_t>(a)], &adj_[static_cast<std::size_t>(e.other)]})
    if (list->size() == list->capacity())
      list->reserve(list->size() + std::max<std::size_t>(list->size(), 1));
  AddEdge(a, edge);
}

std::vector<NodeId> NavigationGraph::Vertices() const {
  std::vector<NodeId> out;
  for (std::size_t i = 0; i < present_.size(); ++i)
    if (present_[i]) out.push_back(static_cast<NodeId>(i));
  return out;
}

std::vector<NavigationGraph::EdgeRecord> NavigationGraph::EdgeList() const {
  std::vector<EdgeRecord> out;
  out.reserve(edges_);
  for (std::size_t i = 0; i < adj_.size(); ++i) {
    if (!present_[i]) continue;
    for (const GraphEdge& e : adj_[i])
      if (static_cast<NodeId>(i) < e.other)
        out.push_back({static_cast<NodeId>(i), e.other, e.door, e.width});
  }
  std::sort(out.begin(), out.end(), [](const EdgeRecord& x, const EdgeRecord& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  return out;
}

}  // namespace dfsr
