#include "dfsr/variants/rebuild_updater.hpp"

namespace dfsr::variants {

void RebuildUpdater::DoUpdate(const GraphContext& ctx, std::span<const GraphStep> /*steps*/,
                              NavigationGraph& graph) {
  BuildGraphFromScratch(ctx, graph);
}

}  // namespace dfsr::variants
