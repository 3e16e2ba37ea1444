// The redundancy checks against each other: every exact check gives the same answers on random
// decompositions and on hand-made degenerate cases; the "none" baseline keeps more pieces than
// a real check while the roadmap stays correct.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/roadmap/oracles.hpp"
#include "dfsr/variants/vertex_redundancy.hpp"
#include "random_polytopes.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr::variants {
namespace {

std::vector<std::unique_ptr<RedundancyCheck>> ExactChecks() {
  RegisterBuiltinVariants();
  std::vector<std::unique_ptr<RedundancyCheck>> out;
  for (const char* name : {"vertex", "lp", "cgal"}) out.push_back(RedundancyChecks().Create(name));
  return out;
}

Piece BoxPiece(const Vec3& lo, const Vec3& hi) {
  return Piece::FromPolytope(Polytope::FromAabb(Aabb::FromCorners(lo, hi)));
}

// A random bounded polytope around c: 12 random tangent planes inside a 2 m box.
Piece RandomPiece(Rng& rng, const Vec3& c) {
  return Piece::FromPolytope(testing::RandomTangentSolid(rng, c, 12, 0.4));
}

// The pieces Algorithm 2 makes of p for a box: p beyond each of the box's faces.
std::vector<Piece> Decompose(const Piece& p, const Obb& box) {
  std::vector<Piece> pieces;
  for (const Halfspace& f : box.Faces()) {
    Piece q = p.Clipped(f.Flipped());
    if (!q.empty() && q.geometry.volume > 1e-6) pieces.push_back(std::move(q));
  }
  return pieces;
}

TEST(RedundancyCheck, SpecsAreCanonicalAndOnlyNoneIsInexact) {
  RegisterBuiltinVariants();
  for (const auto& e : RedundancyChecks().entries()) {
    const auto check = RedundancyChecks().Create(e.name);
    EXPECT_EQ(check->spec(), RedundancyChecks().Canonical(e.name));
    EXPECT_EQ(RedundancyChecks().CapabilitiesOf(e.name).Provides(Capability::kExactContainment),
              e.name != "none")
        << e.name;
  }
  EXPECT_EQ(RedundancyChecks().Create("lp(tol=0.001)")->spec(), "lp(tol=0.001)");
  EXPECT_THROW(RedundancyChecks().Create("cgal(tol=-1)"), Error);
}

TEST(RedundancyCheck, ExactChecksAgreeOnRandomDecompositions) {
  const auto checks = ExactChecks();
  Rng rng(17);
  int contained = 0, not_contained = 0;
  for (int t = 0; t < 120; ++t) {
    const Piece p = RandomPiece(rng, Vec3(rng.Uniform(0, 5), rng.Uniform(0, 5), 1.0));
    const Obb box =
        Obb::FromYaw(p.geometry.centroid + Vec3(rng.Uniform(-0.4, 0.4), rng.Uniform(-0.4, 0.4), 0),
                     rng.Uniform(-3, 3),
                     Vec3(rng.Uniform(0.1, 0.7), rng.Uniform(0.1, 0.7), rng.Uniform(0.1, 0.7)));
    const std::vector<Piece> pieces = Decompose(p, box);
    for (const Piece& a : pieces)
      for (const Piece& b : pieces) {
        const bool want = checks[0]->Contains(a, b);
        for (const auto& c : checks) EXPECT_EQ(c->Contains(a, b), want) << c->spec();
        (want ? contained : not_contained)++;
      }
  }
  // Off-diagonal containments must occur, or the agreement says little.
  EXPECT_GT(contained, 200);
  EXPECT_GT(not_contained, 200);
}

// The vertex check's verdict as the plain scan gives it: every vertex against every row of b,
// in order. Its own code, not the check's (which takes b's last row first).
bool EveryVertexEveryRow(const Piece& a, const Piece& b, double tol) {
  if (a.empty() || b.empty()) return false;
  const Aabb box = b.geometry.aabb.Padded(std::max(tol, 1e-9));
  if (!box.Contains(a.geometry.aabb.lo) || !box.Contains(a.geometry.aabb.hi)) return false;
  for (const Vec3& v : a.geometry.vertices)
    for (const Halfspace& h : b.poly.rows())
      if (h.n.dot(v) - h.d > tol) return false;
  return true;
}

// "vertex" tests b's last row over every vertex before the others: the same verdict as the
// plain scan on siblings of a decomposition (where the last row is the cut) and on pairs that
// only a row other than the last rejects, by less or more than the tolerance.
TEST(RedundancyCheck, VertexSameVerdictsAsEveryVertexEveryRow) {
  RegisterBuiltinVariants();
  Rng rng(29);
  int yes = 0, no = 0, not_by_the_last_row = 0;
  for (const double tol : {0.0, 1e-9, 1e-4}) {
    const VertexRedundancy check(tol);
    auto expect_same = [&](const Piece& a, const Piece& b) {
      const bool want = EveryVertexEveryRow(a, b, tol);
      EXPECT_EQ(check.Contains(a, b), want) << "tol " << tol;
      (want ? yes : no)++;
      if (want || b.empty()) return;
      const Halfspace& last = b.poly.rows().back();
      bool last_accepts = true;
      for (const Vec3& v : a.geometry.vertices) last_accepts &= last.n.dot(v) - last.d <= tol;
      if (last_accepts) ++not_by_the_last_row;
    };
    for (int t = 0; t < 80; ++t) {
      const Piece p = RandomPiece(rng, Vec3(rng.Uniform(0, 5), rng.Uniform(0, 5), 1.0));
      const Obb box = Obb::FromYaw(
          p.geometry.centroid + Vec3(rng.Uniform(-0.4, 0.4), rng.Uniform(-0.4, 0.4), 0),
          rng.Uniform(-3, 3),
          Vec3(rng.Uniform(0.1, 0.7), rng.Uniform(0.1, 0.7), rng.Uniform(0.1, 0.7)));
      const std::vector<Piece> pieces = Decompose(p, box);
      for (const Piece& a : pieces) {
        expect_same(a, p);
        for (const Piece& b : pieces) expect_same(a, b);
      }
      // b's row k moved in by delta: b's own vertices stand delta out of a's row k and out of
      // no other (rows are irredundant), so only row k, not the last, can reject b in a.
      const auto rows = p.poly.rows();
      for (const double delta : {0.5, 1.0, 2.0, 1e3}) {
        const std::size_t k = rng.Below(rows.size() - 1);
        const double shift = std::max(tol, 1e-9) * delta;
        Polytope moved;
        for (std::size_t i = 0; i < rows.size(); ++i)
          moved.AddUnitRow({rows[i].n, rows[i].d - (i == k ? shift : 0.0)});
        const Piece in = Piece::FromPolytope(moved);
        if (in.empty()) continue;
        expect_same(p, in);
        expect_same(in, p);
      }
    }
  }
  EXPECT_GT(yes, 300);
  EXPECT_GT(no, 300);
  EXPECT_GT(not_by_the_last_row, 100);  // The second pass decides these.
}

struct HandCase {
  const char* what;
  Piece a, b;
  bool a_in_b;
};

std::vector<HandCase> HandCases() {
  const Piece unit = BoxPiece(Vec3::Zero(), Vec3::Ones());
  const Vec3 oblique = Vec3(1, 2, 3).normalized();
  return {
      {"identical", unit, unit, true},
      {"half sharing five faces", unit.Clipped({Vec3::UnitX(), 0.5}), unit, true},
      {"oblique cut sharing faces", unit.Clipped({oblique, oblique.dot(Vec3::Constant(0.5))}), unit,
       true},
      {"whole in its half", unit, unit.Clipped({Vec3::UnitX(), 0.5}), false},
      {"touching along a face", BoxPiece(Vec3(1, 0, 0), Vec3(2, 1, 1)), unit, false},
      {"touching along an edge", BoxPiece(Vec3(1, 1, 0), Vec3(2, 2, 1)), unit, false},
      {"sliver inside on a face", unit.Clipped({-Vec3::UnitX(), -(1 - 1e-6)}), unit, true},
      {"sliver 1e-6 m out of a face", BoxPiece(Vec3(0.5, 0, 0), Vec3(1 + 1e-6, 1, 1)), unit, false},
      {"thin oblique sliver inside", unit.Clipped({oblique, 1e-4}), unit, true},
  };
}

TEST(RedundancyCheck, ExactChecksAgreeOnHandCases) {
  const auto checks = ExactChecks();
  const auto none = RedundancyChecks().Create("none");
  for (const HandCase& h : HandCases()) {
    ASSERT_FALSE(h.a.empty()) << h.what;
    for (const auto& c : checks)
      EXPECT_EQ(c->Contains(h.a, h.b), h.a_in_b) << h.what << " " << c->spec();
    EXPECT_FALSE(none->Contains(h.a, h.b)) << h.what;
  }
}

// Below the tolerance the exact check differs from the tolerant ones, unless given the same tol.
TEST(RedundancyCheck, CgalIsExactUnlessGivenATolerance) {
  RegisterBuiltinVariants();
  const Piece unit = BoxPiece(Vec3::Zero(), Vec3::Ones());
  const Piece out = BoxPiece(Vec3(0.5, 0, 0), Vec3(1 + 1e-12, 1, 1));
  EXPECT_TRUE(RedundancyChecks().Create("vertex")->Contains(out, unit));
  EXPECT_TRUE(RedundancyChecks().Create("lp")->Contains(out, unit));
  EXPECT_FALSE(RedundancyChecks().Create("cgal")->Contains(out, unit));
  EXPECT_TRUE(RedundancyChecks().Create("cgal(tol=1e-9)")->Contains(out, unit));
}

// A check's tolerance holds for the whole check, the AABB pre-test included: a piece that
// stands 5e-5 m out of the other (inside a 1e-4 tolerance, outside the other's AABB) is
// contained for tol=1e-4 and not for the default 1e-9.
TEST(RedundancyCheck, PreTestUsesTheChecksTolerance) {
  RegisterBuiltinVariants();
  const Piece unit = BoxPiece(Vec3::Zero(), Vec3::Ones());
  const Piece out = BoxPiece(Vec3(0.5, 0, 0), Vec3(1 + 5e-5, 1, 1));
  for (const char* name : {"vertex", "lp", "cgal"}) {
    const std::string tolerant = std::string(name) + "(tol=0.0001)";
    EXPECT_TRUE(RedundancyChecks().Create(tolerant)->Contains(out, unit)) << tolerant;
    EXPECT_FALSE(RedundancyChecks().Create(name)->Contains(out, unit)) << name;
    EXPECT_EQ(RedundancyChecks().Create(tolerant)->tolerance(), 1e-4) << tolerant;
  }
  EXPECT_EQ(RedundancyChecks().Create("none")->tolerance(), 0.0);
}

// A check whose own test accepts every pair: its Contains is the AABB pre-test alone.
class PreTestOnly final : public RedundancyCheck {
 public:
  explicit PreTestOnly(double tol) : RedundancyCheck(tol) {}

