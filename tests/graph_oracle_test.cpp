// The independent graph oracle (variants/graph_oracle.hpp) and its LP (oracle_lp.hpp): it
// passes the roadmap's graph and catches a planted missing edge, extra edge, wrong cost, wrong
// width and a door outside a leaf; its double LP agrees with CGAL's exact one; a wrong cached
// box cannot hide an unsafe leaf from the safety oracle.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <tuple>
#include <vector>

#include "dfsr/roadmap/oracles.hpp"
#include "dfsr/variants/brute_stabbing.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/graph_oracle.hpp"
#include "dfsr/variants/oracle_lp.hpp"
#include "dfsr/variants/stabbing_queries.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

using oracle::CheckGraph;
using oracle::GraphOracleReport;

// A copy of `g` on the leaves of `h`, with `edit` applied to every edge record (a < b) before
// it is added; edit returns false to leave the edge out.
NavigationGraph Edited(const Hierarchy& h, const NavigationGraph& g,
                       const std::function<bool(NodeId, GraphEdge&)>& edit) {
  NavigationGraph out;
  out.Reset(h.root_count());
  for (NodeId id : g.Vertices()) out.AddVertex(h, id);
  for (NodeId a : g.Vertices())
    for (GraphEdge e : g.Neighbors(a)) {
      if (a > e.other) continue;
      if (edit(a, e)) out.AddEdge(a, e);
    }
  return out;
}

struct Planted : ::testing::Test {
  void SetUp() override {
    s = testing::BuildSmallRoadmap(3);
    DynamicRoadmap& rm = *s.roadmap;
    const int o = rm.AddObstacle();
    rm.Place(o, Obb::FromYaw(Vec3(4, 4, 1.5), 0.4, Vec3(0.5, 0.4, 0.8)));
    rm.UpdateGraph();
    ASSERT_GT(rm.graph().edge_count(), 20U);
  }
  const Hierarchy& h() const { return s.roadmap->hierarchy(); }
  const NavigationGraph& g() const { return s.roadmap->graph(); }
  // The first edge (a < b) of the graph, to plant a bug on. Callers name its ends without a
  // structured binding: clang 14 (the ASan tree's compiler) cannot capture one in a lambda.
  std::pair<NodeId, NodeId> FirstEdge() const {
    for (NodeId a : g().Vertices())
      for (const GraphEdge& e : g().Neighbors(a))
        if (a < e.other) return {a, e.other};
    return {kNoNode, kNoNode};
  }
  testing::SmallRoadmap s;
};

TEST_F(Planted, TheRoadmapsGraphPasses) {
  oracle::GraphOracleOptions o;
  o.exact_sample = 1;  // Every pair by the exact LP as well.
  const GraphOracleReport r = CheckGraph(h(), g(), o);
  EXPECT_TRUE(r.ok()) << r.Describe();
  EXPECT_EQ(r.exact_lps, r.pairs);
  EXPECT_GT(r.pairs, g().edge_count());
}

TEST_F(Planted, AMissingEdgeIsCaught) {
  const NodeId a0 = FirstEdge().first, b0 = FirstEdge().second;
  const NavigationGraph bad =
      Edited(h(), g(), [&](NodeId a, GraphEdge& e) { return !(a == a0 && e.other == b0); });
  const GraphOracleReport r = CheckGraph(h(), bad);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.missing_edges, 1U) << r.Describe();
  EXPECT_EQ(r.extra_edges, 0U);
}

TEST_F(Planted, AnExtraEdgeIsCaught) {
  // Two leaves far apart (not adjacent), joined by an edge with a door between their rooms.
  const std::vector<NodeId> leaves = h().Leaves();
  NodeId a0 = leaves.front(), b0 = kNoNode;
  for (NodeId b : leaves)
    if ((g().Room(b) - g().Room(a0)).norm() > 4.0) b0 = b;
  ASSERT_NE(b0, kNoNode);
  NavigationGraph bad = Edited(h(), g(), [](NodeId, GraphEdge&) { return true; });
  GraphEdge e;
  e.other = b0;
  e.door = 0.5 * (g().Room(a0) + g().Room(b0));
  e.width = 0.1;
  e.cost = (g().Room(a0) - e.door).norm() + (e.door - g().Room(b0)).norm();
  bad.AddEdge(a0, e);
  const GraphOracleReport r = CheckGraph(h(), bad);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.extra_edges, 1U) << r.Describe();
}

