// Path search: every registered variant against Floyd-Warshall on random graphs; the corridor
// on a real roadmap (leaf location, statuses, bad input).
#include <gtest/gtest.h>

#include <limits>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/planning/corridor.hpp"
#include "dfsr/planning/nav_seams.hpp"
#include "support/expect_error.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A random geometric graph: rooms in a 10 m cube, each pair joined with probability `p`
// through a door at a random point between them (doors off the segment make the costs
// non-Euclidean, so the heuristic is tested where it is weakest).
SearchGraph RandomGraph(Rng& rng, int n, double p) {
  SearchGraph g;
  for (int i = 0; i < n; ++i)
    g.AddVertex(Vec3(rng.Uniform(0, 10), rng.Uniform(0, 10), rng.Uniform(0, 10)));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (rng.Uniform01() < p) {
        const Vec3 mid = 0.5 * (g.position[i] + g.position[j]);
        const Vec3 off(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
        g.AddEdge(i, j, mid + off);
      }
  return g;
}

// All-pairs shortest costs by Floyd-Warshall, written from the edge list alone.
std::vector<std::vector<double>> FloydWarshall(const SearchGraph& g) {
  const std::size_t n = g.size();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, kInf));
  for (std::size_t i = 0; i < n; ++i) {
    d[i][i] = 0.0;
    for (const auto& e : g.edges[i]) {
      const auto j = static_cast<std::size_t>(e.to);
      const double c = (e.door - g.position[i]).norm() + (g.position[j] - e.door).norm();
      d[i][j] = std::min(d[i][j], c);
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
  return d;
}

// The cost of a returned path, checking each step is an edge.
double PathCost(const SearchGraph& g, const std::vector<int>& path) {
  double cost = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const auto u = static_cast<std::size_t>(path[i]);
    double best = kInf;
    for (const auto& e : g.edges[u])
      if (e.to == path[i + 1])
        best = std::min(best, (e.door - g.position[u]).norm() +
                                  (g.position[static_cast<std::size_t>(e.to)] - e.door).norm());
    cost += best;
  }
  return cost;
}

TEST(PathSearch, EveryVariantFindsShortestPathsOnRandomGraphs) {
  RegisterNavigationVariants();
  for (const std::string& name : PathSearches().names()) {
    const auto search = PathSearches().Create(name);
    Rng rng(17);
    int unreachable = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const int n = 5 + static_cast<int>(rng.Below(30));
      const SearchGraph g = RandomGraph(rng, n, trial % 4 == 0 ? 0.03 : 0.15);
      const auto d = FloydWarshall(g);
      for (int q = 0; q < 10; ++q) {
        const int s = static_cast<int>(rng.Below(static_cast<std::uint64_t>(n)));
        const int t = static_cast<int>(rng.Below(static_cast<std::uint64_t>(n)));
        const SearchResult r = search->Search(g, s, t);
        const double ref = d[static_cast<std::size_t>(s)][static_cast<std::size_t>(t)];
        ASSERT_EQ(r.found, ref < kInf) << name << " trial " << trial;
        if (!r.found) {
          ++unreachable;
          continue;
        }
        EXPECT_NEAR(r.cost, ref, 1e-9) << name;
        EXPECT_NEAR(PathCost(g, r.vertices), ref, 1e-9) << name;
        EXPECT_EQ(r.vertices.front(), s);
        EXPECT_EQ(r.vertices.back(), t);
      }
    }
    EXPECT_GT(unreachable, 0) << "the sparse graphs must test unreachable goals";
  }
}

TEST(PathSearch, AStarExpandsNoMoreThanDijkstra) {
  RegisterNavigationVariants();
  const auto astar = PathSearches().Create("astar");
  const auto dijkstra = PathSearches().Create("dijkstra");
  Rng rng(3);
  std::size_t ea = 0, ed = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const SearchGraph g = RandomGraph(rng, 60, 0.08);
    ea += astar->Search(g, 0, 59).expanded;
    ed += dijkstra->Search(g, 0, 59).expanded;
  }
  EXPECT_LE(ea, ed);
}

TEST(PathSearch, BadVerticesAndSpecsAreErrors) {
  RegisterNavigationVariants();
  const auto astar = PathSearches().Create("astar");
  SearchGraph g;
  g.AddVertex(Vec3::Zero());
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { astar->Search(g, 0, 3); }, "not a vertex"));
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { g.AddEdge(0, 0, Vec3::Zero()); }, "bad edge"));
  EXPECT_TRUE(testing::ThrowsErrorWith([] { PathSearches().Create("bfs"); }, "valid: astar"));
  EXPECT_TRUE(
      testing::ThrowsErrorWith([] { PathSearches().Create("astar(weight=-1)"); }, "weight"));
  EXPECT_EQ(astar->spec(), "astar(weight=1)");
  EXPECT_TRUE(testing::ThrowsErrorWith([] { NavSeamFromKey("solver"); }, "linear_solver"));
}

class CorridorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    small_ = new testing::SmallRoadmap(testing::BuildSmallRoadmap(5));
  }
  static void TearDownTestSuite() {
    delete small_;
    small_ = nullptr;
  }
  static testing::SmallRoadmap* small_;
};
testing::SmallRoadmap* CorridorTest::small_ = nullptr;

// Random free c-space voxel centres that some leaf holds.
std::vector<Vec3> FreePoints(const testing::SmallRoadmap& s, int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> out;
  const OccupancyGrid& g = s.cspace.grid;
  while (static_cast<int>(out.size()) < count) {
    const Index3 c(static_cast<int>(rng.Below(static_cast<std::uint64_t>(g.dims().x()))),
                   static_cast<int>(rng.Below(static_cast<std::uint64_t>(g.dims().y()))),
                   static_cast<int>(rng.Below(static_cast<std::uint64_t>(g.dims().z()))));
    if (g.at(c.x(), c.y(), c.z()) != Cell::kFree) continue;
    const Vec3 p = g.VoxelCenter(c.x(), c.y(), c.z());
    if (LocateLeaf(*s.roadmap, p) != kNoNode) out.push_back(p);
  }
  return out;
}

TEST_F(CorridorTest, LocateLeafAgreesWithAScanOfTheLeaves) {
  const DynamicRoadmap& rm = *small_->roadmap;
  Rng rng(9);
  const auto leaves = rm.hierarchy().Leaves();
  int inside = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p(rng.Uniform(-0.5, 8.5), rng.Uniform(-0.5, 8.5), rng.Uniform(-0.5, 3.5));
    bool any = false;
    for (NodeId l : leaves) any |= rm.hierarchy()[l].piece.poly.Contains(p);
    const NodeId found = LocateLeaf(rm, p);
    EXPECT_EQ(found != kNoNode, any);
    if (found != kNoNode) {
      ++inside;
      EXPECT_TRUE(rm.hierarchy()[found].piece.poly.Contains(p));
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_TRUE(
      testing::ThrowsErrorWith([&] { LocateLeaf(rm, Vec3(std::nan(""), 0, 0)); }, "not finite"));
}

TEST_F(CorridorTest, CorridorsJoinStartToGoalThroughTheirLeaves) {
  RegisterNavigationVariants();
  const DynamicRoadmap& rm = *small_->roadmap;
  const auto astar = PathSearches().Create("astar");
  const auto dijkstra = PathSearches().Create("dijkstra");
  const auto pts = FreePoints(*small_, 20, 4);
  int found = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); i += 2) {
    const Corridor c = FindCorridor(rm, *astar, pts[i], pts[i + 1]);
    const Corridor d = FindCorridor(rm, *dijkstra, pts[i], pts[i + 1]);
    ASSERT_EQ(c.status, d.status);
    if (!c.ok()) continue;
    ++found;
    EXPECT_NEAR(c.length, d.length, 1e-6 * (1 + c.length));
    ASSERT_EQ(c.waypoints.size(), c.leaves.size() + 1);
    EXPECT_EQ(c.waypoints.front(), pts[i]);
    EXPECT_EQ(c.waypoints.back(), pts[i + 1]);
    for (std::size_t k = 0; k < c.leaves.size(); ++k) {
      const Polytope& p = rm.hierarchy()[c.leaves[k]].piece.poly;
      EXPECT_TRUE(p.Contains(c.waypoints[k], 1e-7));
      EXPECT_TRUE(p.Contains(c.waypoints[k + 1], 1e-7));
    }
  }
  EXPECT_GT(found, 5);
}

TEST_F(CorridorTest, StatusesAndBadInput) {
  RegisterNavigationVariants();
  const DynamicRoadmap& rm = *small_->roadmap;
  const auto astar = PathSearches().Create("astar");
  const Vec3 inside = FreePoints(*small_, 1, 2).front();
  const Vec3 off_map(-50, -50, -50);
  EXPECT_EQ(FindCorridor(rm, *astar, off_map, inside).status, CorridorStatus::kStartInNoLeaf);
  EXPECT_EQ(FindCorridor(rm, *astar, inside, off_map).status, CorridorStatus::kGoalInNoLeaf);
  const Corridor same = FindCorridor(rm, *astar, inside, inside);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same.leaves.size(), 1U);
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [&] { FindCorridor(rm, *astar, inside, Vec3(0, std::nan(""), 0)); }, "goal is not finite"));
}

}  // namespace
}  // namespace dfsr::planning
