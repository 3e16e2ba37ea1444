// The dynamic free-space roadmap: Algorithms 2 (decomposition) and 3 (restoration) of the
// paper over a fixed set of root polytopes, with a navigation graph kept up to date by a
// pluggable updater.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/roadmap/graph_updater.hpp"
#include "dfsr/roadmap/hierarchy.hpp"
#include "dfsr/roadmap/redundancy_check.hpp"
#include "dfsr/roadmap/stabbing_index.hpp"
#include "dfsr/roadmap/stabbing_query.hpp"

namespace dfsr {

/// IsGoodPoly for decomposition pieces.
struct PieceCriteria {
  /// Minimum volume (m^3): 1/8 of a 0.2 m voxel; smaller slivers carry no useful space.
  double min_volume = 1e-3;
  /// Minimum Chebyshev radius (m): thinner pieces cannot hold a door of useful width.
  double min_radius = 0.02;
};

struct RoadmapOptions {
  /// Dynamic boxes are inflated by this (m): the robot radius of the c-space.
  double robot_radius = 0.2;
  PieceCriteria pieces;
  DoorOptions doors;
  /// How the stabbing index is asked (the `query` seam); null: one box query with the inflated
  /// box's AABB (exact).
  std::shared_ptr<const StabbingQuery> query;
  /// A polytope meets a box when their intersection holds a ball of this radius (m); pieces
  /// touching the box along a face (radius 0) do not meet it.
  double meet_tolerance = 1e-7;
  // dfsr's shortcuts of the decomposition (each exact: off, the same roadmap; the switch table,
  // bench/switches.hpp, names them). The paper states an LP per test and none of these.
  /// The meet and piece-size LPs by the active-set method; false: Seidel's algorithm alone.
  bool active_set_lp = true;
  /// Certificates that settle the meet test (a separating face; a ball at the box's centre
  /// inside both) and the piece-size test (the ball at the centroid) without an LP; false:
  /// every test by its LP.
  bool lp_certificates = true;
  /// A piece by clipping the parent's cached geometry by one plane; false: by a fresh vertex
  /// enumeration of the piece's rows (ComputeGeometry).
  bool clip_pieces = true;
  /// A leaf that a later step of the same update removes gets candidate edges from the exact
  /// pre-filter, not door LPs (GraphContext::skip_transient_lps; the prior updater uses it).
  bool skip_transient_lps = true;
  /// With skip_transient_lps: a transient leaf's candidate edges by the AABB test alone (no
  /// separating-face scan), cheaper than the exact pre-filter; more candidates reach the
  /// splits' door batches, whose LPs reject them, so the same edges, but their warm memory and
  /// hence the largest-ball centres of later doors differ (GraphContext::transient_aabb_filter).
  /// False: the exact pre-filter (DoorBuilder::MayBeAdjacent).
  bool transient_aabb_filter = true;
  /// Pieces cut by opposite faces of one obstacle's box are known disjoint whatever their
  /// parents (GraphContext::opposite_any_parent); false: only siblings, as the paper states
  /// it ("C1 and C3, C2 and C4 [...] are naturally disjoint": pieces of one polyhedron).
  bool opposite_any_parent = true;
  /// When a node restored in this update is decomposed again before the update, a piece whose
  /// parent and cutting half-space are bit-identical to one of the node's former leaves (a box
  /// translated along one of its axes leaves the planes of the faces parallel to the motion
  /// where they were) is that former leaf: it keeps its id and its edges to leaves that did not
  /// change, and needs no clip and no door LPs. The leaves are the same polytopes either way;
  /// the hierarchy's ids and the step list differ. False: every piece is a new node (the
  /// paper's decomposition, which deletes a restored node's pieces and cuts new ones).
  bool keep_unchanged_pieces = true;
};

/// Counters of the last call, for reports and tests.
struct EventCounters {
  std::size_t candidates = 0;  ///< Roots returned by the stabbing index.
  std::size_t decomposed = 0;  ///< Leaves decomposed.
  std::size_t pieces_kept = 0;
  std::size_t pieces_dropped = 0;  ///< Not good or redundant.
  /// Of pieces_kept, former leaves kept as they were (RoadmapOptions::keep_unchanged_pieces).
  std::size_t pieces_unchanged = 0;
  std::size_t restored = 0;  ///< Nodes restored.
};

class DynamicRoadmap {
 public:
  /// Takes the roots (Algorithm 1's polytopes, bounded and non-empty) and the seams. The seams
  /// must be a combination their declared capabilities allow (variants::RequireCompatible, which
  /// the scenario runner, matrices and the CLI call before any work): e.g. a points query needs
  /// an index with point queries, prior(reuse_doors=true) needs largest-ball doors.
  DynamicRoadmap(std::vector<Piece> roots, std::unique_ptr<StabbingIndex> stabbing,
                 std::unique_ptr<RedundancyCheck> redundancy, std::unique_ptr<GraphUpdater> updater,
                 RoadmapOptions options = {});
  ~DynamicRoadmap();
  DynamicRoadmap(const DynamicRoadmap&) = delete;
  DynamicRoadmap& operator=(const DynamicRoadmap&) = delete;

