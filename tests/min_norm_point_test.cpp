// Min-norm point of a convex hull: checked against a brute force over all supports of up to
// 4 points (the affine minimiser of each subset, kept if its weights are non-negative), and by
// the certificate that defines the optimum: p in the hull and (v - p)·p >= 0 for every point v.
#include "dfsr/geometry/min_norm_point.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <vector>

#include "dfsr/geometry/rng.hpp"

namespace dfsr {
namespace {

// Closest point to the origin over every simplex of up to 4 points (exact up to round-off).
double BruteForceDistance(const std::vector<Vec3>& p) {
  const int n = static_cast<int>(p.size());
  double best = std::numeric_limits<double>::infinity();
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<int> s;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) s.push_back(i);
    if (s.size() > 4) continue;
    const int k = static_cast<int>(s.size());
    // KKT of min |Σ w_i p_i|² s.t. Σ w_i = 1: [G 1; 1ᵀ 0] [w; μ] = [0; 1].
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k + 1, k + 1);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(k + 1);
    for (int i = 0; i < k; ++i) {
      for (int j = 0; j < k; ++j) a(i, j) = p[s[i]].dot(p[s[j]]);
      a(i, k) = a(k, i) = 1.0;
    }
    b(k) = 1.0;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd w = lu.solve(b);
    if ((w.head(k).array() < -1e-12).any()) continue;
    Vec3 x = Vec3::Zero();
    for (int i = 0; i < k; ++i) x += w(i) * p[s[i]];
    best = std::min(best, x.norm());
  }
  return best;
}

void ExpectOptimal(const std::vector<Vec3>& pts, const MinNormPointResult& r, double scale) {
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.support.size(), r.weights.size());
  // In the hull: the reported convex combination reproduces the point.
  Vec3 x = Vec3::Zero();
  double sum = 0.0;
  for (std::size_t i = 0; i < r.support.size(); ++i) {
    EXPECT_GT(r.weights[i], 0.0);
    x += r.weights[i] * pts[r.support[i]];
    sum += r.weights[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_LE((x - r.point).norm(), 1e-12 * scale);
  // Optimal: no hull vertex lies on the origin's side of the plane through p normal to p.
  for (const Vec3& v : pts) EXPECT_GE((v - r.point).dot(r.point), -1e-11 * scale * scale);
}

TEST(MinNormPoint, MatchesBruteForceOnRandomPointSets) {
  Rng rng(5);
  for (int t = 0; t < 400; ++t) {
    const int n = 1 + static_cast<int>(rng.Below(8));
    const Vec3 shift(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2));
    std::vector<Vec3> pts;
    for (int i = 0; i < n; ++i)
      pts.push_back(shift + Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)));
    const MinNormPointResult r = MinNormPoint(pts);
    ExpectOptimal(pts, r, 4.0);
    EXPECT_NEAR(r.point.norm(), BruteForceDistance(pts), 1e-10) << "trial " << t;
  }
}

// The IRIS case: a cube's 8 vertices under an affine map (a parallelepiped), badly scaled.
TEST(MinNormPoint, SkewedCubesAgreeWithBruteForce) {
  Rng rng(8);
  for (int t = 0; t < 300; ++t) {
    Mat3 m;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m(i, j) = rng.Uniform(-1, 1);
    m.col(static_cast<int>(rng.Below(3))) *= 50.0;  // One long axis: thin ellipsoids.
    const Vec3 c(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    std::vector<Vec3> pts;
    for (int k = 0; k < 8; ++k)
      pts.push_back(m * (c + 0.1 * Vec3((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1)));
    double scale = 0.0;
    for (const Vec3& p : pts) scale = std::max(scale, p.norm());
    const MinNormPointResult r = MinNormPoint(pts);
    ExpectOptimal(pts, r, scale);
    EXPECT_NEAR(r.point.norm(), BruteForceDistance(pts), 1e-10 * scale) << "trial " << t;
  }
}

TEST(MinNormPoint, DegenerateSets) {
  // The origin inside a tetrahedron: distance 0.
  const std::vector<Vec3> tet{Vec3(1, 1, 1), Vec3(-1, -1, 1), Vec3(-1, 1, -1), Vec3(1, -1, -1)};
  EXPECT_LE(MinNormPoint(tet).point.norm(), 1e-12);
  // Repeated and collinear points: the nearest point of a segment.
  const std::vector<Vec3> seg{Vec3(1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(1, 0, 0)};
  const MinNormPointResult r = MinNormPoint(seg);
  EXPECT_TRUE(r.converged);
  EXPECT_LE((r.point - Vec3(1, 0, 0)).norm(), 1e-12);
  // A single point and a face-on square.
  EXPECT_EQ(MinNormPoint(std::vector<Vec3>{Vec3(0, 2, 0)}).point, Vec3(0, 2, 0));
  const std::vector<Vec3> sq{Vec3(-1, -1, 3), Vec3(1, -1, 3), Vec3(-1, 1, 3), Vec3(1, 1, 3)};
  EXPECT_LE((MinNormPoint(sq).point - Vec3(0, 0, 3)).norm(), 1e-12);
}

TEST(MinNormPoint, RejectsBadInput) {
  EXPECT_THROW(MinNormPoint(std::vector<Vec3>{}), Error);
  EXPECT_THROW(
      MinNormPoint(std::vector<Vec3>{Vec3(1, 0, std::numeric_limits<double>::quiet_NaN())}), Error);
}

}  // namespace
}  // namespace dfsr
