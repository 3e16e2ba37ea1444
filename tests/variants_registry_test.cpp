// The variant registry: specs, typed parameters, clear errors, and a contract test per seam
// over every registered name.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>

#include "dfsr/variants/brute_stabbing.hpp"
#include "dfsr/variants/capabilities.hpp"
#include "dfsr/variants/exact_safety.hpp"
#include "dfsr/variants/registry.hpp"
#include "dfsr/variants/seams.hpp"
#include "support/expect_error.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr::variants {
namespace {

TEST(VariantSpec, ParsesNamesAndParameters) {
  const VariantSpec s = VariantSpec::Parse(" segment_tree( leaf = 8 , depth=3) ");
  EXPECT_EQ(s.name, "segment_tree");
  EXPECT_EQ(s.params.at("leaf"), "8");
  EXPECT_EQ(s.ToString(), "segment_tree(depth=3,leaf=8)");
  EXPECT_EQ(VariantSpec::Parse("brute").ToString(), "brute");
  EXPECT_THROW(VariantSpec::Parse(""), Error);
  EXPECT_THROW(VariantSpec::Parse("x(a=1"), Error);
  EXPECT_THROW(VariantSpec::Parse("x(a)"), Error);
  EXPECT_THROW(VariantSpec::Parse("x(a=1,a=2)"), Error);
}

TEST(Registry, UnknownNamesAndParametersListWhatIsValid) {
  RegisterBuiltinVariants();
  EXPECT_TRUE(testing::ThrowsErrorWith([] { SeedGenerators().Create("nope"); }, "rils"));
  EXPECT_TRUE(
      testing::ThrowsErrorWith([] { SeedGenerators().Create("rils(colour=red)"); }, "points"));
  EXPECT_THROW(SeedGenerators().Create("rils(points=edges)"), Error);
  EXPECT_THROW(RedundancyChecks().Create("vertex(tol=-1)"), Error);
  EXPECT_THROW(RedundancyChecks().Create("vertex(tol=nan)"), Error);
  EXPECT_EQ(GraphUpdaters().Canonical("prior"), "prior(reuse_doors=true,skip_opposite=true)");
  const std::string all = DescribeVariants();
  for (const char* n : {"rils", "vertex", "brute", "rebuild", "local", "prior"})
    EXPECT_NE(all.find(n), std::string::npos) << n;
}

// Every seed generator: seed inside, exact static safety, inside the box, deterministic,
// seed in an obstacle gives no polytope, degenerate boxes are errors.
TEST(SeedGeneratorContract, EveryRegisteredGenerator) {
  RegisterBuiltinVariants();
  const CspaceMap map = CspaceMap::Build(testing::RandomBlockMap(11), 0.2);
  for (const auto& e : SeedGenerators().entries()) {
    SCOPED_TRACE(e.name);
    const auto gen = SeedGenerators().Create(e.name);
    Rng pick(3);
    int tried = 0;
    while (tried < 40) {
      const auto idx = static_cast<std::size_t>(pick.Below(map.grid.size()));
      if (map.grid.IsBlocked(idx)) continue;
      ++tried;
      SeedRequest req;
      req.seed = map.grid.VoxelCenter(idx);
      req.box = Aabb::Centered(req.seed, Vec3::Constant(1.5)).Intersection(map.grid.bounds());
      Rng r1(9), r2(9);
      const auto p = gen->Generate(req, map, r1);
      ASSERT_TRUE(p.has_value());
      const auto q = gen->Generate(req, map, r2);
      ASSERT_TRUE(q.has_value());
      EXPECT_TRUE(*p == *q) << "not deterministic";
      EXPECT_TRUE(p->Contains(req.seed));
      const Piece piece = Piece::FromPolytope(*p);
      EXPECT_TRUE(req.box.Padded(1e-9).Contains(piece.geometry.aabb.lo));
      EXPECT_TRUE(req.box.Padded(1e-9).Contains(piece.geometry.aabb.hi));
      EXPECT_EQ(oracle::ExactStaticViolations(piece, map), 0U);
    }
    // A seed in an obstacle: no polytope.
    for (std::size_t i = 0; i < map.grid.size(); ++i)
      if (map.grid.IsBlocked(i)) {
        SeedRequest req;
        req.seed = map.grid.VoxelCenter(i);
        req.box = Aabb::Centered(req.seed, Vec3::Constant(1.0)).Intersection(map.grid.bounds());
        Rng r(1);
        EXPECT_FALSE(gen->Generate(req, map, r).has_value());
        break;
      }
    SeedRequest bad;
    bad.seed = Vec3(1.1, 1.1, 1.1);
    bad.box = Aabb::FromCorners(Vec3(1.1, 0.5, 0.5), Vec3(1.1, 2, 2));
    Rng r(1);
    EXPECT_THROW(gen->Generate(bad, map, r), Error);
    bad.box = Aabb::FromCorners(Vec3(0.5, 0.5, 0.5), Vec3(2, 2, 2));
    bad.seed.x() = std::numeric_limits<double>::infinity();
    EXPECT_THROW(gen->Generate(bad, map, r), Error);
  }
}

// An empty map: the generator returns the box itself.
TEST(SeedGeneratorContract, EmptyObstacleSetGivesTheBox) {
  RegisterBuiltinVariants();
  const CspaceMap map = CspaceMap::Build(OccupancyGrid(Index3(20, 20, 10), Vec3::Zero(), 0.2), 0.2);
  for (const auto& e : SeedGenerators().entries()) {
    const auto gen = SeedGenerators().Create(e.name);
    SeedRequest req;
    req.seed = Vec3(2.1, 2.1, 1.1);
    req.box = Aabb::FromCorners(Vec3(1, 1, 0.5), Vec3(3, 3.5, 1.5));
    Rng r(1);
    const auto p = gen->Generate(req, map, r);
    ASSERT_TRUE(p.has_value()) << e.name;
    const Piece piece = Piece::FromPolytope(*p);
    EXPECT_NEAR(piece.geometry.volume, 2.0 * 2.5 * 1.0, 1e-9) << e.name;
  }
}

// Every redundancy check agrees with exact containment by vertices on random pieces.
TEST(RedundancyCheckContract, EveryRegisteredCheckAgreesOnRandomDecompositions) {
  RegisterBuiltinVariants();
  auto s = testing::BuildSmallRoadmap(21);
  const auto& roots = s.poly.polytopes;
  Rng rng(4);
  for (const auto& e : RedundancyChecks().entries()) {
    const auto check = RedundancyChecks().Create(e.name);
    int contained = 0, not_contained = 0;
    for (int t = 0; t < 300; ++t) {
      const Piece& p = roots[rng.Below(roots.size())];
      const Obb box = Obb::FromYaw(
          p.geometry.centroid + Vec3(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3), 0),
          rng.Uniform(-3, 3),
          Vec3(rng.Uniform(0.1, 0.5), rng.Uniform(0.1, 0.5), rng.Uniform(0.1, 0.5)));
      std::vector<Piece> pieces;
      for (const Halfspace& f : box.Faces()) {
        Piece q = p.Clipped(f.Flipped());
        if (!q.empty() && q.geometry.volume > 1e-6) pieces.push_back(std::move(q));
      }
      for (const Piece& a : pieces)
        for (const Piece& b : pieces) {
          bool truth = true;
          for (const Vec3& v : a.geometry.vertices) truth = truth && b.poly.Contains(v, 1e-9);
          const bool got = check->Contains(a, b);
          if (RedundancyChecks().CapabilitiesOf(e.name).Provides(Capability::kExactContainment))
            EXPECT_EQ(got, truth) << e.name;
          else  // A baseline may miss a containment but never claim a false one.
            EXPECT_TRUE(!got || truth) << e.name;
          (truth ? contained : not_contained)++;
        }
    }
    EXPECT_GT(contained, 0);
    EXPECT_GT(not_contained, 0);
  }
}

