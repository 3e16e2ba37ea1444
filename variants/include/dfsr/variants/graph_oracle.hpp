// The independent graph oracle: the navigation graph the leaves should have, rebuilt from the
// leaves' rows alone and compared with the roadmap's graph edge by edge. It shares no code with
// the door builder (dfsr/roadmap/door_builder.hpp): no cached boxes, vertices or centroids, no
// pre-filters, no one-sided trimming, no via reuse, no root graph, no kernel LP. Candidate pairs
// are every pair of leaves whose bounding boxes (computed here from the rows by the oracles' own
// LP, oracle_lp.hpp) overlap; each pair's largest ball is solved on the two leaves' full rows by
// that LP, and by CGAL's exact LP (exact_safety.hpp) where the answer matters most.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "dfsr/roadmap/hierarchy.hpp"
#include "dfsr/roadmap/navigation_graph.hpp"

namespace dfsr::oracle {

struct GraphOracleOptions {
  /// Adjacency threshold (m): the roadmap's DoorOptions::edge_epsilon.
  double edge_epsilon = 1e-3;
  /// The door is the centre of the largest ball (the `door` seam provides
  /// Capability::kBallCentreDoors): the ball (door, width) must then lie in both leaves.
  /// false: only the door point must.
  bool ball_centre_doors = true;
  /// Widths agree within this (m): the door builder's LP stops within its feasibility
  /// tolerance (1e-9) of the optimum, and a reused door is exact; 1e-7 leaves room for both
  /// and is 1e-4 of the adjacency threshold. Also the band around edge_epsilon in which a pair
  /// counts as near the threshold (see near_threshold).
  double width_tol = 1e-7;
  /// The door (or its ball) lies in a leaf when every row holds within this (m): the LP's
  /// feasibility tolerance plus rounding.
  double door_tol = 1e-8;
  /// The edge cost equals |room_a - door| + |door - room_b| within this, relative (rounding).
  double cost_tol = 1e-9;
  /// 1 in `exact_sample` candidate pairs (by a hash of the ids) is decided by the exact LP as
  /// well; 1: every pair; 0: none. Near-threshold pairs, pairs where the double LP and the
  /// graph disagree, and pairs the double LP gave up on are always decided exactly.
  std::uint64_t exact_sample = 16;
  /// Mixed into the sample's hash: a caller that checks often (the scenario runner passes the
  /// check's number) samples other pairs each time.
  std::uint64_t sample_salt = 0;
};

/// What the oracle found; ok() means the graph is the graph of the leaves.
struct GraphOracleReport {
  std::uint64_t leaves = 0, pairs = 0;  ///< Leaves and candidate pairs looked at.
  std::uint64_t double_lps = 0;         ///< Pairs solved by the oracles' double LP.
  std::uint64_t exact_lps = 0;          ///< Pairs solved by the exact LP.
  /// Answers (a leaf's box, a pair's double or exact LP) taken from a GraphOracleMemo instead
  /// of being solved again: they were computed from the same rows, bit for bit.
  std::uint64_t memo_hits = 0;
  /// Pairs whose exact radius is within width_tol of edge_epsilon: the door builder's double
  /// LP may decide them either way, so the graph's choice is accepted (and counted).
  std::uint64_t near_threshold = 0;
  std::uint64_t missing_vertices = 0, extra_vertices = 0;
  std::uint64_t missing_edges = 0, extra_edges = 0;
  std::uint64_t width_mismatches = 0;  ///< |width - radius| > width_tol.
  std::uint64_t doors_outside = 0;     ///< The door (or its ball) leaves a leaf.
  std::uint64_t cost_mismatches = 0;   ///< Cost != |room_a - door| + |door - room_b|.
  std::uint64_t rooms_outside = 0;     ///< A vertex's room is not inside its leaf.
  std::uint64_t asymmetric = 0;        ///< The edge b->a differs from a->b or is absent.
  bool ok() const {
    return missing_vertices + extra_vertices + missing_edges + extra_edges + width_mismatches +
               doors_outside + cost_mismatches + rooms_outside + asymmetric ==
           0;
  }
  /// One line: every non-zero count.
  std::string Describe() const;
};

/// What CheckGraph may keep from one call to the next: each leaf's rows (a copy) with the box
/// computed from them, and each candidate pair's LP answers. An answer is reused only while both
/// leaves' rows are bit-identical to those it was computed from, and it is the answer the same
/// deterministic LP would give again, so a call with a memo reports exactly what a call without
/// one does; the graph under test is compared afresh every call. A run checked after each event
/// changes few leaves per check, and most of the oracle's LPs would repeat the last check's.
/// Entries of leaves and pairs the last call did not see are dropped. Not thread-safe.
class GraphOracleMemo {
 public:
  /// Leaves and pairs currently remembered.
  std::size_t leaf_count() const;
  std::size_t pair_count() const { return pairs_.size(); }

 private:
  friend GraphOracleReport CheckGraph(const Hierarchy&, const NavigationGraph&,
                                      const GraphOracleOptions&, GraphOracleMemo*);
  struct Leaf {
    std::vector<Halfspace> rows;  ///< Empty: no entry.
    Aabb box;
    std::uint64_t stamp = 0;  ///< Changes whenever rows do (pairs record it).
  };
  struct Pair {
    std::uint64_t stamp_a = 0, stamp_b = 0;  ///< The leaves' stamps the answers are for.
    double radius = 0.0;                     ///< The double LP's radius.
    bool ok = false;                         ///< The double LP ended optimal.
    bool has_exact = false;                  ///< exact_radius holds the exact LP's answer.
    double exact_radius = 0.0;
  };
  std::vector<Leaf> leaves_;                       // By node id.
  std::unordered_map<std::uint64_t, Pair> pairs_;  // By (a << 32 | b), a < b.
  std::uint64_t next_stamp_ = 1;
};

/// Checks `graph` against the leaves of `h` (Hierarchy::Leaves()): vertices, every edge's
/// presence, width, door and cost, and every adjacent pair's edge. With `memo`, LP answers for
/// leaves whose rows have not changed since the last call with that memo are reused (the same
/// report, less work). Throws dfsr::Error if a leaf's rows are unbounded.
GraphOracleReport CheckGraph(const Hierarchy& h, const NavigationGraph& graph,
                             const GraphOracleOptions& options = {},
                             GraphOracleMemo* memo = nullptr);

}  // namespace dfsr::oracle
