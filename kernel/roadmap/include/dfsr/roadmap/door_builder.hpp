// The door builder: decides whether two leaves are adjacent (their intersection holds a ball
// of radius edge_epsilon) and computes the edge's door, by one LP per pair, deterministically,
// on DoorOptions::threads threads for a batch of pairs.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "dfsr/geometry/lp.hpp"
#include "dfsr/roadmap/bounded_flat_map.hpp"
#include "dfsr/roadmap/door_point.hpp"
#include "dfsr/roadmap/hierarchy.hpp"
#include "dfsr/roadmap/navigation_graph.hpp"
#include "dfsr/roadmap/row_match.hpp"
#include "dfsr/roadmap/worker_pool.hpp"

namespace dfsr {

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
  // dfsr's shortcuts of the door LP (each exact: off, the same edges; the switch table,
  // bench/switches.hpp, names them). The paper states one LP per pair and none of these.
  /// Door LPs by the active-set method from a feasible start; false: Seidel's algorithm alone.
  bool active_set_lp = true;
  /// Before the LP, the AABB gap and separating-face tests (MayBeAdjacent) that prove a pair
  /// not adjacent; false: every pair asked gets its LP.
  bool prefilter = true;
  /// Leave out of the LP the rows of one piece that contain the other (the scan also proves
  /// some pairs not adjacent); false: the LP gets both pieces' rows.
  bool row_trimming = true;
  /// Reuse the row scan of DoorPair::via for all of via's pieces; false: via is ignored.
  bool via_reuse = true;
  /// After the initial graph, start each door LP at the optimal vertex of the last door LP
  /// between the same two lineages (a leaf's lineage: its parent and the cutting face, or the
  /// root itself) when that vertex is feasible: an obstacle that moves a little recuts the same
  /// roots by parallel planes, so the last optimal rows are usually optimal again, and one
  /// optimality test replaces the pivots from a cold start. Exact: the LP still proves its
  /// optimum (a wrong guess costs one feasibility scan); where the largest ball is not unique
  /// the centre may be another largest-ball centre. false: every door LP from a cold start.
  bool warm_start = true;
  /// With warm_start: before the door LP, the vertex of the remembered four optimal rows (matched
  /// by normal in both pieces) is tested as a certificate - every row of both pieces satisfied
  /// within the LP's feasibility tolerance, and the radius's gradient a non-negative combination
  /// of the four rows (the LP's optimality condition) - and, if it holds, is the door: no row
  /// trimming, no LP. Exact as the LP (the same optimum value to its tolerance; where the largest
  /// ball is not unique another largest-ball centre). false: every warm guess goes to the LP.
  bool warm_certificate = true;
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
/// centre may be another largest-ball centre (CompareGraphs accepts it). So may a warm-started
/// LP's (DoorOptions::warm_start): its path depends on the last LP of the same lineages; its
/// width and the edge do not.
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
  /// MayBeAdjacent's first test alone: false only if the AABBs leave a gap of edge_epsilon.
  bool AabbsMayMeet(const Hierarchy& h, NodeId a, NodeId b) const;
  const DoorOptions& options() const { return options_; }
  /// From now on, answer from the graph of the roots where it decides exactly (null: never).
  /// Leaves a ⊆ R and b ⊆ S lie in R ∩ S, so: if R and S (R != S) are not adjacent, neither
  /// are a and b; and if the ball of R and S's door lies in both a and b, it is a largest
  /// ball of a ∩ b (no LP). root_edges[r] must be ascending by `other` and outlive this.
  void UseRootGraph(const std::vector<std::vector<GraphEdge>>* root_edges) {
    root_edges_ = root_edges;
  }
  /// From now on (if options.warm_start), remember each door LP's optimal rows and warm-start
  /// the next LP of the same two lineages from them (DoorOptions::warm_start). The memory is
  /// bounded (it is cleared when it reaches kWarmCapacity entries); its index (kWarmCapacity
  /// * 8 bytes) is allocated here, not in the first event's graph update.
  void StartWarmStarts() {
    warm_active_ = options_.warm_start;
    if (warm_active_) warm_.AllocateIndex();
  }
  /// Forgets every remembered door LP (the memory a fresh builder starts from).
  void ForgetWarmStarts() { warm_.Clear(); }
  static constexpr std::size_t kWarmCapacity = std::size_t{1} << 16;
  /// Work counters since construction: pairs asked about, door LPs solved, doors found,
  /// pairs the root graph decided (no LP), and door LPs that started warm and whose guessed
  /// vertex was optimal (no pivot).
  struct Counters {
    std::size_t pairs = 0;
    std::size_t lp_calls = 0;
    std::size_t doors = 0;
    std::size_t from_roots = 0;
    std::size_t warm_tried = 0;
    std::size_t warm_hits = 0;
    std::size_t warm_certified = 0;  ///< Pairs answered by the warm certificate (no LP).
  };
  Counters counters() const;

