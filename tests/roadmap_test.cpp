// The dynamic roadmap's events on small random maps: decomposition pieces, restoring several
// obstacles, doors asked through a parent, bad input and determinism. The oracle sweep over
// every registered variant is tests/roadmap_oracle_test.cpp.
#include <gtest/gtest.h>

#include "dfsr/roadmap/oracles.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

TEST(Roadmap, DecompositionPiecesAvoidTheBoxAndCoverTheRest) {
  auto s = testing::BuildSmallRoadmap(3);
  DynamicRoadmap& rm = *s.roadmap;
  const int o = rm.AddObstacle();
  const Obb pose = Obb::FromYaw(Vec3(4, 4, 1.5), 0.3, Vec3(0.5, 0.4, 0.8));
  ASSERT_GT(rm.Place(o, pose), 0U);
  const Obb inflated = pose.Inflated(0.2);
  // Sample points of every decomposed root outside the box: each lies in a leaf under it, or
  // in a dropped sliver (thinner than the piece criteria allow).
  Rng rng(5);
  const Hierarchy& h = rm.hierarchy();
  std::size_t tested = 0, covered = 0;
  for (std::size_t r = 0; r < h.root_count(); ++r) {
    const Node& root = h[static_cast<NodeId>(r)];
    if (root.state != NodeState::kDecomposed) continue;
    std::vector<NodeId> leaves;
    h.LeavesUnder(static_cast<NodeId>(r), leaves);
    for (int k = 0; k < 200; ++k) {
      const Aabb& b = root.piece.geometry.aabb;
      const Vec3 p(rng.Uniform(b.lo.x(), b.hi.x()), rng.Uniform(b.lo.y(), b.hi.y()),
                   rng.Uniform(b.lo.z(), b.hi.z()));
      if (!root.piece.poly.Contains(p) || inflated.Contains(p, 0.05)) continue;
      ++tested;
      for (NodeId l : leaves)
        if (h[l].piece.poly.Contains(p)) {
          ++covered;
          break;
        }
    }
  }
  ASSERT_GT(tested, 50U);
  EXPECT_GE(static_cast<double>(covered), 0.99 * static_cast<double>(tested));
}

// Restore of several obstacles at once: two overlapping boxes share roots; withdrawing both
// restores each shared root once and decomposes nothing again (no box is left), while the
// one-at-a-time path re-decomposes the shared roots for the box that stays.
TEST(Roadmap, RestoringSeveralObstaclesWithdrawsThemAllFirst) {
  auto s = testing::BuildSmallRoadmap(3);
  DynamicRoadmap& rm = *s.roadmap;
  const int a = rm.AddObstacle();
  const int b = rm.AddObstacle();
  const int c = rm.AddObstacle();
  rm.Place(a, Obb::FromYaw(Vec3(4, 4, 1.5), 0.3, Vec3(0.5, 0.4, 0.8)));
  rm.Place(b, Obb::FromYaw(Vec3(4.6, 4.2, 1.4), -0.2, Vec3(0.4, 0.5, 0.7)));
  rm.Place(c, Obb::FromYaw(Vec3(1.5, 6.5, 1.0), 0.0, Vec3(0.3, 0.3, 0.5)));
  rm.UpdateGraph();
  const std::size_t leaves_with_c_alone = [&] {
    auto t = testing::BuildSmallRoadmap(3);
    const int only = t.roadmap->AddObstacle();
    t.roadmap->Place(only, Obb::FromYaw(Vec3(1.5, 6.5, 1.0), 0.0, Vec3(0.3, 0.3, 0.5)));
    return t.roadmap->hierarchy().Leaves().size();
  }();
  {  // Precondition: the boxes share roots (one at a time, b decomposes a's restored roots).
    auto t = testing::BuildSmallRoadmap(3);
    const int ta = t.roadmap->AddObstacle();
    const int tb = t.roadmap->AddObstacle();
    t.roadmap->Place(ta, Obb::FromYaw(Vec3(4, 4, 1.5), 0.3, Vec3(0.5, 0.4, 0.8)));
    t.roadmap->Place(tb, Obb::FromYaw(Vec3(4.6, 4.2, 1.4), -0.2, Vec3(0.4, 0.5, 0.7)));
    t.roadmap->Restore(ta);
    ASSERT_GT(t.roadmap->last_counters().decomposed, 0U);
  }
  const int both[] = {a, b, a};  // Named twice: the second is not placed any more.
  EXPECT_GT(rm.Restore(std::span<const int>(both)), 0U);
  EXPECT_EQ(rm.last_counters().decomposed, 0U) << "a leaving box decomposed a restored node";
  EXPECT_FALSE(rm.InflatedPose(a).has_value());
  EXPECT_FALSE(rm.InflatedPose(b).has_value());
  ASSERT_TRUE(rm.InflatedPose(c).has_value());
  rm.UpdateGraph();
  EXPECT_EQ(rm.hierarchy().Leaves().size(), leaves_with_c_alone);
  EXPECT_TRUE(CompareWithRebuilt(rm).empty());
  // Only c stays placed: the exact oracle checks the leaves against its pose as given here.
  const std::optional<Obb> placed[] = {std::nullopt, std::nullopt,
                                       Obb::FromYaw(Vec3(1.5, 6.5, 1.0), 0.0, Vec3(0.3, 0.3, 0.5))};
  EXPECT_EQ(oracle::ExactDynamicViolations(rm, placed, s.cspace.robot_radius), 0U);
  const int bad[] = {c, 99};
  EXPECT_THROW(rm.Restore(std::span<const int>(bad)), Error);  // Checked before any change.
  EXPECT_TRUE(rm.InflatedPose(c).has_value());
}