TEST_F(Planted, AWrongCostIsCaughtWhereTheOldComparisonSeesNothing) {
  const NodeId a0 = FirstEdge().first, b0 = FirstEdge().second;
  const NavigationGraph bad = Edited(h(), g(), [&](NodeId a, GraphEdge& e) {
    if (a == a0 && e.other == b0) e.cost += 1e-3;
    return true;
  });
  const GraphOracleReport r = CheckGraph(h(), bad);
  EXPECT_EQ(r.cost_mismatches, 1U) << r.Describe();
  EXPECT_FALSE(r.ok());
  // CompareGraphs never looked at costs.
  EXPECT_TRUE(CompareGraphs(g(), bad, 1e-9, &h()).empty());
}

TEST_F(Planted, AWrongWidthIsCaught) {
  const NodeId a0 = FirstEdge().first, b0 = FirstEdge().second;
  const NavigationGraph bad = Edited(h(), g(), [&](NodeId a, GraphEdge& e) {
    if (a == a0 && e.other == b0) e.width *= 0.999;  // The door stays valid for a smaller ball.
    return true;
  });
  const GraphOracleReport r = CheckGraph(h(), bad);
  EXPECT_EQ(r.width_mismatches, 1U) << r.Describe();
  EXPECT_EQ(r.doors_outside, 0U);
  EXPECT_FALSE(r.ok());
}

TEST_F(Planted, ADoorOutsideALeafIsCaught) {
  const NodeId a0 = FirstEdge().first, b0 = FirstEdge().second;
  const NavigationGraph bad = Edited(h(), g(), [&](NodeId a, GraphEdge& e) {
    if (a != a0 || e.other != b0) return true;
    // Just outside leaf a across one of its rows; the cost follows the door, so only the door
    // is wrong.
    const Halfspace& r = h()[a].piece.poly.row(0);
    e.door += (r.d - r.n.dot(e.door) + 1e-6) * r.n;
    e.cost = (g().Room(a) - e.door).norm() + (e.door - g().Room(e.other)).norm();
    return true;
  });
  oracle::GraphOracleOptions o;
  o.ball_centre_doors = false;  // Only the point itself must be inside.
  const GraphOracleReport r = CheckGraph(h(), bad, o);
  EXPECT_EQ(r.doors_outside, 1U) << r.Describe();
  EXPECT_EQ(r.cost_mismatches, 0U);
  EXPECT_FALSE(r.ok());
}

TEST_F(Planted, AMissingVertexIsCaught) {
  NavigationGraph bad = g();
  bad.RemoveVertex(h().Leaves().back());
  const GraphOracleReport r = CheckGraph(h(), bad);
  EXPECT_EQ(r.missing_vertices, 1U);
  EXPECT_GT(r.missing_edges, 0U);
  EXPECT_FALSE(r.ok());
}