 private:
  /// A leaf's lineage: (parent, face) for a piece, (itself, -1) for a root; unique among the
  /// alive leaves, and the same for the piece a re-placed obstacle cuts from a restored node.
  struct Lineage {
    NodeId node = kNoNode;
    int face = -1;
    bool operator==(const Lineage&) const = default;
  };
  struct WarmKey {
    Lineage lo, hi;  ///< Ordered: lo before hi by (node, face).
    bool operator==(const WarmKey&) const = default;
  };
  struct WarmKeyHash {
    std::size_t operator()(const WarmKey& k) const;
  };
  /// The normals of a door LP's optimal rows (a row is matched again by its normal) and its
  /// optimum (centre, radius).
  struct WarmRows {
    int count = 0;
    std::array<Vec3, kLpMaxDim> normals;
    /// NormalIndex::Hash of each normal: hashed once per LP, not at every certificate.
    std::array<std::uint32_t, kLpMaxDim> hashes{};
    LpVec point;
  };
  /// A door LP's outcome for the warm-start memory (written after a batch, in pair order).
  struct WarmResult {
    bool valid = false;
    WarmKey key;
    std::size_t hash = 0;  ///< WarmKeyHash of key: computed once for the look-up and the insert.
    WarmRows rows;
  };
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
    /// The root graph's answer for the last pair's roots and whether its door ball lies in
    /// the last two leaves tested: consecutive pairs usually share their roots and one leaf (a
    /// split's pieces against one neighbour, a restored node against its candidates).
    struct RootDoorMemo {
      NodeId lo = kNoNode, hi = kNoNode;  ///< The roots (lo < hi) of `door`.
      const GraphEdge* door = nullptr;    ///< Their root-graph edge; null: not adjacent.
      std::array<NodeId, 2> leaf{kNoNode, kNoNode};
      std::array<bool, 2> holds{};
    } root_memo;
    /// The certificate's tables from a piece's normals to its rows, for this batch's pieces.
    NormalIndex normals;
    Counters counters;
  };
  bool ComputeWith(Scratch& s, const Hierarchy& h, NodeId a, NodeId b, NodeId via, GraphEdge& edge,
                   WarmResult* warm) const;
  /// The warm-start memory's key of the pair (lo < hi).
  static WarmKey KeyOf(const Hierarchy& h, NodeId lo, NodeId hi);
  /// The warm certificate (DoorOptions::warm_certificate): true and `ball` if the remembered
  /// vertex `found` of the pair's lineages (warm.key) is a largest ball of lo ∩ hi; fills
  /// `warm` then.
  bool CertifiedWarmDoor(Scratch& s, const Hierarchy& h, NodeId lo, NodeId hi,
                         const WarmRows& found, ChebyshevBall& ball, WarmResult& warm) const;
  /// The door LP over s.rows; with `warm` (its key set), warm-started from `found`, the
  /// memory's entry for the key (null: none), and its outcome written to `warm`.
  ChebyshevBall DoorLp(Scratch& s, NodeId lo, NodeId hi, const Vec3& hint, WarmResult* warm,
                       const WarmRows* found) const;
  void Remember(const WarmResult& r);
  bool Finish(const Hierarchy& h, NodeId a, NodeId b, const ChebyshevBall& ball,
              GraphEdge& edge) const;
  DoorOptions options_;
  std::vector<Scratch> scratch_;      ///< One per thread; [0] serves Compute.
  std::unique_ptr<WorkerPool> pool_;  ///< options.threads threads (1: no thread is started).
  const std::vector<std::vector<GraphEdge>>* root_edges_ = nullptr;
  bool warm_active_ = false;
  BoundedFlatMap<WarmKey, WarmRows, WarmKeyHash> warm_{kWarmCapacity};
  std::vector<WarmResult> warm_results_;  ///< ComputeMany's, one per pair.
};

}  // namespace dfsr