// DoorPair::via (a piece's door LP trimmed by its parent's row scan) gives the door of the
// pair's own rows: the same adjacency, the same width, a ball inside both pieces.
TEST(Roadmap, DoorsViaTheParentEqualDoorsOfThePair) {
  auto s = testing::BuildSmallRoadmap(5);
  DynamicRoadmap& rm = *s.roadmap;
  const int o = rm.AddObstacle();
  ASSERT_GT(rm.Place(o, Obb::FromYaw(Vec3(4, 4, 1.5), 0.4, Vec3(0.6, 0.5, 0.9))), 0U);
  const Hierarchy& h = rm.hierarchy();
  std::vector<DoorPair> pairs;
  for (NodeId c : h.Leaves()) {
    if (h[c].parent == kNoNode) continue;
    for (NodeId n : h.Leaves())
      if (n != c && h[c].piece.geometry.aabb.Overlaps(h[n].piece.geometry.aabb))
        pairs.push_back({c, n, h[c].parent});
  }
  ASSERT_GT(pairs.size(), 50U);
  DoorBuilder via;
  std::vector<GraphEdge> edges;
  std::vector<std::uint8_t> found;
  via.ComputeMany(h, pairs, edges, found);
  DoorBuilder plain;
  std::size_t adjacent = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    GraphEdge e;
    const bool f = plain.Compute(h, pairs[i].a, pairs[i].b, e);
    ASSERT_EQ(f, found[i] != 0) << "pair " << pairs[i].a << "-" << pairs[i].b;
    if (!f) continue;
    ++adjacent;
    EXPECT_NEAR(edges[i].width, e.width, 1e-9);
    for (NodeId id : {pairs[i].a, pairs[i].b})
      EXPECT_LE(h[id].piece.poly.MaxViolation(edges[i].door) + edges[i].width, 1e-9);
  }
  EXPECT_GT(adjacent, 20U);
}

