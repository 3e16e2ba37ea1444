// Graph updater "prior": the paper's prior knowledge.
// - Split of P into pieces: a piece can only meet P's former neighbours (it lies in P) and its
//   siblings; pieces cut by opposite faces of one box are disjoint and never tested.
// - Restore of N (a descendant of root R): N can only meet leaves under R or under the roots
//   adjacent to R, a static adjacency computed once (roots never change). The paper re-links
//   through the neighbours of the replaced leaves; that misses a neighbour whose overlap with N
//   lay inside the departed box, so dfsr uses the static root adjacency, which is exact.
// - Beyond the paper: pieces cut by opposite faces of one obstacle's box are disjoint whatever
//   their parents; and a leaf that a later step of the same update removes (a node restored,
//   then decomposed again) gets candidate edges from the exact pre-filter instead of door LPs:
//   its pieces are tested against the candidates, so the result is the same, with fewer LPs.
#pragma once

#include <vector>

#include "dfsr/roadmap/graph_updater.hpp"

namespace dfsr::variants {

class PriorUpdater final : public GraphUpdater {
 public:
  explicit PriorUpdater(bool skip_opposite = true) : skip_opposite_(skip_opposite) {}
  std::string spec() const override;

 protected:
  void DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                NavigationGraph& graph) override;

 private:
  void Link(const GraphContext& ctx, NodeId c, NodeId a, std::size_t step, NavigationGraph& g);
  bool Transient(NodeId id, std::size_t step) const {
    return removed_at_[static_cast<std::size_t>(id)] > static_cast<long>(step);
  }
  bool skip_opposite_;
  std::vector<NodeId> candidates_;
  std::vector<long> removed_at_;  ///< Last step of the current update that removes each id.
};

}  // namespace dfsr::variants