  /// Builds the initial navigation graph (all roots) and the static root adjacency.
  void BuildGraph();

  /// Registers a dynamic obstacle (not yet placed); returns its id.
  int AddObstacle();
  /// Algorithm 2: the obstacle takes `pose` (inflated here by robot_radius) and every leaf
  /// meeting it is decomposed. The obstacle must not be placed. Throws dfsr::Error on a bad
  /// pose (non-finite, degenerate). Returns the number of leaves decomposed.
  std::size_t Place(int obstacle, const Obb& pose);
  /// Algorithm 3: every node the obstacle decomposed is restored, then decomposed again by
  /// every other placed obstacle that meets it. The obstacle is no longer placed. Returns the
  /// number of nodes restored.
  std::size_t Restore(int obstacle);
  /// Algorithm 3 for several obstacles at once (a tick's movers, before they are placed
  /// again): all of them are withdrawn first, so a node restored for one is decomposed again
  /// only by the obstacles that stay, not by another leaving box. A node that several movers
  /// cut is then rebuilt once per tick, not once per mover. Returns the nodes restored.
  std::size_t Restore(std::span<const int> obstacles);
  /// Applies the pending leaf changes to the graph (the graph-update event), then recycles the
  /// ids of removed nodes.
  void UpdateGraph();
  bool HasPendingChanges() const { return !steps_.empty(); }
  /// Empties the door builder's warm-start memory, as BuildGraph leaves it: with every
  /// obstacle restored, the roadmap is then in its initial state (a new flight on a reused
  /// roadmap does not depend on the LPs of earlier ones).
  void ForgetWarmStarts() { doors_.ForgetWarmStarts(); }

  const Hierarchy& hierarchy() const { return hierarchy_; }
  const NavigationGraph& graph() const { return graph_; }
  const RoadmapOptions& options() const { return options_; }
  const EventCounters& last_counters() const { return counters_; }
  std::size_t obstacle_count() const { return obstacles_.size(); }
  /// The inflated box of a placed obstacle.
  const std::optional<Obb>& InflatedPose(int obstacle) const;
  const std::vector<std::vector<NodeId>>& root_adjacency() const { return root_adjacency_; }
  GraphContext graph_context();
  const StabbingIndex& stabbing() const { return *stabbing_; }
  const RedundancyCheck& redundancy() const { return *redundancy_; }
  const GraphUpdater& updater() const { return *updater_; }
  const DoorBuilder& doors() const { return doors_; }

  /// Does the piece's interior meet the box's (exact up to meet_tolerance)?
  bool Meets(const Piece& piece, const Obb& box);

