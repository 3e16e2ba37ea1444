// Determinism: the same scenario, seed and variants give the same roadmap, bit for bit, on any
// machine. The pinned hash is the cross-machine check: it changes only when an algorithm does
// (then re-pin it in the same commit and say why).
#include <gtest/gtest.h>

#include <cstring>

#include "dfsr/datasets/scenario.hpp"
#include "dfsr/roadmap/dynamic_roadmap.hpp"
#include "dfsr/roadmap/polyhedronization.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr {
namespace {

std::uint64_t Fnv(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001B3ULL;
  return h;
}

struct Snapshot {
  std::size_t polytopes = 0, edges = 0;
  std::uint64_t hash = 0xCBF29CE484222325ULL;
};

// Roots, then the graph after 20 ticks of obstacle motion: per event (the paper's protocol)
// or a tick at a time (Restore of every mover first), with `threads` door-LP threads.
Snapshot RunSmallCluster(int threads, bool batch_ticks) {
  variants::RegisterBuiltinVariants();
  datasets::ScenarioOptions so;
  so.scale = 0.3;
  const datasets::Scenario sc = datasets::MakeScenario("cluster", 1, so);
  const CspaceMap cs = CspaceMap::Build(sc.map, sc.robot_radius);
  const auto gen = variants::SeedGenerators().Create("rils");
  PolyhedronizationOptions po;
  po.seed = 7;
  auto poly = Polyhedronize(cs, *gen, po);
  Snapshot s;
  s.polytopes = poly.polytopes.size();
  for (const Piece& p : poly.polytopes)
    for (const Halfspace& r : p.poly.rows()) {
      s.hash = Fnv(s.hash, r.n.data(), 3 * sizeof(double));
      s.hash = Fnv(s.hash, &r.d, sizeof(double));
    }
  RoadmapOptions ro;
  ro.doors.threads = threads;
  DynamicRoadmap rm(std::move(poly.polytopes), variants::StabbingIndexes().Create("brute"),
                    variants::RedundancyChecks().Create("vertex"),
                    variants::GraphUpdaters().Create("prior"), ro);
  rm.BuildGraph();
  std::vector<int> ids;
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o) ids.push_back(rm.AddObstacle());
  for (int t = 0; t < 20; ++t) {
    if (batch_ticks) {
      rm.Restore(ids);
      for (std::size_t o = 0; o < ids.size(); ++o)
        rm.Place(ids[o], sc.obstacles[o].PoseAt(t / sc.tick_hz));
      rm.UpdateGraph();
      continue;
    }
    for (std::size_t o = 0; o < ids.size(); ++o) {
      rm.Restore(ids[o]);
      rm.Place(ids[o], sc.obstacles[o].PoseAt(t / sc.tick_hz));
      rm.UpdateGraph();
    }
  }
  for (const auto& e : rm.graph().EdgeList()) {
    s.hash = Fnv(s.hash, &e.a, sizeof e.a);
    s.hash = Fnv(s.hash, &e.b, sizeof e.b);
    s.hash = Fnv(s.hash, e.door.data(), 3 * sizeof(double));
  }
  s.edges = rm.graph().edge_count();
  return s;
}

TEST(Determinism, SameSeedSameRoadmapAndGraph) {
  const Snapshot a = RunSmallCluster(1, false);
  const Snapshot b = RunSmallCluster(2, false);  // Door LPs on two threads: the same doors.
  EXPECT_EQ(a.polytopes, b.polytopes);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.hash, b.hash);
  // Pinned on x86-64 / g++ 12 (Debian 12); any IEEE-754 machine must reproduce it. Re-pinned
  // when Algorithm 1 moved to batched seeds with per-seed Rngs (was 0xab6f1aece0147735), and
  // when Chebyshev LPs moved to the active-set method and `prior` began reusing doors (was
  // 0xea3042543071fa7f), and when door builders began answering from the root graph (was
  // 0xd768acd29e8f6bcd), and when clipping began to use the pieces' own rows as face planes
  // (was 0xea62bc824caea782), and when door LPs began trimming one side only and the LP's
  // working-set solve was written out (was 0x7951e28bae492a45), and when `prior` began
  // trimming a piece's door LP by its parent's row scan (was 0xeddbfcc9cd98569d).
  EXPECT_EQ(a.hash, 0x705789c43101f88bULL) << std::hex << "0x" << a.hash << " (" << std::dec
                                           << a.polytopes << " polytopes, " << a.edges << " edges)";
}

TEST(Determinism, BatchedTicksAreDeterministicToo) {
  const Snapshot a = RunSmallCluster(1, true);
  const Snapshot b = RunSmallCluster(2, true);
  EXPECT_EQ(a.polytopes, b.polytopes);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.hash, b.hash);
}

}  // namespace
}  // namespace dfsr