// n boxes with centres in [0, side]^2 x [0, 5] m and half-sizes up to 3 x 3 x 2 m.
std::vector<Aabb> RandomBoxes(Rng& rng, int n, double side) {
  std::vector<Aabb> boxes;
  for (int i = 0; i < n; ++i) {
    const Vec3 c(rng.Uniform(0, side), rng.Uniform(0, side), rng.Uniform(0, 5));
    boxes.push_back(
        Aabb::Centered(c, Vec3(rng.Uniform(0.1, 3), rng.Uniform(0.1, 3), rng.Uniform(0.1, 2))));
  }
  return boxes;
}

// Every stabbing index agrees with a brute-force scan on random boxes.
TEST(StabbingIndexContract, EveryRegisteredIndexAgreesWithAScan) {
  RegisterBuiltinVariants();
  Rng rng(8);
  const std::vector<Aabb> boxes = RandomBoxes(rng, 500, 50.0);
  for (const auto& e : StabbingIndexes().entries()) {
    const auto index = StabbingIndexes().Create(e.name);
    index->Build(boxes);
    for (int q = 0; q < 300; ++q) {
      const Vec3 p(rng.Uniform(-1, 51), rng.Uniform(-1, 51), rng.Uniform(-1, 6));
      std::vector<int> got, want;
      index->QueryPoint(p, got);
      for (std::size_t i = 0; i < boxes.size(); ++i)
        if (boxes[i].Contains(p)) want.push_back(static_cast<int>(i));
      EXPECT_EQ(got, want) << e.name;
      const Aabb qb =
          Aabb::Centered(p, Vec3(rng.Uniform(0, 2), rng.Uniform(0, 2), rng.Uniform(0, 1)));
      got.clear();
      want.clear();
      index->QueryBox(qb, got);
      for (std::size_t i = 0; i < boxes.size(); ++i)
        if (boxes[i].Overlaps(qb)) want.push_back(static_cast<int>(i));
      EXPECT_EQ(got, want) << e.name;
    }
    std::vector<int> out;
    EXPECT_THROW(index->QueryPoint(Vec3(std::nan(""), 0, 0), out), Error);
  }
}