// The oracles' double LP against CGAL's exact one on every candidate pair of a small roadmap,
// and its bounding boxes against the clipper's.
TEST(OracleLp, AgreesWithTheExactLpAndTheGeometry) {
  const auto s = testing::BuildSmallRoadmap(5);
  const Hierarchy& h = s.roadmap->hierarchy();
  const std::vector<NodeId> leaves = h.Leaves();
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const Piece& a = h[leaves[i]].piece;
    const Aabb box = oracle::BoundsOfRows(a.poly.rows());
    ASSERT_LE((box.lo - a.geometry.aabb.lo).cwiseAbs().maxCoeff(), 1e-9);
    ASSERT_LE((box.hi - a.geometry.aabb.hi).cwiseAbs().maxCoeff(), 1e-9);
    for (std::size_t j = i + 1; j < leaves.size() && pairs < 400; ++j) {
      const Piece& b = h[leaves[j]].piece;
      if (!a.geometry.aabb.Overlaps(b.geometry.aabb)) continue;
      ++pairs;
      const oracle::OracleBall ball = oracle::LargestBall(a.poly.rows(), b.poly.rows());
      ASSERT_TRUE(ball.ok);
      const double exact = oracle::ExactChebyshevRadius(a.poly.rows(), b.poly.rows());
      if (exact < 0.0) {
        EXPECT_LT(ball.radius, 1e-9);
        continue;
      }
      EXPECT_NEAR(ball.radius, exact, 1e-9) << leaves[i] << "-" << leaves[j];
      for (const Piece* p : {&a, &b})
        for (const Halfspace& r : p->poly.rows())
          EXPECT_LE(r.SignedDistance(ball.center) + ball.radius, 1e-9);
    }
  }
  EXPECT_GT(pairs, 100U);
  // Infeasible and lower-dimensional inputs.
  Polytope unit = Polytope::FromAabb(Aabb::FromCorners(Vec3::Zero(), Vec3::Ones()));
  Polytope far = Polytope::FromAabb(Aabb::FromCorners(Vec3::Constant(2), Vec3::Constant(3)));
  EXPECT_LT(oracle::LargestBall(unit.rows(), far.rows()).radius, 0.0);
  EXPECT_NEAR(oracle::LargestBall(unit.rows(), {}).radius, 0.5, 1e-12);
  // Unbounded rows: the sides the rows do not bound are the ±1e4 m box's.
  Polytope half;
  half.AddRow(Vec3::UnitX(), 1.0);
  const Aabb hb = oracle::BoundsOfRows(half.rows());
  EXPECT_NEAR(hb.hi.x(), 1.0, 1e-9);
  EXPECT_EQ(hb.lo.x(), -1e4);
  EXPECT_EQ(hb.hi.y(), 1e4);
  // Empty rows: any box is sound; this one must not throw.
  EXPECT_NO_THROW(oracle::BoundsOfRows(Polytope::Intersection(unit, far).rows()));
}

// A leaf whose cached bounding box is wrong (moved away from the leaf) and that meets an
// obstacle the roadmap was never told about: the old candidate rule (cached box) hides it;
// the oracle computes the box from the rows and finds it.
TEST(SafetyCandidates, AWrongCachedBoxCannotHideAViolation) {
  auto s = testing::BuildSmallRoadmap(2);
  std::vector<Piece> roots = s.poly.polytopes;
  const Vec3 c = roots[0].geometry.centroid;
  const Aabb true_box = roots[0].geometry.aabb;
  roots[0].geometry.aabb = Aabb::FromCorners(Vec3::Constant(50), Vec3::Constant(51));  // Bad.
  variants::RegisterBuiltinVariants();
  DynamicRoadmap rm(std::move(roots), variants::StabbingIndexes().Create("brute"),
                    variants::RedundancyChecks().Create("vertex"),
                    variants::GraphUpdaters().Create("prior"));
  const Obb pose = Obb::FromYaw(c, 0.3, Vec3(0.05, 0.05, 0.05));
  const std::vector<std::optional<Obb>> placed = {pose};  // Never Placed: the leaf is unsafe.
  std::vector<oracle::SafetyViolation> found;
  EXPECT_GE(oracle::ExactDynamicViolations(rm, placed, 0.2, nullptr, &found), 1U);
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found[0].leaf, 0U);
  // What the old rule read: the cached box misses the obstacle's.
  const oracle::InflatedBox box = oracle::InflateFromPose(pose, 0.2);
  EXPECT_FALSE(rm.hierarchy()[0].piece.geometry.aabb.Overlaps(
      Aabb::FromCorners(box.lo, box.hi).Padded(1e-6)));
  EXPECT_TRUE(true_box.Overlaps(Aabb::FromCorners(box.lo, box.hi)));
  // The same for the static check: a blocked voxel in the leaf, a cached box elsewhere.
  CspaceMap map = s.cspace;
  const Index3 v = map.grid.VoxelOf(c);
  map.grid.set(v.x(), v.y(), v.z(), Cell::kOccupied);
  EXPECT_GE(oracle::ExactStaticViolations(rm.hierarchy()[0].piece, map), 1U);
}

