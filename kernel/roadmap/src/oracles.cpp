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

std::size_t DynamicSafetyViolations(const DynamicRoadmap& roadmap, const SafetyOptions& options) {
  std::size_t violations = 0;
  const Hierarchy& h = roadmap.hierarchy();
  const std::vector<NodeId> leaves = h.Leaves();
  for (std::size_t o = 0; o < roadmap.obstacle_count(); ++o) {
    const auto& pose = roadmap.InflatedPose(static_cast<int>(o));
    if (!pose) continue;
    const Polytope box = pose->AsPolytope();
    const Aabb bounds = pose->Bounds();
    for (NodeId id : leaves)
      if (h[id].piece.geometry.aabb.Overlaps(bounds) && InteriorsMeet(h[id].piece, box, options))
        ++violations;
  }
  return violations;
}

bool IsRestoredTo(const DynamicRoadmap& roadmap, const NavigationGraph& initial) {
  const Hierarchy& h = roadmap.hierarchy();
  if (h.alive_count() != h.root_count()) return false;
  for (std::size_t r = 0; r < h.root_count(); ++r)
    if (h[static_cast<NodeId>(r)].state != NodeState::kComplete) return false;
  return CompareGraphs(initial, roadmap.graph(), 0.0).empty();
}

}  // namespace dfsr