// Every query returns roots whose AABB meets the box's AABB, ascending and once each; an exact
// query returns every root whose AABB meets the box's AABB (the index's exact answer), and an
// inexact one a subset that contains every root holding a sample corner of the box.
TEST(StabbingQueryContract, EveryRegisteredQuery) {
  RegisterBuiltinVariants();
  Rng rng(9);
  const std::vector<Aabb> boxes = RandomBoxes(rng, 400, 30.0);
  const auto index = StabbingIndexes().Create("brute");
  index->Build(boxes);
  for (const auto& e : StabbingQueries().entries()) {
    const auto query = StabbingQueries().Create(e.name);
    for (int q = 0; q < 200; ++q) {
      const Obb box = Obb::FromYaw(Vec3(rng.Uniform(0, 30), rng.Uniform(0, 30), rng.Uniform(0, 5)),
                                   rng.Uniform(-3, 3), Vec3(rng.Uniform(0.1, 1), 0.4, 0.8));
      std::vector<int> got, all;
      query->Candidates(*index, box, got);
      ASSERT_TRUE(std::is_sorted(got.begin(), got.end())) << e.name;
      ASSERT_TRUE(std::adjacent_find(got.begin(), got.end()) == got.end()) << e.name;
      for (std::size_t i = 0; i < boxes.size(); ++i)
        if (boxes[i].Overlaps(box.Bounds())) all.push_back(static_cast<int>(i));
      ASSERT_TRUE(std::includes(all.begin(), all.end(), got.begin(), got.end())) << e.name;
      if (StabbingQueries().CapabilitiesOf(e.name).Provides(Capability::kExactQuery)) {
        ASSERT_EQ(got, all) << e.name;
      }
      for (const Vec3& c : box.Corners())
        for (std::size_t i = 0; i < boxes.size(); ++i)
          if (boxes[i].Contains(c)) {
            ASSERT_TRUE(std::binary_search(got.begin(), got.end(), static_cast<int>(i))) << e.name;
          }
    }
  }
}

// A query the index cannot answer is refused naming both, with the fix (a stand-in index
// declared without point queries: not registered, so its declaration is given).
TEST(StabbingQueryContract, RefusesAnIndexWithoutTheCapability) {
  RegisterBuiltinVariants();
  SeamSpecs specs;
  specs.Set(Seam::kStabbing, "brute").Set(Seam::kQuery, "box");
  std::array<Capabilities, kSeamCount> declared;
  declared[static_cast<std::size_t>(Seam::kStabbing)] = {{Capability::kBoxQueries}, {}};
  declared[static_cast<std::size_t>(Seam::kQuery)] = CapabilitiesOf(Seam::kQuery, "box");
  EXPECT_EQ(Incompatibility(specs, declared), "");
  specs.Set(Seam::kQuery, "points");
  declared[static_cast<std::size_t>(Seam::kQuery)] = CapabilitiesOf(Seam::kQuery, "points");
  EXPECT_EQ(Incompatibility(specs, declared),
            "stabbing query 'points(spacing=0.1)' needs point queries, which stabbing index "
            "'brute' does not give; use a stabbing index with point queries, or --query box");
  // Every registered index answers both kinds.
  for (const std::string& name : StabbingIndexes().names()) {
    specs.Set(Seam::kStabbing, name);
    EXPECT_EQ(Incompatibility(specs), "") << name;
  }
}

