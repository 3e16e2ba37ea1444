// The firi seed generator: the closed-form restrictive step, safety, volume against rils, and
// the iteration counts of both termination modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/firi.hpp"
#include "dfsr/variants/registry.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr::variants {
namespace {

Vec3 RandomVec(Rng& rng, double r) {
  return {rng.Uniform(-r, r), rng.Uniform(-r, r), rng.Uniform(-r, r)};
}

// The restrictive plane holds v, keeps the seed, and no plane with both properties (and the
// origin inside) lies farther from the origin: it is the QP's optimum.
TEST(FiriRestrictivePlane, IsTheWidestPlaneThatKeepsTheSeed) {
  Rng rng(7);
  int restrictive = 0;
  for (int t = 0; t < 2000; ++t) {
    Vec3 v = RandomVec(rng, 3.0);
    if (v.norm() < 1.0) v = v.normalized() * 1.5;  // Obstacle points lie outside the unit ball.
    const Vec3 a = RandomVec(rng, 2.0);
    const Halfspace h = RestrictivePlane(v, a, a);
    ASSERT_NEAR(h.n.norm(), 1.0, 1e-12);
    EXPECT_NEAR(h.SignedDistance(v), 0.0, 1e-9);
    EXPECT_LE(h.SignedDistance(a), 1e-9);
    const bool cut = v.dot(a) > v.squaredNorm();
    if (!cut) {
      EXPECT_NEAR(h.d, v.norm(), 1e-12);  // FIRI's plain tangent plane.
      continue;
    }
    ++restrictive;
    EXPECT_NEAR(h.SignedDistance(a), 0.0, 1e-9);  // The seed constraint is active.
    for (int k = 0; k < 200; ++k) {
      const Vec3 w = RandomVec(rng, 1.0).normalized();
      const double off = w.dot(v);
      if (off > 0 && w.dot(a) <= off) {
        EXPECT_LE(off, h.d + 1e-9);
      }
    }
  }
  EXPECT_GT(restrictive, 10);  // 32 of the 2000 draws trigger it.
}

TEST(FiriRestrictivePlane, SegmentSeedStaysInside) {
  Rng rng(8);
  for (int t = 0; t < 2000; ++t) {
    Vec3 v = RandomVec(rng, 3.0);
    if (v.norm() < 1.0) v = v.normalized() * 1.5;
    const Vec3 a = RandomVec(rng, 2.0), b = RandomVec(rng, 2.0);
    const Halfspace h = RestrictivePlane(v, a, b);
    EXPECT_NEAR(h.SignedDistance(v), 0.0, 1e-9);
    EXPECT_LE(h.SignedDistance(a), 1e-9);
    EXPECT_LE(h.SignedDistance(b), 1e-9);
  }
}

struct Fixture {
  CspaceMap map = CspaceMap::Build(testing::RandomBlockMap(5), 0.2);
  std::vector<SeedRequest> Seeds(int count) const {
    std::vector<SeedRequest> out;
    Rng pick(12);
    while (static_cast<int>(out.size()) < count) {
      const auto idx = static_cast<std::size_t>(pick.Below(map.grid.size()));
      if (map.grid.IsBlocked(idx)) continue;
      SeedRequest req;
      req.seed = map.grid.VoxelCenter(idx);
      req.box = Aabb::Centered(req.seed, Vec3::Constant(1.5)).Intersection(map.grid.bounds());
      out.push_back(req);
    }
    return out;
  }
};

TEST(FiriGenerator, SafeRegionsAtLeastAsLargeAsRilsOnMostSeeds) {
  RegisterBuiltinVariants();
  const Fixture f;
  const auto firi = SeedGenerators().Create("firi");
  const auto rils = SeedGenerators().Create("rils");
  const auto* traced = dynamic_cast<const Firi*>(firi.get());
  ASSERT_NE(traced, nullptr);
  int larger = 0, total = 0, inflations = 0;
  double ratio_sum = 0, seconds = 0;
  for (const SeedRequest& req : f.Seeds(40)) {
    Rng r1(1), r2(1);
    FiriTrace trace;
    const auto t0 = std::chrono::steady_clock::now();
    const auto p = traced->Run(req, f.map, r1, &trace);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto q = rils->Generate(req, f.map, r2);
    ASSERT_TRUE(p.has_value());
    ASSERT_TRUE(q.has_value());
    EXPECT_TRUE(p->Contains(req.seed));
    const Piece pf = Piece::FromPolytope(*p), pr = Piece::FromPolytope(*q);
    EXPECT_EQ(oracle::ExactStaticViolations(pf, f.map), 0U);
    EXPECT_TRUE(req.box.Padded(1e-9).Contains(pf.geometry.aabb.lo));
    EXPECT_TRUE(req.box.Padded(1e-9).Contains(pf.geometry.aabb.hi));
    EXPECT_GE(trace.inflations, 1);
    EXPECT_LE(trace.inflations, 10);
    ++total;
    inflations += trace.inflations;
    larger += pf.geometry.volume >= pr.geometry.volume * (1 - 1e-9);
    ratio_sum += pf.geometry.volume / pr.geometry.volume;
  }
  std::printf(
      "firi vs rils: %d / %d seeds at least as large, mean volume ratio %.3f, "
      "mean inflations %.2f, %.3f ms per region\n",
      larger, total, ratio_sum / total, static_cast<double>(inflations) / total,
      1e3 * seconds / total);
  // Measured: 26 / 40 at least as large, mean ratio 1.63. Robust part only: greedy planes and
  // the repair can make single regions smaller.
  EXPECT_GE(larger, total / 2);
  EXPECT_GT(ratio_sum / total, 1.2);
}

TEST(FiriGenerator, FixedModeRunsTheStatedIterations) {
  RegisterBuiltinVariants();
  const Fixture f;
  for (int n : {1, 2, 4}) {
    const auto gen =
        SeedGenerators().Create("firi(mode=fixed,iterations=" + std::to_string(n) + ")");
    const auto* firi = dynamic_cast<const Firi*>(gen.get());
    ASSERT_NE(firi, nullptr);
    for (const SeedRequest& req : f.Seeds(5)) {
      Rng r(1);
      FiriTrace trace;
      const auto p = firi->Run(req, f.map, r, &trace);
      ASSERT_TRUE(p.has_value());
      EXPECT_EQ(trace.inflations, n);  // GCOPTER's count: n inflations, n - 1 MVIEs.
      EXPECT_EQ(trace.mvies, n - 1);
      EXPECT_EQ(oracle::ExactStaticViolations(Piece::FromPolytope(*p), f.map), 0U);
    }
  }
}

TEST(FiriGenerator, VolumeModeStopsOnTheGainTestOrTheCap) {
  RegisterBuiltinVariants();
  const Fixture f;
  const auto gen = SeedGenerators().Create("firi(max_iterations=3)");
  const auto* firi = dynamic_cast<const Firi*>(gen.get());
  ASSERT_NE(firi, nullptr);
  for (const SeedRequest& req : f.Seeds(10)) {
    Rng r(1);
    FiriTrace trace;
    ASSERT_TRUE(firi->Run(req, f.map, r, &trace).has_value());
    ASSERT_LE(trace.inflations, 3);
    const auto& v = trace.volumes;
    if (trace.inflations < 3) {  // Stopped early: the last MVIE gained less than 2 %.
      ASSERT_GE(v.size(), 2U);
      EXPECT_LT(v.back(), 1.02 * v[v.size() - 2]);
    }
  }
}

TEST(FiriGenerator, SpecIsCanonical) {
  RegisterBuiltinVariants();
  EXPECT_EQ(SeedGenerators().Create("firi")->spec(), SeedGenerators().Canonical("firi"));
  const std::string custom =
      "firi(iterations=3,max_iterations=7,mode=fixed,points=corners,"
      "repair=false,volume_tol=0.05)";
  EXPECT_EQ(SeedGenerators().Create(custom)->spec(), custom);
  EXPECT_THROW(SeedGenerators().Create("firi(mode=forever)"), Error);
  EXPECT_THROW(SeedGenerators().Create("firi(iterations=0)"), Error);
}

}  // namespace
}  // namespace dfsr::variants
