// The independent graph oracle. Reads the leaves' rows only (never their cached geometry) and
// the graph under test; solves with oracle_lp.hpp and the exact LP of exact_safety.hpp.
#include "dfsr/variants/graph_oracle.hpp"

#include <algorithm>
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

}  // namespace

std::string GraphOracleReport::Describe() const {
  std::ostringstream s;
  s << leaves << " leaves, " << pairs << " pairs (" << double_lps << " double LPs, " << exact_lps
    << " exact, " << near_threshold << " near the threshold)";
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
                             const GraphOracleOptions& o) {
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

  // Candidate pairs: boxes that contain the leaves, from the rows (BoundsOfRows: certified by
  // the dual, so never too small), padded for rounding, swept along x.
  struct Boxed {
    NodeId id;
    Aabb box;
  };
  std::vector<Boxed> boxed;
  for (NodeId id : leaves) {
    boxed.push_back({id, RowBounds(rows_of(id)).Padded(1e-6)});
  }
  std::ranges::sort(boxed,
                    [](const Boxed& x, const Boxed& y) { return x.box.lo.x() < y.box.lo.x(); });

  // Each graph edge (a < b) the candidate loop settles; the rest are extra.
  std::uint64_t settled = 0;
  const double eps = o.edge_epsilon;
  for (std::size_t i = 0; i < boxed.size(); ++i)
    for (std::size_t j = i + 1; j < boxed.size() && boxed[j].box.lo.x() <= boxed[i].box.hi.x();
         ++j) {
      if (!boxed[i].box.Overlaps(boxed[j].box)) continue;
      const NodeId a = std::min(boxed[i].id, boxed[j].id);
      const NodeId b = std::max(boxed[i].id, boxed[j].id);
      ++rep.pairs;
      const GraphEdge* e = FindEdge(graph, a, b);
      if (e != nullptr) ++settled;
      const OracleBall ball = LargestBall(rows_of(a), rows_of(b));
      ++rep.double_lps;
      // The exact LP decides where the double answer is not enough to judge, and on a sample.
      const bool sampled =
          o.exact_sample > 0 &&
          HashCombine(HashCombine(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b)),
                      o.sample_salt) %
                  o.exact_sample ==
              0;
      const bool double_adjacent = ball.ok && ball.radius >= eps;
      const bool exact = sampled || !ball.ok || std::abs(ball.radius - eps) <= 10.0 * o.width_tol ||
                         (e != nullptr) != double_adjacent ||
                         (e != nullptr && std::abs(e->width - ball.radius) > o.width_tol);
      double radius = ball.radius;
      if (exact) {
        ++rep.exact_lps;
        radius = ExactChebyshevRadius(rows_of(a), rows_of(b));
      }
      if (exact && std::abs(radius - eps) <= o.width_tol) {
        ++rep.near_threshold;  // Either answer is right to the door builder's accuracy.
      } else if ((e != nullptr) != (radius >= eps)) {
        ++(e != nullptr ? rep.extra_edges : rep.missing_edges);
        continue;
      }
      if (e == nullptr) continue;
      if (!(std::abs(e->width - radius) <= o.width_tol)) ++rep.width_mismatches;
    }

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
