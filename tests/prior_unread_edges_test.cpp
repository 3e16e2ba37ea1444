// PriorUpdater makes no candidate edge to a leaf that only a later restore step of the same
// update removes (nothing reads it). The test: on random maps, with one and with two obstacles
// moved per update (restores and splits of several obstacles in one update), the graph with
// the skip equals the graph without it after every event, bit for bit (every vertex's
// neighbours, doors, widths, costs) with the same door counters, and equals the rebuilt graph.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "dfsr/roadmap/oracles.hpp"
#include "dfsr/variants/prior_updater.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

std::unique_ptr<DynamicRoadmap> RoadmapOn(const testing::SmallRoadmap& s, bool skip_unread) {
  auto rm = std::make_unique<DynamicRoadmap>(
      s.poly.polytopes, variants::StabbingIndexes().Create("brute"),
      variants::RedundancyChecks().Create("vertex"),
      std::make_unique<variants::PriorUpdater>(true, true, skip_unread));
  rm->BuildGraph();
  return rm;
}

void ExpectSameGraph(const DynamicRoadmap& a, const DynamicRoadmap& b, int event) {
  const std::vector<NodeId> leaves = a.hierarchy().Leaves();
  ASSERT_EQ(leaves, b.hierarchy().Leaves()) << "event " << event;
  for (NodeId id : leaves) {
    // The same edges; their order in a list may differ (a removed edge's place is taken by
    // the list's last), so they are compared sorted by neighbour.
    auto sorted = [](std::span<const GraphEdge> n) {
      std::vector<GraphEdge> v(n.begin(), n.end());
      std::sort(v.begin(), v.end(),
                [](const GraphEdge& x, const GraphEdge& y) { return x.other < y.other; });
      return v;
    };
    const std::vector<GraphEdge> na = sorted(a.graph().Neighbors(id));
    const std::vector<GraphEdge> nb = sorted(b.graph().Neighbors(id));
    ASSERT_EQ(na.size(), nb.size()) << "event " << event << " leaf " << id;
    for (std::size_t k = 0; k < na.size(); ++k) {
      EXPECT_EQ(na[k].other, nb[k].other) << "event " << event << " leaf " << id;
      EXPECT_EQ(na[k].door, nb[k].door) << "event " << event << " leaf " << id;
      EXPECT_EQ(na[k].width, nb[k].width) << "event " << event << " leaf " << id;
      EXPECT_EQ(na[k].cost, nb[k].cost) << "event " << event << " leaf " << id;
    }
  }
  const DoorBuilder::Counters ca = a.doors().counters(), cb = b.doors().counters();
  EXPECT_EQ(ca.pairs, cb.pairs) << "event " << event;
  EXPECT_EQ(ca.lp_calls, cb.lp_calls) << "event " << event;
  EXPECT_EQ(ca.doors, cb.doors) << "event " << event;
}

TEST(PriorUnreadEdges, SkippingThemGivesTheSameGraphBitForBit) {
  for (std::uint64_t seed : {3, 4}) {
    const testing::SmallRoadmap s = testing::BuildSmallRoadmap(seed);
    auto with = RoadmapOn(s, true);
    auto without = RoadmapOn(s, false);
    std::vector<int> ids;
    for (int i = 0; i < 3; ++i) {
      ids.push_back(with->AddObstacle());
      without->AddObstacle();
    }
    Rng rng(seed * 31);
    for (int event = 0; event < 40; ++event) {
      // Odd events move two obstacles before one update.
      for (int m = 0; m < 1 + event % 2; ++m) {
        const int o = ids[static_cast<std::size_t>(event + m) % ids.size()];
        const Vec3 c(rng.Uniform(0, 8), rng.Uniform(0, 8), rng.Uniform(0, 3));
        const Vec3 half(rng.Uniform(0.3, 1.2), rng.Uniform(0.3, 1.2), rng.Uniform(0.3, 1.5));
        const Obb pose = Obb::FromYaw(c, rng.Uniform(-3.14159, 3.14159), half);
        for (DynamicRoadmap* rm : {with.get(), without.get()}) {
          rm->Restore(o);
          rm->Place(o, pose);
        }
      }
      with->UpdateGraph();
      without->UpdateGraph();
      ExpectSameGraph(*with, *without, event);
      const GraphDiff d = CompareWithRebuilt(*with);
      ASSERT_TRUE(d.empty()) << "event " << event << ": missing " << d.missing_edges << " extra "
                             << d.extra_edges;
    }
  }
}

}  // namespace
}  // namespace dfsr
