// Extension point: keeps the navigation graph equal to the graph of the current leaves.
#pragma once

#include <string>
#include <vector>

#include "dfsr/roadmap/door_builder.hpp"
#include "dfsr/roadmap/navigation_graph.hpp"
#include "dfsr/roadmap/seam_variant.hpp"

namespace dfsr {

/// One change of the leaf set, in the order the roadmap made them.
/// With RoadmapOptions::keep_unchanged_pieces a leaf that a restoration deletes and the next
/// decomposition of the same node makes again, bit for bit, is kept instead: it is in neither
/// list (it never leaves the graph), so between the two steps the graph holds the restored
/// node beside it. An updater links pieces to every present leaf they may meet, so that is fine.
struct GraphStep {
  enum class Kind : std::uint8_t {
    kSplit,    ///< Leaf `node` decomposed: removed = {node}, added = its new children.
    kRestore,  ///< Node `node` restored: removed = the leaves under it, added = {node}.
  };
  Kind kind = Kind::kSplit;
  NodeId node = kNoNode;
  std::vector<NodeId> removed;
  std::vector<NodeId> added;
};

/// What a graph updater may read: the hierarchy, the static adjacency of the roots (which
/// never changes: roots are never modified), and the shared door builder.
struct GraphContext {
  const Hierarchy* hierarchy = nullptr;
  /// root_adjacency[r]: roots adjacent to root r (ascending, without r).
  const std::vector<std::vector<NodeId>>* root_adjacency = nullptr;
  DoorBuilder* doors = nullptr;
  /// root_edges[r]: the edges of root r in the graph of the roots (ascending `other`). A door
  /// between two roots never changes, so an updater may reuse these instead of door LPs; they
  /// are bit-identical to what `doors` computes. May be null (then nothing is reused).
  const std::vector<std::vector<GraphEdge>>* root_edges = nullptr;
  /// An updater may give a leaf that a later step of the same update removes candidate edges
  /// without door LPs (RoadmapOptions::skip_transient_lps); false: door LPs for those too.
  bool skip_transient_lps = true;
  /// With skip_transient_lps: those candidate edges by the AABB test alone
  /// (DoorBuilder::AabbsMayMeet; RoadmapOptions::transient_aabb_filter); false: MayBeAdjacent.
  bool transient_aabb_filter = true;
  /// An updater that skips pairs of pieces cut by opposite faces of one obstacle's box (they
  /// lie in disjoint slabs) may skip them whatever their parents
  /// (RoadmapOptions::opposite_any_parent); false: siblings only, as the paper states it.
  bool opposite_any_parent = true;
};

/// Contract (tested for every registered updater against `rebuild`): after Update(steps),
/// the graph has exactly the current leaves as vertices and exactly the edges
/// DoorBuilder::Compute finds between them.
class GraphUpdater : public SeamVariant {
 public:
  virtual ~GraphUpdater() = default;
  GraphUpdater() = default;
  GraphUpdater(const GraphUpdater&) = delete;
  GraphUpdater& operator=(const GraphUpdater&) = delete;

  /// Applies the steps in order. Steps must describe the hierarchy's changes since the last
  /// update; every id in `added` must be readable (alive, or deleted by a later step).
  void Update(const GraphContext& ctx, std::span<const GraphStep> steps, NavigationGraph& graph);

 protected:
  virtual void DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                        NavigationGraph& graph) = 0;
};

/// The whole graph of the current leaves from scratch (all AABB-overlapping pairs by a sweep
/// along x, then the door LP). The oracle, and the initial build of every updater.
void BuildGraphFromScratch(const GraphContext& ctx, NavigationGraph& graph);

/// Root adjacency from the graph of the roots alone (all roots complete).
std::vector<std::vector<NodeId>> RootAdjacency(const NavigationGraph& root_graph,
                                               std::size_t root_count);

}  // namespace dfsr
