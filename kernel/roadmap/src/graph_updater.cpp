#include "dfsr/roadmap/graph_updater.hpp"

#include <algorithm>
#include <numeric>

namespace dfsr {

void GraphUpdater::Update(const GraphContext& ctx, std::span<const GraphStep> steps,
                          NavigationGraph& graph) {
  if (ctx.hierarchy == nullptr || ctx.root_adjacency == nullptr || ctx.doors == nullptr)
    throw Error("GraphUpdater::Update: incomplete context (call DynamicRoadmap::BuildGraph first)");
  for (const GraphStep& s : steps)
    for (NodeId id : s.added)
      if (!ctx.hierarchy->Readable(id))
        throw Error("GraphUpdater::Update: step adds a node that was freed before this update");
  DoUpdate(ctx, steps, graph);
}

void BuildGraphFromScratch(const GraphContext& ctx, NavigationGraph& graph) {
  const Hierarchy& h = *ctx.hierarchy;
  graph.Reset(h.root_count());
  const std::vector<NodeId> leaves = h.Leaves();
  for (NodeId id : leaves) graph.AddVertex(h, id);
  // Sweep along x: sort by lo.x, test each leaf against the ones whose x-range is still open.
  std::vector<NodeId> order = leaves;
  std::sort(order.begin(), order.end(), [&](NodeId a, NodeId b) {
    const double xa = h[a].piece.geometry.aabb.lo.x(), xb = h[b].piece.geometry.aabb.lo.x();
    return xa != xb ? xa < xb : a < b;
  });
  using Pair = DoorPair;
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Aabb& bi = h[order[i]].piece.geometry.aabb;
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      const Aabb& bj = h[order[j]].piece.geometry.aabb;
      if (bj.lo.x() > bi.hi.x()) break;
      if (bi.Overlaps(bj))
        pairs.push_back({std::min(order[i], order[j]), std::max(order[i], order[j])});
    }
  }
  // Edges in a canonical order, so the adjacency lists do not depend on the sweep.
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& x, const Pair& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  std::vector<GraphEdge> edges;
  std::vector<std::uint8_t> found;
  ctx.doors->ComputeMany(h, pairs, edges, found);
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (found[i]) graph.AddEdge(pairs[i].a, edges[i]);
}

std::vector<std::vector<NodeId>> RootAdjacency(const NavigationGraph& root_graph,
                                               std::size_t root_count) {
  std::vector<std::vector<NodeId>> adj(root_count);
  for (std::size_t r = 0; r < root_count; ++r) {
    const auto id = static_cast<NodeId>(r);
    if (!root_graph.HasVertex(id)) continue;
    for (const GraphEdge& e : root_graph.Neighbors(id)) adj[r].push_back(e.other);
    std::sort(adj[r].begin(), adj[r].end());
  }
  return adj;
}

}  // namespace dfsr
