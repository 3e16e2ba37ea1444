// The navigation graph: vertices are leaf polytopes ("rooms", at their centroids), edges join
// leaves whose intersection holds a ball of radius >= edge_epsilon; the edge's "door" is the
// centre of that ball. Edge cost: |room_a - door| + |door - room_b|.
#pragma once

#include <span>
#include <vector>

#include <memory>
#include <utility>

#include "dfsr/geometry/lp.hpp"
#include "dfsr/roadmap/door_point.hpp"
#include "dfsr/roadmap/hierarchy.hpp"
#include "dfsr/roadmap/worker_pool.hpp"

namespace dfsr {

struct GraphEdge {
  NodeId other = kNoNode;
  Vec3 door = Vec3::Zero();
  double width = 0.0;  ///< Chebyshev radius of the intersection (m); < 0: a candidate edge.
  double cost = 0.0;   ///< m.
  /// A candidate edge: the pair may be adjacent (no LP was run). Updaters use them between
  /// leaves that a later step of the same update removes; none is left after an update.
  bool candidate() const { return width < 0.0; }
};

struct DoorOptions {
  /// Two leaves are adjacent when their intersection holds a ball of this radius (m). Small
  /// against the 0.2 m voxels, large against float noise, and it makes adjacency robust.
  double edge_epsilon = 1e-3;
  /// Where the door goes (the `door` seam); null: the largest ball's centre, the paper's door.
  std::shared_ptr<const DoorPoint> point;
  /// After the initial graph, answer from the root graph where that is exact (see
  /// DoorBuilder::UseRootGraph): no LP for leaves of non-adjacent roots, nor where the roots'
  /// door ball lies in both leaves. false: every door by its own LP (the paper's way).
  bool root_graph = true;
  /// Threads for DoorBuilder::ComputeMany (the caller included; 0 = all cores). Each pair's
  /// door is the same for any count: its LP depends only on the pair.
  int threads = 1;
};

/// A pair of leaves whose door is wanted (ComputeMany). With `via`: a is a piece of `via` (a
/// = via ∩ a's cut half-space; a's rows are via's, less those made redundant, plus the cut).
/// The row scan that trims the LP is then done once for via against b and serves all of via's
/// pieces: a row of via that contains b is a row of a that contains b.
struct DoorPair {
  NodeId a = kNoNode, b = kNoNode;
  NodeId via = kNoNode;
};

/// Computes the edge of a pair deterministically: a pair asked the same way (with the same
/// DoorPair::via, or none) gives bit-identical doors whichever updater asks (rows of the lower
/// id first, or the piece's then the other's with via; the LP's Rng seeded from the ids). With
/// and without via the intersection is the same, so the width agrees to the LP's accuracy; the
/// centre may be another largest-ball centre (CompareGraphs accepts it).
class DoorBuilder {
 public:
  /// Throws dfsr::Error for negative options.threads.
  explicit DoorBuilder(DoorOptions options = {});
  ~DoorBuilder();
  DoorBuilder(const DoorBuilder&) = delete;
  DoorBuilder& operator=(const DoorBuilder&) = delete;
  /// True and fills `edge` (other = b) if a and b are adjacent.
  bool Compute(const Hierarchy& h, NodeId a, NodeId b, GraphEdge& edge);
  /// Compute for every pair, on options.threads threads: found[i] = 1 and edges[i] filled if
  /// pairs[i] is adjacent. The same edges as Compute pair by pair, for any thread count.
  void ComputeMany(const Hierarchy& h, std::span<const DoorPair> pairs,
                   std::vector<GraphEdge>& edges, std::vector<std::uint8_t>& found);
  /// False only if a and b are certainly not adjacent (an AABB gap, or a face of either
  /// that leaves no room for a ball of radius edge_epsilon). No LP; Compute starts with it.
  bool MayBeAdjacent(const Hierarchy& h, NodeId a, NodeId b) const;
  const DoorOptions& options() const { return options_; }
  /// From now on, answer from the graph of the roots where it decides exactly (null: never).
  /// Leaves a ⊆ R and b ⊆ S lie in R ∩ S, so: if R and S (R != S) are not adjacent, neither
  /// are a and b; and if the ball of R and S's door lies in both a and b, it is a largest
  /// ball of a ∩ b (no LP). root_edges[r] must be ascending by `other` and outlive this.
  void UseRootGraph(const std::vector<std::vector<GraphEdge>>* root_edges) {
    root_edges_ = root_edges;
  }
  /// Work counters since construction: pairs asked about, door LPs solved, doors found, and
  /// pairs the root graph decided (no LP).
  struct Counters {
    std::size_t pairs = 0;
    std::size_t lp_calls = 0;
    std::size_t doors = 0;
    std::size_t from_roots = 0;
  };
  Counters counters() const;

