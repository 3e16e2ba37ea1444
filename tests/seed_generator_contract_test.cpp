// The segment form of the seed-generator contract (GenerateAlong), for every registered
// generator: capability flag, segment contained, exact static safety, inside the box,
// deterministic, the point case equal to Generate, and clear errors on bad input. Also the
// segment-box closest-point routine the repair relies on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/registry.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

using variants::RegisterBuiltinVariants;
using variants::SeedGenerators;

// Distance² from x to the closed box.
double BoxDist2(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  return (x - x.cwiseMax(lo).cwiseMin(hi)).squaredNorm();
}

TEST(SegmentBoxClosest, MatchesDenseSampling) {
  Rng rng(5);
  for (int t = 0; t < 300; ++t) {
    const Vec3 lo(rng.Uniform(-1, 0), rng.Uniform(-1, 0), rng.Uniform(-1, 0));
    const Vec3 hi = lo + Vec3(rng.Uniform(0.1, 1), rng.Uniform(0.1, 1), rng.Uniform(0.1, 1));
    const Vec3 a(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2));
    const Vec3 b =
        t % 10 == 0 ? a : Vec3(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2));
    Vec3 s;
    const Vec3 q = SegmentBoxClosest(a, b, lo, hi, s);
    EXPECT_LE(BoxDist2(q, lo, hi), 1e-24);  // q is in the box.
    const double got = (q - s).squaredNorm();
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 4000; ++k)
      best = std::min(best, BoxDist2(a + (b - a) * (k / 4000.0), lo, hi));
    EXPECT_LE(got, best + 1e-12);
    EXPECT_GE(got, best - 1e-3 * (b - a).norm() - 1e-12);  // Sampling resolution.
    // s lies on the segment.
    EXPECT_NEAR((s - a).norm() + (b - s).norm(), (b - a).norm(), 1e-9);
  }
}

struct SegmentFixture {
  CspaceMap map = CspaceMap::Build(testing::RandomBlockMap(11), 0.2);

  // Segments between two free voxel centres at most `reach` apart (any may touch obstacles).
  std::vector<SegmentSeedRequest> Segments(int count, std::uint64_t seed, double reach) const {
    Rng pick(seed);
    std::vector<SegmentSeedRequest> out;
    while (static_cast<int>(out.size()) < count) {
      const auto i = static_cast<std::size_t>(pick.Below(map.grid.size()));
      if (map.grid.IsBlocked(i)) continue;
      const Vec3 p = map.grid.VoxelCenter(i);
      const Vec3 q = p + Vec3(pick.Uniform(-reach, reach), pick.Uniform(-reach, reach),
                              pick.Uniform(-reach / 3, reach / 3));
      const Index3 v = map.grid.VoxelOf(q);
      if (!map.grid.InBounds(v.x(), v.y(), v.z()) || map.grid.IsBlocked(v.x(), v.y(), v.z()))
        continue;
      SegmentSeedRequest r;
      r.p = p;
      r.q = q;
      Aabb seg;
      seg.Extend(p);
      seg.Extend(q);
      r.box = Aabb::Centered(seg.Center(), 0.5 * seg.Size() + Vec3::Constant(1.5))
                  .Intersection(map.grid.bounds());
      out.push_back(r);
    }
    return out;
  }
};

TEST(SeedGeneratorSegments, CapabilityFlagAndClearRefusal) {
  RegisterBuiltinVariants();
  SegmentFixture f;
  const SegmentSeedRequest req = f.Segments(1, 1, 1.0).front();
  int supporting = 0;
  for (const auto& e : SeedGenerators().entries()) {
    const auto gen = SeedGenerators().Create(e.name);
    Rng r(1);
    if (gen->supports_segments()) {
      ++supporting;
      continue;
    }
    try {
      gen->GenerateAlong(req, f.map, r);
      ADD_FAILURE() << e.name << ": GenerateAlong without a segment form did not throw";
    } catch (const Error& err) {
      EXPECT_NE(std::string(err.what()).find("no segment form"), std::string::npos) << err.what();
    }
  }
  EXPECT_TRUE(SeedGenerators().Create("rils")->supports_segments());
  EXPECT_TRUE(SeedGenerators().Create("firi")->supports_segments());
  EXPECT_FALSE(SeedGenerators().Create("iris")->supports_segments());
  EXPECT_GE(supporting, 2);
}

TEST(SeedGeneratorSegments, ContainedSafeBoundedDeterministic) {
  RegisterBuiltinVariants();
  SegmentFixture f;
  const auto segments = f.Segments(60, 7, 1.6);
  for (const auto& e : SeedGenerators().entries()) {
    const auto gen = SeedGenerators().Create(e.name);
    if (!gen->supports_segments()) continue;
    SCOPED_TRACE(e.name);
    int produced = 0, refused = 0;
    for (const SegmentSeedRequest& req : segments) {
      Rng r1(3), r2(3);
      const auto p = gen->GenerateAlong(req, f.map, r1);
      if (!p) {
        // Only a segment that reaches a blocked cube may be refused: check by dense sampling.
        ++refused;
        bool touches = false;
        const double h = 0.5 * f.map.grid.resolution();
        for (std::size_t i = 0; i < f.map.grid.size() && !touches; ++i) {
          if (!f.map.grid.IsBlocked(i)) continue;
          const Vec3 c = f.map.grid.VoxelCenter(i);
          Vec3 s;
          const Vec3 q =
              SegmentBoxClosest(req.p, req.q, c - Vec3::Constant(h), c + Vec3::Constant(h), s);
          touches = (q - s).norm() < 1e-6;
        }
        EXPECT_TRUE(touches) << "a clear segment was refused";
        continue;
      }
      ++produced;
      const auto again = gen->GenerateAlong(req, f.map, r2);
      ASSERT_TRUE(again.has_value());
      EXPECT_TRUE(*p == *again) << "not deterministic";
      for (int k = 0; k <= 20; ++k)  // The whole segment, not only its ends.
        EXPECT_TRUE(p->Contains(req.p + (req.q - req.p) * (k / 20.0)));
      const Piece piece = Piece::FromPolytope(*p);
      ASSERT_FALSE(piece.empty());
      EXPECT_TRUE(req.box.Padded(1e-9).Contains(piece.geometry.aabb.lo));
      EXPECT_TRUE(req.box.Padded(1e-9).Contains(piece.geometry.aabb.hi));
      EXPECT_EQ(oracle::ExactStaticViolations(piece, f.map), 0U);
    }
    EXPECT_GE(produced, 30) << "refused " << refused;
  }
}

