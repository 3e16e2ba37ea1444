#include "dfsr/variants/prior_updater.hpp"

#include <algorithm>

namespace dfsr::variants {

std::string PriorUpdater::spec() const {
  return std::string("prior(skip_opposite=") + (skip_opposite_ ? "true" : "false") + ")";
}

void PriorUpdater::DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                            NavigationGraph& graph) {
  const Hierarchy& h = *ctx.hierarchy;
  GraphEdge e;
  for (const GraphStep& s : steps) {
    if (s.kind == GraphStep::Kind::kSplit) {
      // Pieces lie inside the parent: their neighbours are among its neighbours and siblings.
      const std::vector<NodeId> former = graph.RemoveVertex(s.node);
      for (std::size_t i = 0; i < s.added.size(); ++i) {
        const NodeId c = s.added[i];
        graph.AddVertex(h, c);
        for (NodeId a : former)
          if (ctx.doors->Compute(h, c, a, e)) graph.AddEdge(c, e);
        for (std::size_t j = 0; j < i; ++j) {
          const NodeId sib = s.added[j];
          // Opposite faces of one box bound disjoint slabs: no test needed.
          if (skip_opposite_ && (h[c].face ^ 1) == h[sib].face) continue;
          if (ctx.doors->Compute(h, c, sib, e)) graph.AddEdge(c, e);
        }
      }
      continue;
    }
    // Restore: a leaf meeting N lies under N's root or under a root adjacent to it.
    for (NodeId r : s.removed) graph.RemoveVertex(r);
    for (NodeId n : s.added) {
      const NodeId root = h[n].root;
      candidates_.clear();
      auto gather = [&](NodeId r) {
        for (NodeId a : graph.VerticesOfRoot(r)) candidates_.push_back(a);
      };
      gather(root);
      for (NodeId r : (*ctx.root_adjacency)[static_cast<std::size_t>(root)]) gather(r);
      graph.AddVertex(h, n);
      for (NodeId a : candidates_)
        if (ctx.doors->Compute(h, n, a, e)) graph.AddEdge(n, e);
    }
  }
}

}  // namespace dfsr::variants