 private:
  /// One thread's buffers (reused: no allocation when warm) and counters.
  struct alignas(64) Scratch {  // Own cache lines: threads write their counters.
    LpWorkspace ws;
    std::vector<Halfspace> rows;     ///< The door LP's rows.
    std::vector<std::uint8_t> cuts;  ///< Rows of the trimmed piece that cut the other.
    /// The row scan of the last (via, b) (DoorPair::via), reused by via's other pieces: which
    /// side was trimmed and which of its rows cut the other side.
    NodeId via = kNoNode, via_other = kNoNode;
    bool via_adjacent = false;
    bool via_trimmed_via = false;
    std::vector<std::uint8_t> via_cuts;
    Counters counters;
  };
  bool ComputeWith(Scratch& s, const Hierarchy& h, NodeId a, NodeId b, NodeId via,
                   GraphEdge& edge) const;
  bool Finish(const Hierarchy& h, NodeId a, NodeId b, const ChebyshevBall& ball,
              GraphEdge& edge) const;
  DoorOptions options_;
  std::vector<Scratch> scratch_;      ///< One per thread; [0] serves Compute.
  std::unique_ptr<WorkerPool> pool_;  ///< Null with one thread.
  const std::vector<std::vector<GraphEdge>>* root_edges_ = nullptr;
};

class NavigationGraph {
 public:
  void Reset(std::size_t root_count);
  void AddVertex(const Hierarchy& h, NodeId id);
  /// Removes the vertex and its edges; returns its former neighbours (ascending). With
  /// `former_edges`, also the edges themselves (in the same order).
  std::vector<NodeId> RemoveVertex(NodeId id, std::vector<GraphEdge>* former_edges = nullptr);
  /// Adds the edge a-b (both directions) from edge = Compute(a, b).
  void AddEdge(NodeId a, const GraphEdge& edge_from_a);

  bool HasVertex(NodeId id) const {
    return static_cast<std::size_t>(id) < present_.size() && present_[static_cast<std::size_t>(id)];
  }
  std::span<const GraphEdge> Neighbors(NodeId id) const {
    return adj_[static_cast<std::size_t>(id)];
  }
  const Vec3& Room(NodeId id) const { return room_[static_cast<std::size_t>(id)]; }
  /// Vertices that descend from root r (any order).
  std::span<const NodeId> VerticesOfRoot(NodeId r) const {
    return by_root_[static_cast<std::size_t>(r)];
  }
  std::size_t vertex_count() const { return vertices_; }
  std::size_t edge_count() const { return edges_; }
  std::vector<NodeId> Vertices() const;

  /// Sorted edge list (a < b) with doors, for comparisons.
  struct EdgeRecord {
    NodeId a, b;
    Vec3 door;
    double width;
  };
  std::vector<EdgeRecord> EdgeList() const;

 private:
  void Grow(NodeId id);
  std::vector<std::vector<GraphEdge>> adj_;
  std::vector<Vec3> room_;
  std::vector<std::uint8_t> present_;
  std::vector<NodeId> root_of_;
  std::vector<int> slot_in_root_;
  std::vector<std::vector<NodeId>> by_root_;
  std::size_t vertices_ = 0;
  std::size_t edges_ = 0;
};

/// Difference between two graphs (the oracle's verdict); empty() means equal.
struct GraphDiff {
  std::size_t missing_vertices = 0, extra_vertices = 0;
  std::size_t missing_edges = 0, extra_edges = 0, door_mismatches = 0;
  bool empty() const {
    return missing_vertices + extra_vertices + missing_edges + extra_edges + door_mismatches == 0;
  }
};
/// Doors compare as points (within door_tol). With `hierarchy`, a door of `actual` also passes
/// when it is another centre of a largest ball: the widths agree within 1e-7 (the LP's
/// accuracy) and the ball
/// lies in both pieces within door_tol. (A Chebyshev centre need not be unique; updaters that
/// reuse doors may hold a different, equally valid one.)
GraphDiff CompareGraphs(const NavigationGraph& expected, const NavigationGraph& actual,
                        double door_tol = 1e-9, const Hierarchy* hierarchy = nullptr);

}  // namespace dfsr
