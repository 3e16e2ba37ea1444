#include "dfsr/variants/local_updater.hpp"

#include <vector>

namespace dfsr::variants {

void LocalUpdater::DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                            NavigationGraph& graph) {
  const Hierarchy& h = *ctx.hierarchy;
  std::vector<GraphEdge> found;
  GraphEdge e;
  for (const GraphStep& s : steps) {
    for (NodeId r : s.removed) graph.RemoveVertex(r);
    for (NodeId c : s.added) {
      const Aabb& box = h[c].piece.geometry.aabb;
      found.clear();
      // Scan every present vertex (grouped by root); c joins the graph after the scan, so
      // later new leaves of the same step are tested against it.
      for (std::size_t r = 0; r < h.root_count(); ++r)
        for (NodeId a : graph.VerticesOfRoot(static_cast<NodeId>(r)))
          if (box.Overlaps(h[a].piece.geometry.aabb) && ctx.doors->Compute(h, c, a, e))
            found.push_back(e);
      graph.AddVertex(h, c);
      for (const GraphEdge& f : found) graph.AddEdge(c, f);
    }
  }
}

}  // namespace dfsr::variants
