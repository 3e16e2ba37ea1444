// Comparison of two navigation graphs (the graph oracle's verdict): vertices, edges, doors.
#pragma once

#include <cstddef>

#include "dfsr/roadmap/hierarchy.hpp"
#include "dfsr/roadmap/navigation_graph.hpp"

namespace dfsr {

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
/// accuracy) and the ball lies in both pieces within door_tol. (A Chebyshev centre need not be
/// unique; updaters that reuse doors may hold a different, equally valid one.)
GraphDiff CompareGraphs(const NavigationGraph& expected, const NavigationGraph& actual,
                        double door_tol = 1e-9, const Hierarchy* hierarchy = nullptr);

}  // namespace dfsr