 protected:
  bool DoContains(const Piece&, const Piece&) const override { return true; }
};

// Aabb::ContainsPadded, the pre-test of Contains, against Aabb's own Padded and Contains (the
// pre-test as it was written before it moved inline), on AABBs set at, just inside and just
// outside the padded bounds in each coordinate, at random, and with a NaN coordinate.
TEST(RedundancyCheck, InlinePreTestSameAsPaddedContains) {
  Rng rng(1224);
  int accepted = 0, rejected = 0, nans = 0;
  for (const double tol : {0.0, 1e-12, 1e-9, 1e-4, 0.3}) {
    const PreTestOnly check(tol);
    const double pad = std::max(tol, 1e-9);
    for (int trial = 0; trial < 4000; ++trial) {
      const Piece b = RandomPiece(rng, Vec3(rng.Uniform(-5, 5), rng.Uniform(-5, 5), 0));
      Piece a = b;  // Non-empty; only its AABB is read.
      const Aabb& bb = b.geometry.aabb;
      Aabb& ab = a.geometry.aabb;
      for (int i = 0; i < 3; ++i) {
        const double lo = bb.lo[i] - pad, hi = bb.hi[i] + pad;
        // Each bound at random: the padded bound itself, one ulp either side, or anywhere.
        auto pick = [&](double bound) {
          switch (rng.Below(6)) {
            case 0:
              return bound;
            case 1:
              return std::nextafter(bound, -1e300);
            case 2:
              return std::nextafter(bound, 1e300);
            case 3:
              return rng.Below(8) == 0 ? std::numeric_limits<double>::quiet_NaN() : bound;
            default:
              return rng.Uniform(lo - 0.1, hi + 0.1);
          }
        };
        ab.lo[i] = pick(rng.Below(2) ? lo : hi);
        ab.hi[i] = pick(rng.Below(2) ? hi : lo);
      }
      const Aabb box = bb.Padded(pad);
      const bool want = box.Contains(ab.lo) && box.Contains(ab.hi);
      ASSERT_EQ(bb.ContainsPadded(ab, pad), want) << "tol " << tol << " trial " << trial;
      ASSERT_EQ(check.Contains(a, b), want) << "tol " << tol << " trial " << trial;
      nans += ab.lo.array().isNaN().any() || ab.hi.array().isNaN().any() ? 1 : 0;
      (want ? accepted : rejected) += 1;
    }
    const Piece unit = BoxPiece(Vec3::Zero(), Vec3::Ones());
    EXPECT_FALSE(check.Contains(Piece{}, unit));  // An empty piece: false, as before.
    EXPECT_FALSE(check.Contains(unit, Piece{}));
    EXPECT_TRUE(check.Contains(unit, unit));
  }
  EXPECT_GT(accepted, 500);
  EXPECT_GT(rejected, 500);
  EXPECT_GT(nans, 100);
}

// Places the same obstacles in roadmaps built with `redundancy`; returns the pieces kept.
std::size_t PiecesKept(const std::string& redundancy) {
  auto s = testing::BuildSmallRoadmap(5, "prior", "rils", "brute", redundancy);
  DynamicRoadmap& rm = *s.roadmap;
  const int o = rm.AddObstacle();
  Rng rng(23);
  std::size_t kept = 0;
  for (int event = 0; event < 12; ++event) {
    rm.Restore(o);
    const Vec3 c(rng.Uniform(1, 7), rng.Uniform(1, 7), rng.Uniform(0.5, 2.5));
    rm.Place(o, Obb::FromYaw(c, rng.Uniform(-3, 3), Vec3(0.3, 0.25, 0.5)));
    kept += rm.last_counters().pieces_kept;
    rm.UpdateGraph();
    EXPECT_TRUE(CompareWithRebuilt(rm).empty()) << redundancy << " event " << event;
  }
  return kept;
}

TEST(RedundancyCheck, NoneKeepsMorePiecesThanVertexAndStaysCorrect) {
  EXPECT_GT(PiecesKept("none"), PiecesKept("vertex"));
}

// Rough cost per Contains call on decomposition pieces whose AABBs nest (not a benchmark: run by
// hand with
// --gtest_also_run_disabled_tests).
TEST(RedundancyCheck, DISABLED_RoughCostPerCall) {
  RegisterBuiltinVariants();
  Rng rng(3);
  std::vector<std::pair<Piece, Piece>> pairs;
  while (pairs.size() < 2000) {
    const Piece p = RandomPiece(rng, Vec3(2, 2, 1));
    const auto pieces = Decompose(p, Obb::FromYaw(p.geometry.centroid, rng.Uniform(-3, 3),
                                                  Vec3::Constant(rng.Uniform(0.1, 0.6))));
    for (const Piece& a : pieces)
      for (const Piece& b : pieces)
        if (&a != &b && b.geometry.aabb.ContainsPadded(a.geometry.aabb, 1e-9))
          pairs.emplace_back(a, b);  // Only pairs past the seam's AABB pre-test.
  }
  for (const char* name : {"vertex", "lp", "cgal"}) {
    const auto check = RedundancyChecks().Create(name);
    const auto t0 = std::chrono::steady_clock::now();
    int yes = 0;
    for (const auto& [a, b] : pairs) yes += check->Contains(a, b) ? 1 : 0;
    const std::chrono::duration<double, std::micro> dt = std::chrono::steady_clock::now() - t0;
    std::printf("%-6s %8.2f us/call (%d of %zu contained)\n", name, dt.count() / pairs.size(), yes,
                pairs.size());
  }
}

}  // namespace
}  // namespace dfsr::variants
