// The IRIS seed generator on small random maps: exact static safety, the seed inside, the
// ellipsoid inscribed, termination within max_iterations, volume against rils, and the
// seed-on-an-obstacle-face case that only the least-distance step can detect.
#include "dfsr/variants/iris.hpp"
#include "dfsr/variants/exact_safety.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "dfsr/variants/registry.hpp"
#include "dfsr/variants/rils.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr::variants {
namespace {

std::vector<SeedRequest> FreeSeeds(const CspaceMap& map, int count, std::uint64_t seed,
                                   double half = 1.5) {
  Rng pick(seed);
  std::vector<SeedRequest> out;
  while (static_cast<int>(out.size()) < count) {
    const auto idx = static_cast<std::size_t>(pick.Below(map.grid.size()));
    if (map.grid.IsBlocked(idx)) continue;
    SeedRequest req;
    req.seed = map.grid.VoxelCenter(idx);
    req.box = Aabb::Centered(req.seed, Vec3::Constant(half)).Intersection(map.grid.bounds());
    out.push_back(req);
  }
  return out;
}

// |C n| <= d - n·c for every row: the ellipsoid lies in the polytope.
bool Inscribed(const Ellipsoid& e, const Polytope& p) {
  return std::ranges::all_of(p.rows(), [&](const Halfspace& h) {
    return (e.C * h.n).norm() <= h.d - h.n.dot(e.d) + 1e-9;
  });
}

TEST(IrisSeedGenerator, SafeHoldsTheSeedAndBeatsRilsOnMostSeeds) {
  const CspaceMap map = CspaceMap::Build(testing::RandomBlockMap(17), 0.2);
  const Iris iris;
  const Rils rils;
  int larger = 0, total = 0, max_it = 0;
  double ratio_sum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (const SeedRequest& req : FreeSeeds(map, 40, 5)) {
    Rng r1(1), r2(1);
    const auto region = iris.Grow(req, map);
    ASSERT_TRUE(region.has_value());
    const auto viaGenerate = iris.Generate(req, map, r1);
    ASSERT_TRUE(viaGenerate.has_value());
    EXPECT_TRUE(*viaGenerate == region->polytope);
    EXPECT_TRUE(region->polytope.Contains(req.seed));
    EXPECT_LE(region->iterations, IrisOptions{}.max_iterations);
    EXPECT_GE(region->iterations, 1);
    EXPECT_TRUE(Inscribed(region->ellipsoid, region->polytope));
    const Piece a = Piece::FromPolytope(region->polytope);
    EXPECT_EQ(oracle::ExactStaticViolations(a, map), 0U);
    const Piece b = Piece::FromPolytope(*rils.Generate(req, map, r2));
    ++total;
    larger += a.geometry.volume >= b.geometry.volume - 1e-12;
    ratio_sum += a.geometry.volume / b.geometry.volume;
    max_it = std::max(max_it, region->iterations);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "iris vs rils: %d / %d seeds with volume >= rils, mean ratio %.2f, max %d rounds, "
      "%.1f ms per seed (both)\n",
      larger, total, ratio_sum / total, max_it, 1e3 * seconds / total);
  // Measured 40 / 40 here (285 / 300 on the cluster map): assert only three quarters.
  EXPECT_GE(4 * larger, 3 * total);
}

TEST(IrisSeedGenerator, EveryOptionStaysSafe) {
  const CspaceMap map = CspaceMap::Build(testing::RandomBlockMap(23), 0.2);
  std::vector<IrisOptions> opts(4);
  opts[0].max_iterations = 1;
  opts[1].require_seed = false;
  opts[2].start_radius = 1e-4;
  opts[3].volume_tol = 0.0;
  opts[3].max_iterations = 7;
  for (const IrisOptions& o : opts) {
    const Iris iris(o);
    for (const SeedRequest& req : FreeSeeds(map, 12, 9)) {
      const auto region = iris.Grow(req, map);
      ASSERT_TRUE(region.has_value()) << iris.spec();
      EXPECT_LE(region->iterations, o.max_iterations) << iris.spec();
      EXPECT_EQ(oracle::ExactStaticViolations(Piece::FromPolytope(region->polytope), map), 0U)
          << iris.spec();
      if (o.require_seed) {
        EXPECT_TRUE(region->polytope.Contains(req.seed)) << iris.spec();
      }
    }
  }
  IrisOptions bad;
  bad.start_radius = 0.0;
  EXPECT_THROW(Iris{bad}, Error);
}

// A seed on the face of a blocked voxel (its own voxel free): the least distance is zero.
TEST(IrisSeedGenerator, SeedOnAnObstacleFaceGivesNoRegion) {
  const CspaceMap map = CspaceMap::Build(testing::RandomBlockMap(17), 0.2);
  const OccupancyGrid& g = map.grid;
  const Iris iris;
  int tried = 0;
  for (int k = 0; k < g.dims().z() && tried < 5; ++k)
    for (int j = 0; j < g.dims().y() && tried < 5; ++j)
      for (int i = 1; i < g.dims().x() && tried < 5; ++i) {
        // Free voxel with a blocked voxel below it in x: the seed on their shared face.
        if (g.IsBlocked(i, j, k) || !g.IsBlocked(i - 1, j, k)) continue;
        SeedRequest req;
        req.seed = g.VoxelCenter(i, j, k) - Vec3(0.5 * g.resolution(), 0, 0);
        req.box = Aabb::Centered(req.seed, Vec3::Constant(1.0)).Intersection(g.bounds());
        EXPECT_FALSE(iris.Grow(req, map).has_value()) << req.seed.transpose();
        ++tried;
      }
  EXPECT_EQ(tried, 5);
}

TEST(IrisSeedGenerator, SpecIsCanonical) {
  RegisterBuiltinVariants();
  EXPECT_EQ(SeedGenerators().Create("iris")->spec(), SeedGenerators().Canonical("iris"));
  const std::string custom =
      "iris(max_iterations=5,require_seed=false,start_radius=0.001,volume_tol=0.1)";
  EXPECT_EQ(SeedGenerators().Create(custom)->spec(), custom);
  EXPECT_THROW(SeedGenerators().Create("iris(volume_tol=-1)"), Error);
}

}  // namespace
}  // namespace dfsr::variants
