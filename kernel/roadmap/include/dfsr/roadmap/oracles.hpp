// The roadmap-level oracles the tests and the benchmark runner check after events.
#pragma once

#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/graph_compare.hpp"
#include "dfsr/roadmap/safety.hpp"

namespace dfsr {

/// The roadmap's graph against the graph rebuilt from scratch by a separate door builder.
GraphDiff CompareWithRebuilt(DynamicRoadmap& roadmap);

/// Leaves whose interior meets a placed obstacle's inflated box (clipped volumes, no LP).
std::size_t DynamicSafetyViolations(const DynamicRoadmap& roadmap,
                                    const SafetyOptions& options = {});

/// Every node is a complete root again and the graph equals `initial` exactly (doors too).
bool IsRestoredTo(const DynamicRoadmap& roadmap, const NavigationGraph& initial);

}  // namespace dfsr
