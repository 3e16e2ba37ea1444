// Graph updater "prior": the paper's prior knowledge.
// - Split of P into pieces: a piece can only meet P's former neighbours (it lies in P) and its
//   siblings; siblings cut by opposite faces of one box are disjoint and never tested (the
//   paper's "C1 and C3, C2 and C4 [...] are naturally disjoint"; skip_opposite).
// - Restore of N (a descendant of root R): N can only meet leaves under R or under the roots
//   adjacent to R, a static adjacency computed once (roots never change). The paper re-links
//   through the neighbours of the replaced leaves; that misses a neighbour whose overlap with N
//   lay inside the departed box, so dfsr uses the static root adjacency, which is exact.
// - Beyond the paper: pieces cut by opposite faces of one obstacle's box are disjoint whatever
//   their parents (GraphContext::opposite_any_parent, the switch opposite_any_parent; off:
//   siblings only); and a leaf that a later step of the same update removes (a node restored,
//   then decomposed again) gets candidate edges from the exact pre-filter instead of door LPs:
//   its pieces are tested against the candidates, so the result is the same, with fewer LPs
//   (GraphContext::skip_transient_lps; off, the switch skip_transient_lps: door LPs for it too).
// - Beyond the paper, door reuse (reuse_doors): a piece Q = P ∩ h keeps P's door to a neighbour
//   when that door's ball lies in h (it is then a largest ball of Q's intersection too: the
//   intersection only shrank, and the ball is still in it), and a restored root takes its
//   edges to root leaves from the static root graph. Both are exact; a reused door is a valid
//   Chebyshev centre, not necessarily the one an LP would pick (see CompareGraphs).
// - Beyond the paper, with door reuse and GraphContext::former_piece_doors: a restored node
//   cut again in the same update (a moving obstacle) gets pieces that replace its former
//   leaves. A piece Q = P ∩ h whose former leaf Q' of the same parent and face had the same
//   cutting normal and an offset no smaller lies in Q'. For a pair Q, A of surviving leaves
//   with former leaves Q' ⊇ Q and A' ⊇ A (a leaf that did not change is its own former leaf)
//   Q ∩ A ⊆ Q' ∩ A', so: Q' and A' not adjacent at the start of the update -> neither are Q
//   and A; their door's ball inside Q and A (the cutting rows: the rest are Q''s and A''s) ->
//   it is a largest ball of Q ∩ A. Either way no door LP; exact as reuse_doors.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "dfsr/roadmap/graph_updater.hpp"

namespace dfsr::variants {

class PriorUpdater final : public GraphUpdater {
 public:
  explicit PriorUpdater(bool skip_opposite = true, bool reuse_doors = true)
      : skip_opposite_(skip_opposite), reuse_doors_(reuse_doors) {}

 protected:
  void DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                NavigationGraph& graph) override;

 private:
  /// via: c is a piece of via, which was adjacent to a (DoorPair::via); kNoNode if not known.
  void Link(const GraphContext& ctx, NodeId c, NodeId a, std::size_t step, NavigationGraph& g,
            NodeId via = kNoNode);
  /// A leaf that was in the graph when the update started and is still in it.
  bool Unchanged(NodeId id) const { return !added_[static_cast<std::size_t>(id)]; }
  /// Keeps the edges of a restored node's direct leaf child removed from the graph in a
  /// restoration step, for the pieces that replace it (former_piece_doors).
  void RememberFormer(NodeId node, NodeId leaf, NavigationGraph& g);
  /// The leaf a surviving leaf replaces and lies in (itself if unchanged); kNoNode if none.
  NodeId FormerOf(const Hierarchy& h, NodeId id) const;
  /// Decides c-a from their former leaves where exact (edge added, or not adjacent): true.
  bool DecideFromFormer(const Hierarchy& h, NodeId c, NodeId a, NavigationGraph& g);
  bool Transient(NodeId id, std::size_t step) const {
    return removed_at_[static_cast<std::size_t>(id)] > static_cast<long>(step);
  }
  /// The former edge of the split node to a, if reusable for piece c; else null.
  static const GraphEdge* Reusable(const Hierarchy& h, NodeId c, const GraphEdge& former);
  /// Links a restored root n to root leaf a from the root graph; false if n is not a root.
  bool LinkRoots(const GraphContext& ctx, NodeId n, NodeId a, NavigationGraph& g) const;
  bool skip_opposite_;
  bool reuse_doors_;
  bool former_active_ = false;  ///< reuse_doors and GraphContext::former_piece_doors.
  std::vector<GraphEdge> former_;
  std::vector<NodeId> candidates_;
  std::vector<long> removed_at_;     ///< Last step of the current update that removes each id.
  std::vector<std::uint8_t> added_;  ///< Added by a step of the current update.
  /// Former leaves (RememberFormer): their edges, as the graph held them, in former_edges_.
  struct Former {
    NodeId leaf;
    std::size_t begin, end;
  };
  std::vector<Former> formers_;
  std::vector<GraphEdge> former_edges_;
  std::vector<int> former_at_;  ///< Index in formers_ by leaf id, -1 if none.
  /// By restored node: its former leaf children in formers_ (first index, count).
  std::vector<std::pair<int, int>> formers_of_;
  std::vector<DoorPair> pending_;  ///< Pairs whose door LP runs at the end of the update.
  std::vector<GraphEdge> edges_;
  std::vector<std::uint8_t> found_;
};

}  // namespace dfsr::variants
