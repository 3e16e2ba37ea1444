// The independent graph oracle. Reads the leaves' rows only (never their cached geometry) and
// the graph under test; solves with oracle_lp.hpp and the exact LP of exact_safety.hpp.
#include "dfsr/variants/graph_oracle.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>
#include <vector>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/oracle_lp.hpp"

namespace dfsr::oracle {
namespace {

// The graph's edge a->b, or null.
const GraphEdge* FindEdge(const NavigationGraph& g, NodeId a, NodeId b) {
  if (!g.HasVertex(a)) return nullptr;
  for (const GraphEdge& e : g.Neighbors(a))
    if (e.other == b) return &e;
  return nullptr;
}

bool Inside(std::span<const Halfspace> rows, const Vec3& p, double radius, double tol) {
  return std::ranges::all_of(
      rows, [&](const Halfspace& r) { return r.n.dot(p) - r.d + radius * r.n.norm() <= tol; });
}

// Bit for bit (not ==, which equates 0.0 and -0.0): the memo's answers are for exactly these
// numbers.
bool SameBits(double x, double y) {
  return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}
bool SameRows(std::span<const Halfspace> a, std::span<const Halfspace> b) {
  return std::ranges::equal(a, b, [](const Halfspace& x, const Halfspace& y) {
    return SameBits(x.n.x(), y.n.x()) && SameBits(x.n.y(), y.n.y()) && SameBits(x.n.z(), y.n.z()) &&
           SameBits(x.d, y.d);
  });
}

}  // namespace

std::size_t GraphOracleMemo::leaf_count() const {
  return static_cast<std::size_t>(
      std::ranges::count_if(leaves_, [](const Leaf& l) { return !l.rows.empty(); }));
}

std::string GraphOracleReport::Describe() const {
  std::ostringstream s;
  s << leaves << " leaves, " << pairs << " pairs (" << double_lps << " double LPs, " << exact_lps
    << " exact, " << memo_hits << " answers reused, " << near_threshold << " near the threshold)";
  auto add = [&](const char* what, std::uint64_t n) {
    if (n > 0) s << ", " << n << " " << what;
  };
  add("missing vertices", missing_vertices);
  add("extra vertices", extra_vertices);
  add("missing edges", missing_edges);
  add("extra edges", extra_edges);
  add("width mismatches", width_mismatches);
  add("doors outside a leaf", doors_outside);
  add("cost mismatches", cost_mismatches);
  add("rooms outside their leaf", rooms_outside);
  add("asymmetric edges", asymmetric);
  return s.str();
}

GraphOracleReport CheckGraph(const Hierarchy& h, const NavigationGraph& graph,
                             const GraphOracleOptions& o, GraphOracleMemo* memo) {
  GraphOracleMemo local;
  GraphOracleMemo& m = memo != nullptr ? *memo : local;
  GraphOracleReport rep;
  const std::vector<NodeId> leaves = h.Leaves();
  rep.leaves = leaves.size();
  auto rows_of = [&](NodeId id) { return h[id].piece.poly.rows(); };

  // Vertices: exactly the leaves, each room inside its leaf.
  for (NodeId id : leaves) {
    if (!graph.HasVertex(id)) {
      ++rep.missing_vertices;
      continue;
    }
    if (!Inside(rows_of(id), graph.Room(id), 0.0, o.door_tol)) ++rep.rooms_outside;
  }
  std::vector<std::uint8_t> is_leaf(h.capacity(), 0);
  for (NodeId id : leaves) is_leaf[static_cast<std::size_t>(id)] = 1;
  for (NodeId id : graph.Vertices())
    if (static_cast<std::size_t>(id) >= is_leaf.size() || !is_leaf[static_cast<std::size_t>(id)])
      ++rep.extra_vertices;

  // Each leaf's memo entry, brought up to date: its box recomputed (and a new stamp, which
  // voids its pairs' answers) only if its rows changed. Entries of non-leaves are dropped.
  m.leaves_.resize(std::max(m.leaves_.size(), h.capacity()));
  for (std::size_t id = 0; id < m.leaves_.size(); ++id)
    if (id >= is_leaf.size() || !is_leaf[id]) m.leaves_[id] = {};
  for (NodeId id : leaves) {
    GraphOracleMemo::Leaf& leaf = m.leaves_[static_cast<std::size_t>(id)];
    const std::span<const Halfspace> rows = rows_of(id);
    if (leaf.stamp != 0 && SameRows(leaf.rows, rows)) {
      ++rep.memo_hits;
      continue;
    }
    leaf.rows.assign(rows.begin(), rows.end());
    // A box that contains the leaf, from the rows (BoundsOfRows: certified by the dual, so
    // never too small), padded for rounding.
    leaf.box = RowBounds(rows).Padded(1e-6);
    leaf.stamp = m.next_stamp_++;
  }

  // Candidate pairs: leaves whose boxes overlap, swept along x.
  struct Boxed {
    NodeId id;
    const GraphOracleMemo::Leaf* leaf;
  };
  std::vector<Boxed> boxed;
  boxed.reserve(leaves.size());
  for (NodeId id : leaves) boxed.push_back({id, &m.leaves_[static_cast<std::size_t>(id)]});
  std::ranges::sort(boxed, [](const Boxed& x, const Boxed& y) {
    return x.leaf->box.lo.x() < y.leaf->box.lo.x();
  });

  // Each graph edge (a < b) the candidate loop settles; the rest are extra. The pairs' memo
  // entries this call uses become the memo's (the others are dropped).
  std::unordered_map<std::uint64_t, GraphOracleMemo::Pair> used;
  used.reserve(m.pairs_.size() + boxed.size());
  std::uint64_t settled = 0;
  const double eps = o.edge_epsilon;
  for (std::size_t i = 0; i < boxed.size(); ++i)
    for (std::size_t j = i + 1;
         j < boxed.size() && boxed[j].leaf->box.lo.x() <= boxed[i].leaf->box.hi.x(); ++j) {
      if (!boxed[i].leaf->box.Overlaps(boxed[j].leaf->box)) continue;
      const bool i_first = boxed[i].id < boxed[j].id;
      const NodeId a = i_first ? boxed[i].id : boxed[j].id;
      const NodeId b = i_first ? boxed[j].id : boxed[i].id;
      const GraphOracleMemo::Leaf& leaf_a = *(i_first ? boxed[i].leaf : boxed[j].leaf);
      const GraphOracleMemo::Leaf& leaf_b = *(i_first ? boxed[j].leaf : boxed[i].leaf);
      ++rep.pairs;
      const GraphEdge* e = FindEdge(graph, a, b);
      if (e != nullptr) ++settled;
      const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
                                static_cast<std::uint32_t>(b);
      GraphOracleMemo::Pair answer;
      const auto known = m.pairs_.find(key);
      if (known != m.pairs_.end() && known->second.stamp_a == leaf_a.stamp &&
          known->second.stamp_b == leaf_b.stamp) {
        answer = known->second;
        ++rep.memo_hits;
      } else {
        const OracleBall ball = LargestBall(rows_of(a), rows_of(b));
        ++rep.double_lps;
        answer.stamp_a = leaf_a.stamp;
        answer.stamp_b = leaf_b.stamp;
        answer.radius = ball.radius;
        answer.ok = ball.ok;
      }
      // The exact LP decides where the double answer is not enough to judge, and on a sample.
      const bool sampled =
          o.exact_sample > 0 &&
          HashCombine(HashCombine(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b)),
                      o.sample_salt) %
                  o.exact_sample ==
              0;
      const bool double_adjacent = answer.ok && answer.radius >= eps;
      const bool exact = sampled || !answer.ok ||
                         std::abs(answer.radius - eps) <= 10.0 * o.width_tol ||
                         (e != nullptr) != double_adjacent ||
                         (e != nullptr && std::abs(e->width - answer.radius) > o.width_tol);
      double radius = answer.radius;
      if (exact) {
        if (answer.has_exact) {
          ++rep.memo_hits;
        } else {
          ++rep.exact_lps;
          answer.exact_radius = ExactChebyshevRadius(rows_of(a), rows_of(b));
          answer.has_exact = true;
        }
        radius = answer.exact_radius;
      }
      used[key] = answer;
      if (exact && std::abs(radius - eps) <= o.width_tol) {
        ++rep.near_threshold;  // Either answer is right to the door builder's accuracy.
      } else if ((e != nullptr) != (radius >= eps)) {
        ++(e != nullptr ? rep.extra_edges : rep.missing_edges);
        continue;
      }
      if (e == nullptr) continue;
      if (!(std::abs(e->width - radius) <= o.width_tol)) ++rep.width_mismatches;
    }
  m.pairs_ = std::move(used);
  // Every edge of the graph: its door, cost and reverse edge; edges between non-leaves or
  // pairs whose boxes do not overlap are extra.
  std::uint64_t edges = 0;
  for (NodeId a : graph.Vertices())
    for (const GraphEdge& e : graph.Neighbors(a)) {
      const NodeId b = e.other;
      if (a > b) continue;
      ++edges;
      const bool leaves_ab = static_cast<std::size_t>(b) < is_leaf.size() &&
                             is_leaf[static_cast<std::size_t>(a)] &&
                             is_leaf[static_cast<std::size_t>(b)];
      if (!leaves_ab) continue;  // Counted as extra below (the candidate loop never saw it).
      const GraphEdge* back = FindEdge(graph, b, a);
      if (back == nullptr || !(back->door == e.door) || back->width != e.width ||
          back->cost != e.cost)
        ++rep.asymmetric;
      const double ball = o.ball_centre_doors ? std::max(0.0, e.width - o.width_tol) : 0.0;
      if (!Inside(rows_of(a), e.door, ball, o.door_tol) ||
          !Inside(rows_of(b), e.door, ball, o.door_tol))
        ++rep.doors_outside;
      const double cost = (graph.Room(a) - e.door).norm() + (e.door - graph.Room(b)).norm();
      if (!(std::abs(e.cost - cost) <= o.cost_tol * (1.0 + cost))) ++rep.cost_mismatches;
    }
  if (edges > settled) rep.extra_edges += edges - settled;
  return rep;
}

}  // namespace dfsr::oracle