// Everything a report says about the graph (not how much work it took).
std::vector<std::uint64_t> Findings(const GraphOracleReport& r) {
  return {r.leaves,         r.pairs,           r.near_threshold, r.missing_vertices,
          r.extra_vertices, r.missing_edges,   r.extra_edges,    r.width_mismatches,
          r.doors_outside,  r.cost_mismatches, r.rooms_outside,  r.asymmetric};
}

// A memo reused across events reports exactly what a fresh check does, and reuses most answers.
TEST(GraphOracleMemo, ReportsWhatAFreshCheckReportsAcrossEvents) {
  auto s = testing::BuildSmallRoadmap(3);
  DynamicRoadmap& rm = *s.roadmap;
  const int o = rm.AddObstacle();
  oracle::GraphOracleMemo memo;
  oracle::GraphOracleOptions opt;
  opt.exact_sample = 4;
  std::uint64_t reused = 0;
  for (int event = 0; event < 6; ++event) {
    if (event > 0) rm.Restore(o);
    rm.Place(o, Obb::FromYaw(Vec3(2.0 + 0.9 * event, 4, 1.5), 0.3 * event, Vec3(0.5, 0.4, 0.8)));
    rm.UpdateGraph();
    opt.sample_salt = static_cast<std::uint64_t>(event);
    const GraphOracleReport fresh = CheckGraph(rm.hierarchy(), rm.graph(), opt);
    const GraphOracleReport with = CheckGraph(rm.hierarchy(), rm.graph(), opt, &memo);
    EXPECT_TRUE(fresh.ok()) << fresh.Describe();
    EXPECT_EQ(Findings(with), Findings(fresh)) << with.Describe() << " vs " << fresh.Describe();
    EXPECT_EQ(fresh.memo_hits, 0U);
    EXPECT_EQ(memo.leaf_count(), fresh.leaves);
    EXPECT_LE(memo.pair_count(), fresh.pairs);
    if (event > 0) reused += with.memo_hits;
    EXPECT_LE(with.double_lps, fresh.double_lps);
  }
  EXPECT_GT(reused, 0U);
}

// Answers are keyed by the leaves' rows, not their ids: a memo filled on one roadmap, then used
// on another whose leaves have the same ids and other rows, gives that roadmap's own report, and
// still catches a bug planted there.
TEST(GraphOracleMemo, AnotherHierarchyUnderTheSameIdsIsCheckedAfresh) {
  const auto first = testing::BuildSmallRoadmap(3);
  const auto second = testing::BuildSmallRoadmap(5);
  const Hierarchy& h = second.roadmap->hierarchy();
  const NavigationGraph& g = second.roadmap->graph();
  oracle::GraphOracleMemo memo;
  ASSERT_TRUE(CheckGraph(first.roadmap->hierarchy(), first.roadmap->graph(), {}, &memo).ok());
  const GraphOracleReport fresh = CheckGraph(h, g);
  const GraphOracleReport with = CheckGraph(h, g, {}, &memo);
  EXPECT_EQ(Findings(with), Findings(fresh)) << with.Describe() << " vs " << fresh.Describe();
  // The same graph with one width wrong: the memo holds that pair's answer, and the graph is
  // compared with it afresh.
  NodeId a0 = kNoNode, b0 = kNoNode;
  for (NodeId a : g.Vertices())
    for (const GraphEdge& e : g.Neighbors(a))
      if (a < e.other && a0 == kNoNode) std::tie(a0, b0) = std::pair{a, e.other};
  ASSERT_NE(a0, kNoNode);
  const NavigationGraph bad = Edited(h, g, [&](NodeId a, GraphEdge& e) {
    if (a == a0 && e.other == b0) e.width *= 0.999;
    return true;
  });
  const GraphOracleReport planted = CheckGraph(h, bad, {}, &memo);
  EXPECT_EQ(planted.width_mismatches, 1U) << planted.Describe();
  EXPECT_GT(planted.memo_hits, 0U);
  EXPECT_EQ(planted.double_lps, 0U);  // Every answer reused: nothing but the graph changed.
}

