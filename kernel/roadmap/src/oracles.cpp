#include "dfsr/roadmap/oracles.hpp"

namespace dfsr {

GraphDiff CompareWithRebuilt(DynamicRoadmap& roadmap) {
  DoorBuilder doors(roadmap.options().doors);
  GraphContext ctx = roadmap.graph_context();
  ctx.doors = &doors;
  NavigationGraph oracle;
  BuildGraphFromScratch(ctx, oracle);
  return CompareGraphs(oracle, roadmap.graph(), 1e-9, &roadmap.hierarchy());
}

bool IsRestoredTo(const DynamicRoadmap& roadmap, const NavigationGraph& initial) {
  const Hierarchy& h = roadmap.hierarchy();
  if (h.alive_count() != h.root_count()) return false;
  for (std::size_t r = 0; r < h.root_count(); ++r)
    if (h[static_cast<NodeId>(r)].state != NodeState::kComplete) return false;
  return CompareGraphs(initial, roadmap.graph(), 0.0).empty();
}

}  // namespace dfsr
