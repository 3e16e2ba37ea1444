#include "dfsr/variants/prior_updater.hpp"

#include <algorithm>
#include <limits>

namespace dfsr::variants {

const GraphEdge* PriorUpdater::Reusable(const Hierarchy& h, NodeId c, const GraphEdge& former) {
  if (former.candidate() || h[c].face < 0) return nullptr;
  // The ball B(door, width) lies in the piece's cut half-space: n·door + width <= d.
  return h[c].cut.SignedDistance(former.door) + former.width <= 0.0 ? &former : nullptr;
}

bool PriorUpdater::LinkRoots(const GraphContext& ctx, NodeId n, NodeId a,
                             NavigationGraph& g) const {
  const Hierarchy& h = *ctx.hierarchy;
  if (!reuse_doors_ || ctx.root_edges == nullptr || h[n].parent != kNoNode ||
      h[a].parent != kNoNode)
    return false;
  const auto& edges = (*ctx.root_edges)[static_cast<std::size_t>(n)];
  const auto it = std::lower_bound(edges.begin(), edges.end(), a,
                                   [](const GraphEdge& e, NodeId id) { return e.other < id; });
  // Absent from the root graph: the roots are not adjacent (their door never changes).
  if (it != edges.end() && it->other == a) g.AddEdge(n, *it);
  return true;
}

void PriorUpdater::Link(const GraphContext& ctx, NodeId c, NodeId a, std::size_t step,
                        NavigationGraph& g, NodeId via) {
  const Hierarchy& h = *ctx.hierarchy;
  if (Transient(c, step) || Transient(a, step)) {
    // Removed later in this update, so a later step reads the edge: it is made now. Without
    // the shortcut by its door LP (the paper's way), with it as a candidate edge, enough to
    // carry the relation on.
    if (!ctx.skip_transient_lps) {
      GraphEdge e;
      if (ctx.doors->Compute(h, c, a, e)) g.AddEdge(c, e);
      return;
    }
    // An edge to a leaf that only a restore step removes is never read (see unread_).
    if (Unread(c, step) || Unread(a, step)) return;
    // The AABB test alone is cheaper; the extra candidates cost the splits' batches LPs.
    if (ctx.transient_aabb_filter ? ctx.doors->AabbsMayMeet(h, c, a)
                                  : ctx.doors->MayBeAdjacent(h, c, a)) {
      GraphEdge e;
      e.other = a;
      e.width = -1.0;
      e.door = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
      e.cost = std::numeric_limits<double>::infinity();
      g.AddEdge(c, e);
    }
    return;
  }
  if (skip_opposite_) {
    // Pieces of the same obstacle's cut on opposite faces of its box lie in disjoint slabs.
    // The paper skips siblings (pieces of one polyhedron); pieces of different
    // parents only with dfsr's opposite_any_parent.
    const Node& nc = h[c];
    const Node& na = h[a];
    if (nc.face >= 0 && na.face >= 0 && (nc.face ^ 1) == na.face && h[nc.parent].cut_by >= 0 &&
        h[nc.parent].cut_by == h[na.parent].cut_by &&
        (ctx.opposite_any_parent || nc.parent == na.parent))
      return;
  }
  // Both survive this update, so no later step reads their edge: its LP can wait for the
  // end of the update, where all of them run at once (on several threads if so configured).
  pending_.push_back({c, a, via});
}

void PriorUpdater::DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                            NavigationGraph& graph) {
  const Hierarchy& h = *ctx.hierarchy;
  pending_.clear();
  // Only the ids the last update marked are cleared: the update costs its steps, not the
  // hierarchy's capacity.
  for (NodeId r : marked_) {
    removed_at_[static_cast<std::size_t>(r)] = -1;
    unread_[static_cast<std::size_t>(r)] = 0;
  }
  marked_.clear();
  if (removed_at_.size() < h.capacity()) {
    removed_at_.resize(h.capacity(), -1);
    unread_.resize(h.capacity(), 0);
  }
  for (std::size_t i = 0; i < steps.size(); ++i)
    for (NodeId r : steps[i].removed) {
      removed_at_[static_cast<std::size_t>(r)] = static_cast<long>(i);
      std::uint8_t& u = unread_[static_cast<std::size_t>(r)];
      // 2: not only by a restore.
      u = u == 0 && steps[i].kind == GraphStep::Kind::kRestore ? 1 : 2;
      marked_.push_back(r);
    }

  for (std::size_t i = 0; i < steps.size(); ++i) {
    const GraphStep& s = steps[i];
    if (s.kind == GraphStep::Kind::kSplit) {
      // Pieces lie inside the parent: their neighbours are among its neighbours and siblings.
      graph.RemoveVertex(s.node, &former_);
      for (NodeId c : s.added) graph.AddVertex(h, c);
      // Neighbour by neighbour, so the pieces' door LPs with one neighbour come together and
      // share the parent's trimmed rows (DoorPair::via).
      for (const GraphEdge& f : former_) {
        for (NodeId c : s.added) {
          const GraphEdge* reuse = reuse_doors_ && !Transient(c, i) && !Transient(f.other, i)
                                       ? Reusable(h, c, f)
                                       : nullptr;
          if (reuse == nullptr) {
            Link(ctx, c, f.other, i, graph, s.node);
            continue;
          }
          GraphEdge e = *reuse;
          const Vec3& rc = h[c].piece.geometry.centroid;
          const Vec3& ra = h[f.other].piece.geometry.centroid;
          e.cost = (rc - e.door).norm() + (e.door - ra).norm();
          graph.AddEdge(c, e);
        }
      }
      for (std::size_t k = 0; k < s.added.size(); ++k)
        for (std::size_t j = 0; j < k; ++j) Link(ctx, s.added[k], s.added[j], i, graph);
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
        if (!LinkRoots(ctx, n, a, graph)) Link(ctx, n, a, i, graph);
    }
  }
  ctx.doors->ComputeMany(h, pending_, edges_, found_);
  for (std::size_t i = 0; i < pending_.size(); ++i)
    if (found_[i]) graph.AddEdge(pending_[i].a, edges_[i]);
}

}  // namespace dfsr::variants
