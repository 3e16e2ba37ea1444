// Graph updater "rebuild": the whole graph from scratch after every event. The oracle.
#pragma once

#include "dfsr/roadmap/graph_updater.hpp"

namespace dfsr::variants {

class RebuildUpdater final : public GraphUpdater {
 protected:
  void DoUpdate(const GraphContext& ctx, std::span<const GraphStep> steps,
                NavigationGraph& graph) override;
};

}  // namespace dfsr::variants
