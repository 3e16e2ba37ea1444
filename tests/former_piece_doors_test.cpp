// former_piece_doors (RoadmapOptions, the switch of the same name; PriorUpdater): a piece cut
// again from a restored node, inside its former leaf of the same face, is decided from that
// leaf's edges where that is exact. The switch changes only edges' doors (other largest-ball
// centres), never the leaves or which pairs are adjacent. The tests: the scenario's own moving
// obstacles on a reduced cluster map, one per event and batched, with the switch on and off:
// the same hierarchy, the same edges, every door of `on` a largest ball of its pair (checked
// against `off`'s widths), each graph equal to its rebuilt graph after every event, the initial
// roadmap after every obstacle has left, and fewer door pairs asked with the switch on.
#include <gtest/gtest.h>

#include <memory>
#include <span>
#include <vector>

#include "dfsr/roadmap/oracles.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

struct PairCounts {
  std::size_t pairs_on = 0, pairs_off = 0;
};

PairCounts ExpectSameAsOff(bool batched, int ticks) {
  const datasets::Scenario sc = testing::ReducedCluster(0.4);
  std::unique_ptr<DynamicRoadmap> rms[2];
  std::vector<NavigationGraph> initial;
  for (int i = 0; i < 2; ++i) {
    RoadmapOptions ro;
    ro.former_piece_doors = i == 0;
    rms[i] = testing::BuildClusterRoadmap(sc, ro).roadmap;
    initial.push_back(rms[i]->graph());
  }
  const DoorBuilder::Counters c0[2] = {rms[0]->doors().counters(), rms[1]->doors().counters()};
  std::vector<int> ids;
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
    ids.push_back(rms[0]->AddObstacle());
    rms[1]->AddObstacle();
  }
  auto check = [&](const std::string& when) {
    for (int i = 0; i < 2; ++i) {
      const GraphDiff d = CompareWithRebuilt(*rms[i]);
      EXPECT_TRUE(d.empty()) << (i == 0 ? "on" : "off") << ", " << when << ": missing "
                             << d.missing_edges << " extra " << d.extra_edges << " doors "
                             << d.door_mismatches;
    }
    // The same leaves (the switch acts in the graph only), so the ids agree; the same edges,
    // and each door of `on` a largest ball of its pair by `off`'s width.
    EXPECT_EQ(rms[0]->hierarchy().Leaves(), rms[1]->hierarchy().Leaves()) << when;
    const GraphDiff d = CompareGraphs(rms[1]->graph(), rms[0]->graph(), 1e-9, &rms[0]->hierarchy());
    EXPECT_TRUE(d.empty()) << when << ": missing " << d.missing_edges << " extra " << d.extra_edges
                           << " doors " << d.door_mismatches;
  };
  for (int t = 0; t < ticks; ++t) {
    for (auto& rm : rms) {
      if (batched) {
        rm->Restore(std::span<const int>(ids));
        for (std::size_t o = 0; o < ids.size(); ++o)
          if (const auto pose = sc.obstacles[o].PlacedAt(t / sc.tick_hz)) rm->Place(ids[o], *pose);
        rm->UpdateGraph();
      } else {
        for (std::size_t o = 0; o < ids.size(); ++o) {
          rm->Restore(ids[o]);
          if (const auto pose = sc.obstacles[o].PlacedAt(t / sc.tick_hz)) rm->Place(ids[o], *pose);
          rm->UpdateGraph();
        }
      }
    }
    check("tick " + std::to_string(t));
    if (::testing::Test::HasFailure()) break;
  }
  for (int i = 0; i < 2; ++i) {
    rms[i]->Restore(std::span<const int>(ids));
    rms[i]->UpdateGraph();
    EXPECT_TRUE(IsRestoredTo(*rms[i], initial[static_cast<std::size_t>(i)]))
        << (i == 0 ? "on" : "off");
  }
  return {rms[0]->doors().counters().pairs - c0[0].pairs,
          rms[1]->doors().counters().pairs - c0[1].pairs};
}

TEST(FormerPieceDoors, MovingObstaclesOneByOneSameGraphFewerPairs) {
  const PairCounts r = ExpectSameAsOff(false, 12);
  EXPECT_LT(r.pairs_on, r.pairs_off) << "no pair was decided from a former leaf";
}

TEST(FormerPieceDoors, MovingObstaclesBatchedSameGraphFewerPairs) {
  const PairCounts r = ExpectSameAsOff(true, 12);
  EXPECT_LT(r.pairs_on, r.pairs_off) << "no pair was decided from a former leaf";
}

}  // namespace
}  // namespace dfsr
