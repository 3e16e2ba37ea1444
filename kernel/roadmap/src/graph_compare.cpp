#include "dfsr/roadmap/graph_compare.hpp"

#include <algorithm>
#include <cmath>

namespace dfsr {

namespace {

// Is (door, width) a largest ball of a ∩ b, given the largest width `expected`? The widths
// of two LP solutions of one intersection agree only to the LP's accuracy, a few 1e-9 m with
// a feasibility tolerance of 1e-9 (the reused ball is exact; the oracle's LP may stop a few
// 1e-9 short), so widths compare within kWidthTol; the ball must lie in both within `tol`.
constexpr double kWidthTol = 1e-7;
bool ValidDoor(const Hierarchy& h, NodeId a, NodeId b, const Vec3& door, double width,
               double expected, double tol) {
  if (!(std::abs(width - expected) <= std::max(tol, kWidthTol))) return false;
  for (NodeId id : {a, b})
    for (const Halfspace& r : h[id].piece.poly.rows())
      if (!(r.SignedDistance(door) + width <= tol)) return false;
  return true;
}

}  // namespace

GraphDiff CompareGraphs(const NavigationGraph& expected, const NavigationGraph& actual,
                        double door_tol, const Hierarchy* hierarchy) {
  GraphDiff diff;
  const auto ev = expected.Vertices();
  const auto av = actual.Vertices();
  std::size_t i = 0, j = 0;
  while (i < ev.size() || j < av.size()) {
    if (j == av.size() || (i < ev.size() && ev[i] < av[j])) {
      ++diff.missing_vertices;
      ++i;
    } else if (i == ev.size() || av[j] < ev[i]) {
      ++diff.extra_vertices;
      ++j;
    } else {
      ++i;
      ++j;
    }
  }
  const auto ee = expected.EdgeList();
  const auto ae = actual.EdgeList();
  auto less = [](const NavigationGraph::EdgeRecord& x, const NavigationGraph::EdgeRecord& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  };
  i = j = 0;
  while (i < ee.size() || j < ae.size()) {
    if (j == ae.size() || (i < ee.size() && less(ee[i], ae[j]))) {
      ++diff.missing_edges;
      ++i;
    } else if (i == ee.size() || less(ae[j], ee[i])) {
      ++diff.extra_edges;
      ++j;
    } else {
      // Written so that a NaN door (a candidate edge left behind) counts as a mismatch.
      if (!((ee[i].door - ae[j].door).norm() <= door_tol) &&
          !(hierarchy && ValidDoor(*hierarchy, ae[j].a, ae[j].b, ae[j].door, ae[j].width,
                                   ee[i].width, door_tol)))
        ++diff.door_mismatches;
      ++i;
      ++j;
    }
  }
  return diff;
}

}  // namespace dfsr
