// Graph updater "local": every new leaf is tested against every current vertex whose AABB
// overlaps its own (a scan of the vertices: no prior knowledge). The paper-faithful baseline.
#pragma once

#include "dfsr/roadmap/graph_updater.hpp"

namespace dfsr::variants {

class LocalUpdater final : public GraphUpdater {
 protected:
  void DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                NavigationGraph& graph) override;
};

}  // namespace dfsr::variants