// The oracle's cost on the reduced cluster's graph: double LPs on every pair, exact on a
// sample (printed, not asserted: a measurement).
TEST(GraphOracle, CostOnTheReducedCluster) {
  const datasets::Scenario sc = testing::ReducedCluster(0.5);
  auto s = testing::BuildClusterRoadmap(sc);
  for (std::uint64_t sample : {std::uint64_t{0}, std::uint64_t{16}, std::uint64_t{1}}) {
    oracle::GraphOracleOptions o;
    o.exact_sample = sample;
    const auto t0 = std::chrono::steady_clock::now();
    const GraphOracleReport r = CheckGraph(s.roadmap->hierarchy(), s.roadmap->graph(), o);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(r.ok()) << r.Describe();
    std::printf("exact_sample %llu: %.1f ms, %s\n", static_cast<unsigned long long>(sample), ms,
                r.Describe().c_str());
  }
}

// The points query's known misses are a checked claim: a root whose box no sample of the query
// reaches is a miss; a root a sample lies in, or one the box does not meet, is not.
TEST(PointQueryAttribution, AMissOnlyWhereNoSampleReachesTheRoot) {
  Hierarchy h;
  auto root = [&](const Vec3& lo, const Vec3& hi) {
    return h.AddRoot(Piece::FromPolytope(Polytope::FromAabb(Aabb::FromCorners(lo, hi))));
  };
  // Samples of the box (half 1 after inflation, spacing 0.5) at -1, -0.5, 0, 0.5, 1 per axis.
  const NodeId between = root(Vec3::Constant(0.1), Vec3::Constant(0.4));
  const NodeId on_a_sample = root(Vec3::Constant(-0.1), Vec3::Constant(0.4));
  const NodeId elsewhere = root(Vec3::Constant(3.0), Vec3::Constant(4.0));
  const Obb pose = Obb::FromYaw(Vec3::Zero(), 0.0, Vec3::Constant(0.8));
  const oracle::PointQueryModel points{0.5};
  EXPECT_TRUE(oracle::IsKnownPointQueryMiss(h, between, pose, 0.2, points));
  EXPECT_FALSE(oracle::IsKnownPointQueryMiss(h, on_a_sample, pose, 0.2, points));
  EXPECT_FALSE(oracle::IsKnownPointQueryMiss(h, elsewhere, pose, 0.2, points));
  // A finer grid reaches the first root too.
  EXPECT_FALSE(oracle::IsKnownPointQueryMiss(h, between, pose, 0.2, oracle::PointQueryModel{0.1}));
}

// The cloud query samples only the box's surface: a root deep inside the box, which the solid
// grid's centre sample finds, is a miss of the surface cloud; and the samples are taken over
// the box the roadmap was given (a PCA fit), not the true pose.
TEST(PointQueryAttribution, TheCloudQuerySamplesOnlyTheSurfaceOfTheBoxItWasGiven) {
  Hierarchy h;
  const NodeId inside = h.AddRoot(Piece::FromPolytope(
      Polytope::FromAabb(Aabb::FromCorners(Vec3::Constant(-0.1), Vec3::Constant(0.1)))));
  const Obb pose = Obb::FromYaw(Vec3::Zero(), 0.0, Vec3::Constant(0.8));
  const oracle::PointQueryModel solid{0.5};
  const oracle::PointQueryModel cloud{0.5, /*surface=*/true};
  EXPECT_FALSE(oracle::IsKnownPointQueryMiss(h, inside, pose, 0.2, solid));
  EXPECT_TRUE(oracle::IsKnownPointQueryMiss(h, inside, pose, 0.2, cloud));
  // Asked with a box whose surface passes through the root, the cloud finds it.
  const Obb asked = Obb::FromYaw(Vec3(1.0, 0.0, 0.0), 0.0, Vec3::Constant(0.8));  // Face x = 0.
  EXPECT_FALSE(oracle::IsKnownPointQueryMiss(h, inside, pose, 0.2, cloud, &asked));
}

