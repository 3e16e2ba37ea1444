// Determinism: the same scenario, seed and variants give the same roadmap, bit for bit, on any
// machine. The pinned hash is the cross-machine check: it changes only when an algorithm does
// (then re-pin it in the same commit and say why).
#include <gtest/gtest.h>

#include "dfsr/geometry/fnv1a.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

struct Snapshot {
  std::size_t polytopes = 0, edges = 0;
  std::uint64_t hash = 0;
};

// Roots, then the graph after 20 ticks of obstacle motion: per event (the paper's protocol)
// or a tick at a time (Restore of every mover first), with `threads` door-LP threads.
Snapshot RunSmallCluster(int threads, bool batch_ticks, bool transient_aabb_filter = true) {
  const datasets::Scenario sc = testing::ReducedCluster();
  RoadmapOptions ro;
  ro.doors.threads = threads;
  ro.transient_aabb_filter = transient_aabb_filter;
  testing::SmallRoadmap s = testing::BuildClusterRoadmap(sc, ro);
  Fnv1a hash;
  for (const Piece& p : s.poly.polytopes)
    for (const Halfspace& r : p.poly.rows()) {
      hash.AddBytes(r.n.data(), 3 * sizeof(double));
      hash.AddBytes(&r.d, sizeof(double));
    }
  DynamicRoadmap& rm = *s.roadmap;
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
    hash.AddBytes(&e.a, sizeof e.a);
    hash.AddBytes(&e.b, sizeof e.b);
    hash.AddBytes(e.door.data(), 3 * sizeof(double));
  }
  Snapshot out;
  out.polytopes = s.poly.polytopes.size();
  out.edges = rm.graph().edge_count();
  out.hash = hash.value();
  return out;
}

TEST(Determinism, SameSeedSameRoadmapAndGraph) {
  const Snapshot a = RunSmallCluster(1, false);
  // Door LPs on four threads, more than CI's two cores, so workers interleave: the same doors.
  const Snapshot b = RunSmallCluster(4, false);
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
  // trimming a piece's door LP by its parent's row scan (was 0xeddbfcc9cd98569d), and when door
  // LPs began warm starts (warm_door_lps: other largest-ball centres where they are not unique;
  // was 0x705789c43101f88b), and when a restored node cut again began keeping its unchanged
  // pieces (keep_unchanged_pieces: the same leaves under other ids, with their earlier doors;
  // off, the hash is the previous 0x6ef525a424480317), and when warm door pairs began to be
  // answered by their certificate (warm_door_certificate: other largest-ball centres where
  // they are not unique; off, the hash is the previous 0xc0a5e7654f873e04), and when
  // transient_aabb_filter came (other warm memory, so other largest-ball centres; off, the hash
  // is the previous 0x372b698672e90c31, pinned below too). Both values hold on GCC 12 and on
  // the sanitizer trees' clang 14.
  EXPECT_EQ(a.hash, 0x26777a3cba73f6e7ULL) << std::hex << "0x" << a.hash << " (" << std::dec
                                           << a.polytopes << " polytopes, " << a.edges << " edges)";
  const Snapshot c = RunSmallCluster(1, false, /*transient_aabb_filter=*/false);
  EXPECT_EQ(c.edges, a.edges);
  EXPECT_EQ(c.hash, 0x372b698672e90c31ULL) << std::hex << "0x" << c.hash << " (" << std::dec
                                           << c.polytopes << " polytopes, " << c.edges << " edges)";
}

TEST(Determinism, BatchedTicksAreDeterministicToo) {
  const Snapshot a = RunSmallCluster(1, true);
  const Snapshot b = RunSmallCluster(4, true);
  EXPECT_EQ(a.polytopes, b.polytopes);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.hash, b.hash);
}

}  // namespace
}  // namespace dfsr
