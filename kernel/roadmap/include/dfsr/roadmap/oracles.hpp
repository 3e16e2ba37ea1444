// The roadmap-level oracles the tests and the benchmark runner check after events. Safety is
// checked by the exact oracle, dfsr/variants/exact_safety.hpp (CGAL, outside the kernel).
#pragma once

#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/graph_compare.hpp"

namespace dfsr {

/// The roadmap's graph against the graph rebuilt from scratch by a separate door builder.
GraphDiff CompareWithRebuilt(DynamicRoadmap& roadmap);

/// Every node is a complete root again and the graph equals `initial` exactly (doors too).
bool IsRestoredTo(const DynamicRoadmap& roadmap, const NavigationGraph& initial);

}  // namespace dfsr