// The box's top face coplanar with a root's top, as a person's inflated box under the real
// scan's ceiling (real_faithful, event 293): the top face's sample rounds one ulp above the
// root, so the cloud query (its own code, asked here as a cross-check) misses the root, and so
// must the model. Deciding "in the root's box" by the padded outer bounds called it found.
TEST(PointQueryAttribution, ASampleOneUlpOutsideTheRootIsAMissAsTheQuerySeesIt) {
  const Obb pose = Obb::FromYaw(Vec3(0.0, 0.0, 0.98), 0.0, Vec3(0.8, 0.8, 0.9));
  const double r = 0.2;
  const Obb inflated = pose.Inflated(r);
  const double sample_top = inflated.center.z() + inflated.half.z();  // The top face's samples.
  const double root_top = std::nextafter(sample_top, 0.0);
  Hierarchy h;
  const NodeId root = h.AddRoot(Piece::FromPolytope(
      Polytope::FromAabb(Aabb::FromCorners(Vec3(-0.1, -0.1, 1.5), Vec3(0.1, 0.1, root_top)))));
  ASSERT_EQ(h[root].piece.geometry.aabb.hi.z(), root_top);
  // The cloud (spacing 0.5 over half 1) has a sample at x = y = 0 on the top face, one ulp
  // above the root, and none in it; the root meets the box deeply.
  variants::BruteStabbing index;
  index.Build(std::vector<Aabb>{h[root].piece.geometry.aabb});
  std::vector<int> candidates;
  variants::CloudQuery(0.5).Candidates(index, inflated, candidates);
  EXPECT_TRUE(candidates.empty());
  const oracle::PointQueryModel cloud{0.5, /*surface=*/true};
  EXPECT_TRUE(oracle::IsKnownPointQueryMiss(h, root, pose, r, cloud));
  // One ulp higher, the root holds the sample: found by both.
  Hierarchy h2;
  const NodeId touching = h2.AddRoot(Piece::FromPolytope(
      Polytope::FromAabb(Aabb::FromCorners(Vec3(-0.1, -0.1, 1.5), Vec3(0.1, 0.1, sample_top)))));
  index.Build(std::vector<Aabb>{h2[touching].piece.geometry.aabb});
  variants::CloudQuery(0.5).Candidates(index, inflated, candidates);
  EXPECT_EQ(candidates, std::vector<int>{0});
  EXPECT_FALSE(oracle::IsKnownPointQueryMiss(h2, touching, pose, r, cloud));
}

// The model finds at least what the index finds: a root whose cached box (the index's) holds a
// sample is found even if its exact box does not (rounding), and one whose exact box holds a
// sample is found even if a shrunk cached box does not (a bug must not become a miss).
TEST(PointQueryAttribution, ARootIsFoundByItsExactBoxOrByTheBoxTheIndexHolds) {
  Hierarchy h;
  auto root = [&](const Vec3& lo, const Vec3& hi) {
    return h.AddRoot(Piece::FromPolytope(Polytope::FromAabb(Aabb::FromCorners(lo, hi))));
  };
  // Samples at -1, -0.5, 0, 0.5, 1 per axis (half 1 after inflation, spacing 0.5).
  const Obb pose = Obb::FromYaw(Vec3::Zero(), 0.0, Vec3::Constant(0.8));
  const oracle::PointQueryModel points{0.5};
  const NodeId between = root(Vec3::Constant(0.1), Vec3::Constant(0.4));
  ASSERT_TRUE(oracle::IsKnownPointQueryMiss(h, between, pose, 0.2, points));
  h[between].piece.geometry.aabb.lo = Vec3::Constant(-0.1);  // Now holds the sample at 0.
  EXPECT_FALSE(oracle::IsKnownPointQueryMiss(h, between, pose, 0.2, points));
  const NodeId on_a_sample = root(Vec3::Constant(-0.1), Vec3::Constant(0.4));
  h[on_a_sample].piece.geometry.aabb.lo = Vec3::Constant(0.1);  // Shrunk past the sample.
  EXPECT_FALSE(oracle::IsKnownPointQueryMiss(h, on_a_sample, pose, 0.2, points));
}

}  // namespace
}  // namespace dfsr