// The updater that reuses doors needs largest-ball doors only with reuse_doors=true: the
// declaration depends on parameters. Seams without a spec are not checked.
TEST(Capabilities, DependOnParametersAndSkipMissingSeams) {
  RegisterBuiltinVariants();
  SeamSpecs specs;
  specs.Set(Seam::kDoor, "centroid");
  EXPECT_EQ(Incompatibility(specs), "");
  specs.Set(Seam::kGraphUpdate, "prior(reuse_doors=false)");
  EXPECT_EQ(Incompatibility(specs), "");
  specs.Set(Seam::kGraphUpdate, "prior");
  const std::string why = Incompatibility(specs);
  EXPECT_NE(why.find("reuses largest-ball doors"), std::string::npos) << why;
  EXPECT_NE(why.find("door point 'centroid'"), std::string::npos) << why;
  EXPECT_NE(why.find("use --door chebyshev, or prior(reuse_doors=false)"), std::string::npos)
      << why;
  try {
    RequireCompatible(specs);
    FAIL() << "RequireCompatible accepted it";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), why);
  }
  specs.Set(Seam::kDoor, "chebyshev");
  EXPECT_NO_THROW(RequireCompatible(specs));
  EXPECT_TRUE(CapabilitiesOf(Seam::kQuery, "box").Provides(Capability::kExactQuery));
  EXPECT_FALSE(CapabilitiesOf(Seam::kQuery, "points").Provides(Capability::kExactQuery));
}

// The registry stamps every variant with its canonical spec: no variant writes its own.
TEST(Registry, StampsEveryCreatedVariantWithItsCanonicalSpec) {
  RegisterBuiltinVariants();
  for (const SeamInfo& info : Seams()) {
    for (const std::string& name : VariantNames(info.seam)) {
      const std::string spec = WithRegistry(
          info.seam, [&](const auto& r) -> std::string { return r.Create(name)->spec(); });
      EXPECT_EQ(spec, CanonicalSpec(info.seam, name)) << info.key << " " << name;
    }
  }
  EXPECT_EQ(StabbingIndexes().Create("segment_tree( leaf = 16 )")->spec(), "segment_tree(leaf=16)");
  EXPECT_EQ(StabbingQueries().Create("points(spacing=0.25)")->spec(), "points(spacing=0.25)");
  const BruteStabbing direct;  // Not created by a registry.
  EXPECT_EQ(direct.spec(), SeamVariant::kUnregistered);
}

// Every door point lies in both pieces with the clearance the adjacency threshold promises
// for the ball centre, and at least inside both pieces for every other rule.
TEST(DoorPointContract, EveryRegisteredDoorLiesInBothPieces) {
  RegisterBuiltinVariants();
  Rng rng(10);
  LpWorkspace ws;
  for (const auto& e : DoorPoints().entries()) {
    const auto door = DoorPoints().Create(e.name);
    int tested = 0;
    for (int t = 0; t < 300; ++t) {
      const Vec3 c(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2));
      const Piece a = Piece::FromPolytope(Polytope::FromAabb(
          Aabb::Centered(Vec3::Zero(), Vec3(rng.Uniform(0.5, 2), rng.Uniform(0.5, 2), 1))));
      const Piece b = Piece::FromPolytope(
          Polytope::FromAabb(Aabb::Centered(c, Vec3(rng.Uniform(0.5, 2), rng.Uniform(0.5, 2), 1))));
      const ChebyshevBall ball = ChebyshevOfIntersection(a.poly, b.poly, rng, ws);
      if (ball.radius < 1e-3) continue;
      ++tested;
      const Vec3 p = door->Compute(a, b, ball);
      EXPECT_TRUE(a.poly.Contains(p, 1e-9) && b.poly.Contains(p, 1e-9)) << e.name;
      if (DoorPoints().CapabilitiesOf(e.name).Provides(Capability::kBallCentreDoors)) {
        EXPECT_LE((p - ball.center).norm(), 1e-12) << e.name;
      }
    }
    EXPECT_GT(tested, 100) << e.name;
  }
}

}  // namespace
}  // namespace dfsr::variants
