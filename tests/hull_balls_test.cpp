// BallBetween and HullBallsProveMeet (DynamicRoadmap::Meets' certificates that settle a meet
// without the overlap LP) against the overlap LP itself on random pieces and boxes: every
// certified ball fits (never wider than the LP's largest ball), and a certified meet is one
// the LP confirms. A deliberately wrong certificate is caught by the same check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <span>
#include <vector>

#include "dfsr/geometry/lp.hpp"
#include "dfsr/geometry/obb.hpp"
#include "dfsr/roadmap/piece.hpp"
#include "random_polytopes.hpp"

namespace dfsr {
namespace {

struct Case {
  Piece piece;
  Obb box;
  double lp_radius = 0;  // The largest ball in piece ∩ box (the overlap LP).
};

// A random piece and a random box around a point near it (inside, straddling or outside).
Case RandomCase(Rng& rng) {
  Case c;
  c.piece =
      Piece::FromPolytope(testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(12))).poly);
  const PolytopeGeometry& g = c.piece.geometry;
  const Vec3 at = g.centroid + g.radius * rng.Uniform(0, 1.3) * testing::RandomUnit(rng);
  c.box = Obb{at, testing::RandomRotation(rng),
              Vec3(rng.Uniform(0.02, 2), rng.Uniform(0.02, 2), rng.Uniform(0.02, 2))};
  Rng lp_rng(7);
  LpWorkspace ws;
  c.lp_radius = std::max(
      0.0, ChebyshevOfIntersection(c.piece.poly, c.box.AsPolytope(), lp_rng, ws, 1e3, c.box.center)
               .radius);
  return c;
}

using BallFn = std::function<double(const Vec3&, double, const Vec3&, double)>;

// How many vertex and corner certificates (made by `ball`) claim a ball wider than the LP's.
int CountOversizedBalls(const BallFn& ball, int trials, int* fired) {
  Rng rng(2212);
  int oversized = 0;
  for (int t = 0; t < trials; ++t) {
    const Case c = RandomCase(rng);
    if (c.piece.empty()) continue;
    const auto faces = c.box.Faces();
    const Vec3& q = c.piece.geometry.centroid;
    const double rho = -c.piece.poly.MaxViolation(q);
    auto check = [&](double r) {
      if (r > 0) ++*fired;
      if (r > c.lp_radius + 1e-9) ++oversized;
    };
    for (const Vec3& v : c.piece.geometry.vertices) {
      double depth = 1e300;
      for (const Halfspace& f : faces) depth = std::min(depth, -f.SignedDistance(v));
      check(ball(v, depth, q, rho));
    }
    for (const Vec3& k : c.box.Corners())
      check(ball(k, -c.piece.poly.MaxViolation(k), c.box.center, c.box.half.minCoeff()));
  }
  return oversized;
}

TEST(HullBalls, EveryCertifiedBallFitsInTheIntersection) {
  int fired = 0;
  EXPECT_EQ(CountOversizedBalls(BallBetween, 3000, &fired), 0);
  EXPECT_GT(fired, 1000);  // The certificates do fire on these cases.
}

TEST(HullBalls, AWrongCertificateIsCaught) {
  // Without the inner ball's radius in the step (t = depth / |q - v|) the ball may leave B.
  const BallFn wrong = [](const Vec3& v, double depth, const Vec3& q, double rho) {
    if (!(depth > 0) || !(rho > 0)) return 0.0;
    return std::min(1.0, depth / (q - v).norm()) * rho;
  };
  int fired = 0;
  EXPECT_GT(CountOversizedBalls(wrong, 3000, &fired), 0);
}

TEST(HullBalls, ProvenMeetsAreTheLpsVerdict) {
  Rng rng(99);
  int proven = 0, unproven_meets = 0;
  for (int t = 0; t < 4000; ++t) {
    const Case c = RandomCase(rng);
    if (c.piece.empty()) continue;
    // Tolerances around the LP's radius, so the verdict is close to the threshold.
    const double tol = c.lp_radius * rng.Uniform(0.3, 1.1);
    const bool lp_meets = c.lp_radius > tol;
    const auto faces = c.box.Faces();
    const auto corners = c.box.Corners();
    if (HullBallsProveMeet(c.piece, faces, corners, c.box.center, c.box.half.minCoeff(), tol)) {
      ++proven;
      EXPECT_TRUE(lp_meets) << "trial " << t << ": tol " << tol << ", LP radius " << c.lp_radius;
    } else if (lp_meets) {
      ++unproven_meets;  // Left to the LP: a sufficient test, not an exact one.
    }
  }
  EXPECT_GT(proven, 200);
  EXPECT_GT(unproven_meets, 0);
}