TEST(SeedGeneratorSegments, PointSegmentIsThePointForm) {
  RegisterBuiltinVariants();
  SegmentFixture f;
  for (const auto& e : SeedGenerators().entries()) {
    const auto gen = SeedGenerators().Create(e.name);
    if (!gen->supports_segments()) continue;
    SCOPED_TRACE(e.name);
    for (SegmentSeedRequest req : f.Segments(10, 9, 1.0)) {
      req.q = req.p;
      SeedRequest point;
      point.seed = req.p;
      point.box = req.box;
      Rng r1(4), r2(4);
      const auto a = gen->GenerateAlong(req, f.map, r1);
      const auto b = gen->Generate(point, f.map, r2);
      ASSERT_TRUE(a.has_value());
      ASSERT_TRUE(b.has_value());
      EXPECT_TRUE(*a == *b);
    }
  }
}

TEST(SeedGeneratorSegments, LongSegmentGivesAnElongatedRegion) {
  // An empty corridor: the rils segment ellipsoid is a sphere (no point inside), the region is
  // the box; with obstacles along the corridor the region must still hold the whole segment.
  RegisterBuiltinVariants();
  OccupancyGrid g(Index3(40, 10, 10), Vec3::Zero(), 0.2);
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 10; ++k) {
      g.set(i, 1, k, Cell::kOccupied);
      g.set(i, 8, k, Cell::kOccupied);
    }
  const CspaceMap map = CspaceMap::Build(g, 0.0);
  SegmentSeedRequest req;
  req.p = Vec3(1.1, 1.0, 1.0);
  req.q = Vec3(6.9, 1.0, 1.0);
  req.box = Aabb::FromCorners(Vec3(0.5, 0, 0), Vec3(7.5, 2, 2));
  for (const char* name : {"rils", "firi"}) {
    SCOPED_TRACE(name);
    Rng r(1);
    const auto p = SeedGenerators().Create(name)->GenerateAlong(req, map, r);
    ASSERT_TRUE(p.has_value());
    const Piece piece = Piece::FromPolytope(*p);
    EXPECT_EQ(oracle::ExactStaticViolations(piece, map), 0U);
    EXPECT_GE(piece.geometry.aabb.hi.x() - piece.geometry.aabb.lo.x(), 5.8);
    for (int k = 0; k <= 20; ++k) EXPECT_TRUE(p->Contains(req.p + (req.q - req.p) * (k / 20.0)));
  }
}

TEST(SeedGeneratorSegments, BadInputIsAClearError) {
  RegisterBuiltinVariants();
  SegmentFixture f;
  const SegmentSeedRequest good = f.Segments(1, 2, 1.0).front();
  for (const char* name : {"rils", "firi"}) {
    SCOPED_TRACE(name);
    const auto gen = SeedGenerators().Create(name);
    Rng r(1);
    SegmentSeedRequest bad = good;
    bad.p.x() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(gen->GenerateAlong(bad, f.map, r), Error);
    bad = good;
    bad.q = good.box.hi + Vec3::Constant(0.5);  // An end outside the box.
    EXPECT_THROW(gen->GenerateAlong(bad, f.map, r), Error);
    bad = good;
    bad.box.hi.z() = bad.box.lo.z();  // Degenerate box.
    EXPECT_THROW(gen->GenerateAlong(bad, f.map, r), Error);
    bad = good;
    bad.box.lo = f.map.grid.bounds().lo - Vec3::Constant(1.0);  // Leaves the map.
    EXPECT_THROW(gen->GenerateAlong(bad, f.map, r), Error);
  }
}

TEST(SeedGeneratorSegments, SegmentThroughAnObstacleHasNoPolytope) {
  RegisterBuiltinVariants();
  OccupancyGrid g(Index3(20, 10, 10), Vec3::Zero(), 0.2);
  for (int j = 0; j < 10; ++j)
    for (int k = 0; k < 10; ++k) g.set(10, j, k, Cell::kOccupied);  // A wall.
  const CspaceMap map = CspaceMap::Build(g, 0.0);
  SegmentSeedRequest req;
  req.p = Vec3(1.1, 1.1, 1.1);
  req.q = Vec3(3.1, 1.1, 1.1);
  req.box = map.grid.bounds();
  for (const char* name : {"rils", "firi"}) {
    Rng r(1);
    EXPECT_FALSE(SeedGenerators().Create(name)->GenerateAlong(req, map, r).has_value()) << name;
  }
}

}  // namespace
}  // namespace dfsr
