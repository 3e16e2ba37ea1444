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
//   With candidate edges, none is made to a leaf that only a later restore step removes:
//   only a split reads a removed leaf's edges, so nothing would read it (the same graph).
// - Beyond the paper, door reuse (reuse_doors): a piece Q = P ∩ h keeps P's door to a neighbour
//   when that door's ball lies in h (it is then a largest ball of Q's intersection too: the
//   intersection only shrank, and the ball is still in it), and a restored root takes its
//   edges to root leaves from the static root graph. Both are exact; a reused door is a valid
//   Chebyshev centre, not necessarily the one an LP would pick (see CompareGraphs).
#pragma once

#include <vector>

#include "dfsr/roadmap/graph_updater.hpp"

namespace dfsr::variants {

class PriorUpdater final : public GraphUpdater {
 public:
  /// skip_unread = false makes the candidate edges that no step reads too (for the test that
  /// skipping them changes nothing).
  explicit PriorUpdater(bool skip_opposite = true, bool reuse_doors = true, bool skip_unread = true)
      : skip_opposite_(skip_opposite), reuse_doors_(reuse_doors), skip_unread_(skip_unread) {}

 protected:
  void DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                NavigationGraph& graph) override;

 private:
  /// via: c is a piece of via, which was adjacent to a (DoorPair::via); kNoNode if not known.
  void Link(const GraphContext& ctx, NodeId c, NodeId a, std::size_t step, NavigationGraph& g,
            NodeId via = kNoNode);
  bool Transient(NodeId id, std::size_t step) const {
    return removed_at_[static_cast<std::size_t>(id)] > static_cast<long>(step);
  }
  /// Whether a later step of this update removes id, and only a restore step does: its edges
  /// are then never read (only a split reads a removed leaf's edges, to link its pieces).
  bool Unread(NodeId id, std::size_t step) const {
    return skip_unread_ && Transient(id, step) && unread_[static_cast<std::size_t>(id)] == 1;
  }
  /// The former edge of the split node to a, if reusable for piece c; else null.
  static const GraphEdge* Reusable(const Hierarchy& h, NodeId c, const GraphEdge& former);
  /// Links a restored root n to root leaf a from the root graph; false if n is not a root.
  bool LinkRoots(const GraphContext& ctx, NodeId n, NodeId a, NavigationGraph& g) const;
  bool skip_opposite_;
  bool reuse_doors_;
  bool skip_unread_;
  std::vector<GraphEdge> former_;
  std::vector<NodeId> candidates_;
  std::vector<long> removed_at_;      ///< Last step of the current update that removes each id.
  std::vector<std::uint8_t> unread_;  ///< 1: removed once in this update, by a restore step.
  std::vector<NodeId> marked_;        ///< The ids whose removed_at_ / unread_ the update set.
  std::vector<DoorPair> pending_;     ///< Pairs whose door LP runs at the end of the update.
  std::vector<GraphEdge> edges_;
  std::vector<std::uint8_t> found_;
};

}  // namespace dfsr::variants