// HullBallsProveMeet as it was with every corner's depth taken in full (-MaxViolation): its
// corner scan now stops once the corner is too shallow to prove a meet.
bool FullCornerScan(const Piece& piece, std::span<const Halfspace, 6> faces,
                    std::span<const Vec3, 8> corners, const Vec3& center, double inscribed,
                    double tol, bool* by_corner) {
  *by_corner = false;
  const double need = tol * (1 + 1e-6) + 1e-9;
  const Vec3& q = piece.geometry.centroid;
  const double rho = -piece.poly.MaxViolation(q);
  if (rho > need) {
    for (const Vec3& v : piece.geometry.vertices) {
      double depth = -faces[0].SignedDistance(v);
      for (std::size_t k = 1; k < 6 && depth > need; ++k)
        depth = std::min(depth, -faces[k].SignedDistance(v));
      if (depth > need && BallBetween(v, depth, q, rho) > need) return true;
    }
  }
  if (inscribed > need)
    for (const Vec3& c : corners)
      if (BallBetween(c, -piece.poly.MaxViolation(c), center, inscribed) > need)
        return *by_corner = true;
  return false;
}

// The same verdicts, with tolerances drawn at random and at each corner's own certified ball
// (a few ulps either side, where a too-eager stop would change the answer).
// The box-centre ball as Meets wrote it before the scan stopped early, against
// CentreBallProvesMeet, on random pieces and boxes, with tol at random, 0, negative and at the
// centre's own depth (and one ulp either side), where the stop decides.
TEST(HullBalls, CentreBallSameVerdictAsTheFullMaxViolation) {
  Rng rng(2412);
  int proven = 0, not_proven = 0;
  for (int t = 0; t < 3000; ++t) {
    const Case c = RandomCase(rng);
    if (c.piece.empty()) continue;
    const double inscribed = c.box.half.minCoeff();
    const double depth = -c.piece.poly.MaxViolation(c.box.center);
    for (const double tol :
         {rng.Uniform(0, 0.5), 0.0, -0.1, depth, std::nextafter(depth, -1e300),
          std::nextafter(depth, 1e300), inscribed, std::nextafter(inscribed, -1e300)}) {
      const bool want = std::min(depth, inscribed) > tol;
      ASSERT_EQ(CentreBallProvesMeet(c.piece.poly, c.box.center, inscribed, tol), want)
          << "case " << t << " tol " << tol;
      (want ? proven : not_proven) += 1;
    }
  }
  EXPECT_GT(proven, 1000);
  EXPECT_GT(not_proven, 1000);
}

TEST(HullBalls, SameVerdictsAsAFullCornerScan) {
  Rng rng(2301);
  int by_corner = 0, at_the_edge = 0;
  for (int t = 0; t < 3000; ++t) {
    const Case c = RandomCase(rng);
    if (c.piece.empty()) continue;
    const auto faces = c.box.Faces();
    const auto corners = c.box.Corners();
    const double inscribed = c.box.half.minCoeff();
    std::vector<double> tols = {rng.Uniform(0, 0.5), rng.Uniform(0, 0.05), 0.0, -0.1};
    for (const Vec3& k : corners) {
      const double r = BallBetween(k, -c.piece.poly.MaxViolation(k), c.box.center, inscribed);
      if (!(r > 1e-9)) continue;
      const double tol = (r - 1e-9) / (1 + 1e-6);  // need = r, up to rounding.
      for (const double f : {1 - 1e-12, 1 - 1e-15, 1.0, 1 + 1e-15, 1 + 1e-12})
        tols.push_back(tol * f);
    }
    for (const double tol : tols) {
      bool corner = false;
      const bool want =
          FullCornerScan(c.piece, faces, corners, c.box.center, inscribed, tol, &corner);
      EXPECT_EQ(HullBallsProveMeet(c.piece, faces, corners, c.box.center, inscribed, tol), want)
          << "case " << t << " tol " << tol;
      by_corner += corner ? 1 : 0;
      at_the_edge += (tols.size() > 4 && !want) ? 1 : 0;
    }
  }
  EXPECT_GT(by_corner, 200);  // The corner certificate decided these.
  EXPECT_GT(at_the_edge, 50);
}

}  // namespace
}  // namespace dfsr