// A batch's root-graph answers (DoorBuilder::UseRootGraph; the builder remembers the last
// pair's roots' edge and its door-ball test of the last two leaves) equal those of the pairs
// asked one at a time (nothing remembered between calls), bit for bit: pairs grouped by a shared
// leaf (as a split's pieces against one neighbour), then in a shuffled order.
TEST(Roadmap, RootGraphAnswersOfABatchEqualThoseOfSinglePairs) {
  auto s = testing::BuildSmallRoadmap(5);
  DynamicRoadmap& rm = *s.roadmap;
  const int a = rm.AddObstacle();
  const int b = rm.AddObstacle();
  ASSERT_GT(rm.Place(a, Obb::FromYaw(Vec3(4, 4, 1.5), 0.4, Vec3(0.6, 0.5, 0.9))), 0U);
  ASSERT_GT(rm.Place(b, Obb::FromYaw(Vec3(2.5, 5.5, 1.2), -0.3, Vec3(0.5, 0.7, 0.8))), 0U);
  const Hierarchy& h = rm.hierarchy();
  // The roots' graph by their own door LPs, each list ascending by neighbour.
  const auto roots = static_cast<NodeId>(h.root_count());
  std::vector<std::vector<GraphEdge>> root_edges(h.root_count());
  DoorBuilder cold;
  for (NodeId r = 0; r < roots; ++r)
    for (NodeId q = r + 1; q < roots; ++q) {
      GraphEdge e;
      if (!cold.Compute(h, r, q, e)) continue;
      root_edges[static_cast<std::size_t>(r)].push_back(e);
      e.other = r;
      root_edges[static_cast<std::size_t>(q)].push_back(e);
    }
  const std::vector<NodeId> leaves = h.Leaves();
  std::vector<DoorPair> pairs;
  for (NodeId n : leaves)
    for (NodeId c : leaves)
      if (c != n && h[c].parent != kNoNode &&
          h[c].piece.geometry.aabb.Overlaps(h[n].piece.geometry.aabb, 0.5))
        pairs.push_back({c, n, kNoNode});
  ASSERT_GT(pairs.size(), 200U);
  for (int order = 0; order < 2; ++order) {
    if (order == 1) {
      Rng rng(3);
      for (std::size_t i = pairs.size() - 1; i > 0; --i)
        std::swap(pairs[i], pairs[static_cast<std::size_t>(rng.Below(i + 1))]);
    }
    DoorBuilder batch, single;
    batch.UseRootGraph(&root_edges);
    single.UseRootGraph(&root_edges);
    std::vector<GraphEdge> edges;
    std::vector<std::uint8_t> found;
    batch.ComputeMany(h, pairs, edges, found);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      GraphEdge e;
      const bool f = single.Compute(h, pairs[i].a, pairs[i].b, e);
      ASSERT_EQ(f, found[i] != 0) << "order " << order << " pair " << i;
      if (!f) continue;
      EXPECT_EQ(edges[i].other, e.other);
      EXPECT_EQ(edges[i].width, e.width);  // Bit for bit: the same path to the same door.
      EXPECT_TRUE(edges[i].door == e.door);
      EXPECT_EQ(edges[i].cost, e.cost);
    }
    const DoorBuilder::Counters cb = batch.counters(), cs = single.counters();
    EXPECT_EQ(cb.from_roots, cs.from_roots);
    EXPECT_EQ(cb.doors, cs.doors);
    EXPECT_EQ(cb.lp_calls, cs.lp_calls);
    // The root graph answered, with doors too (more doors than LPs: some are the roots' door).
    EXPECT_GT(cb.from_roots, 0U);
    EXPECT_GT(cb.doors, cb.lp_calls) << "no door came from the root graph";
  }
}

TEST(Roadmap, BadInputIsAClearError) {
  auto s = testing::BuildSmallRoadmap(4);
  DynamicRoadmap& rm = *s.roadmap;
  const int o = rm.AddObstacle();
  Obb bad = Obb::FromYaw(Vec3(1, 1, 1), 0, Vec3(0.5, 0.5, 0.5));
  bad.center.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(rm.Place(o, bad), Error);
  EXPECT_THROW(rm.Place(o, Obb::FromYaw(Vec3(1, 1, 1), 0, Vec3(0.0, 0.5, 0.5))), Error);
  EXPECT_THROW(rm.Place(99, Obb::FromYaw(Vec3(1, 1, 1), 0, Vec3(0.5, 0.5, 0.5))), Error);
  // A box far outside the map meets nothing.
  EXPECT_EQ(rm.Place(o, Obb::FromYaw(Vec3(100, 100, 100), 0, Vec3(0.5, 0.5, 0.5))), 0U);
  EXPECT_THROW(rm.Place(o, Obb::FromYaw(Vec3(1, 1, 1), 0, Vec3(0.5, 0.5, 0.5))), Error);  // placed
  EXPECT_EQ(rm.Restore(o), 0U);
}

TEST(Roadmap, DeterministicForTheSameSeed) {
  auto a = testing::BuildSmallRoadmap(6);
  auto b = testing::BuildSmallRoadmap(6);
  ASSERT_EQ(a.poly.polytopes.size(), b.poly.polytopes.size());
  for (std::size_t i = 0; i < a.poly.polytopes.size(); ++i)
    EXPECT_TRUE(a.poly.polytopes[i].poly == b.poly.polytopes[i].poly);
  EXPECT_TRUE(CompareGraphs(a.roadmap->graph(), b.roadmap->graph(), 0.0).empty());
}

}  // namespace
}  // namespace dfsr