 private:
  struct ObstacleState {
    std::optional<Obb> inflated;
    Polytope box;                    ///< The inflated box as rows (for the overlap LP).
    std::array<Halfspace, 6> faces;  ///< Its faces (k and k^1 opposite).
    std::array<Vec3, 8> corners;
    Aabb bounds;
    std::vector<NodeId> cut;  ///< Nodes this obstacle decomposed.
  };
  static ObstacleState MakeState(const Obb& inflated);
  /// parent ∩ cut by a fresh vertex enumeration of the rows (RoadmapOptions::clip_pieces off).
  static Piece FreshPiece(const Piece& parent, const Halfspace& cut);
  LpMethod lp_method() const {
    return options_.active_set_lp ? LpMethod::kActiveSet : LpMethod::kSeidel;
  }
  /// `centroid_depth`: the piece's Node::centroid_depth (nullopt: computed if needed).
  bool Meets(const Piece& piece, const ObstacleState& box, std::optional<double> centroid_depth);
  void DecomposeTree(NodeId node, int obstacle);  // Algorithm 2's recursion.
  void DecomposeLeaf(NodeId node, int obstacle);  // Algorithm 2's Decomposition().
  void RemoveFromCutList(NodeId node);
  /// A step of this kind for this node with empty lists, taken from spare_steps_ when there
  /// is one: a decomposed leaf's step then allocates nothing.
  GraphStep NewStep(GraphStep::Kind kind, NodeId node);
  struct FormerLeaf;
  /// For each face k, the former leaf of `node` (deleted by a restoration in this update) that
  /// the piece node ∩ cuts[k] would reproduce bit for bit, or null; one scan for all six.
  std::array<const FormerLeaf*, 6> UnchangedFormerLeaves(
      NodeId node, const std::array<Halfspace, 6>& cuts) const;
  void CheckObstacleId(int obstacle, const char* caller) const;

  Hierarchy hierarchy_;
  NavigationGraph graph_;
  std::unique_ptr<StabbingIndex> stabbing_;
  std::unique_ptr<RedundancyCheck> redundancy_;
  std::unique_ptr<GraphUpdater> updater_;
  RoadmapOptions options_;
  DoorBuilder doors_;
  std::vector<std::vector<NodeId>> root_adjacency_;
  std::vector<std::vector<GraphEdge>> root_edges_;
  std::vector<ObstacleState> obstacles_;
  std::vector<GraphStep> steps_;
  /// The steps an UpdateGraph applied, their lists cleared by NewStep when reused; as many as
  /// the largest update had.
  std::vector<GraphStep> spare_steps_;
  EventCounters counters_;
  Rng rng_{0xD0C0ULL};
  LpWorkspace ws_;
  std::vector<int> candidate_buffer_;
  /// A piece DecomposeLeaf keeps for the leaf it splits.
  /// A fresh piece stays in DecomposeLeaf's piece buffer until AddChild moves it into its
  /// node (one move, not two).
  struct KeptPiece {
    std::size_t slot;  ///< The fresh piece's index in the piece buffer (unused for `former`).
    int face;
    std::optional<double> centroid_depth;  ///< Node::centroid_depth for the piece.
    NodeId former;  ///< The former leaf that is this piece (keep_unchanged_pieces), or kNoNode.
    std::size_t deleted_at;  ///< The step that deleted `former`.
    const Piece& get(const Hierarchy& h, const std::vector<Piece>& buffer) const {
      return former == kNoNode ? buffer[slot] : h[former].piece;
    }
  };
  /// DecomposeLeaf's scratch, reused across leaves (it never recurses): its kept pieces and
  /// the parent's clipped pieces.
  std::vector<KeptPiece> kept_buffer_;
  std::vector<Piece> piece_buffer_;
  /// Leaves deleted by a restoration in the current update whose parent is the restored node,
  /// with the index of that restoration's step (keep_unchanged_pieces); cleared by UpdateGraph.
  struct FormerLeaf {
    NodeId parent;
    NodeId leaf;
    std::size_t step;
    std::ptrdiff_t previous;  // The parent's next older entry in former_leaves_, or -1.
  };
  std::vector<FormerLeaf> former_leaves_;
  /// Per node id, the index of its latest entry in former_leaves_ (a chain through
  /// `previous`): a leaf's look-back visits its parent's entries only. Never cleared: an
  /// index is the node's only if it is in range and names the node as parent.
  std::vector<std::ptrdiff_t> former_latest_;
  void AddFormerLeaf(NodeId parent, NodeId leaf, std::size_t step);
  std::ptrdiff_t LatestFormerLeaf(NodeId parent) const;
};

}  // namespace dfsr
