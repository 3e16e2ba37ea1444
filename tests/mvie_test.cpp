// Maximum-volume inscribed ellipsoid: closed-form optima (box, affine simplex), certificates on
// random polytopes (feasibility, no better feasible neighbour, KKT residuals), hard inputs,
// errors, warm starts, and timing.
#include "dfsr/geometry/mvie.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "random_polytopes.hpp"
#include "support/expect_error.hpp"

namespace dfsr {
namespace {

using testing::MakeRandomPolytope;
using testing::RandomRotation;

// Minimum over rows of (s_i - |C a_i|) / s_i: > 0 iff strictly inside every row.
double RelativeSlack(const Polytope& p, const Ellipsoid& e) {
  double worst = std::numeric_limits<double>::infinity();
  for (const Halfspace& h : p.rows()) {
    const double s = h.d - h.n.dot(e.d);
    worst = std::min(worst, (s - (e.C * h.n).norm()) / s);
  }
  return worst;
}

double LogDet(const Mat3& c) { return std::log(c.determinant()); }

// Rows ±(R e_j)·x <= h_j ± (R e_j)·c: the box of half sizes h rotated by R about c.
Polytope RotatedBox(const Mat3& r, const Vec3& c, const Vec3& h) {
  Polytope p;
  for (int j = 0; j < 3; ++j) {
    const Vec3 n = r.col(j);
    p.AddRow(n, h[j] + n.dot(c));
    p.AddRow(-n, h[j] - n.dot(c));
  }
  return p;
}

// The image {T x + b : x in p} of a polytope (T invertible).
Polytope Affine(const Polytope& p, const Mat3& t, const Vec3& b) {
  const Mat3 tinv_t = t.inverse().transpose();
  Polytope out;
  for (const Halfspace& h : p.rows()) {
    const Vec3 a = tinv_t * h.n;  // n·T⁻¹(y - b) <= d
    out.AddRow(a, h.d + a.dot(b));
  }
  return out;
}

struct Kkt {
  double stationarity_c = 0.0;  ///< |I - (1/t) Σ C (C a aᵀ + a aᵀ C) / ψ|_F
  double stationarity_d = 0.0;  ///< |Σ λ a| / Σ λ
  double gap_mismatch = 0.0;    ///< |(dual - primal) - reported gap| from the barrier multipliers
};

// Multipliers of the barrier at the final t = 2m / gap (see the derivation in src/mvie.cpp):
// λ_i = 2 s_i / (t ψ_i), u_i = -2 C a_i / (t ψ_i); KKT: C⁻¹ = -sym(Σ u_i a_iᵀ), Σ λ_i a_i = 0.
Kkt KktResiduals(const Polytope& p, const MvieResult& res) {
  const Mat3& c = res.ellipsoid.C;
  const Vec3& d = res.ellipsoid.d;
  const double t = 2.0 * static_cast<double>(p.size()) / res.duality_gap;
  Mat3 sum = Mat3::Zero();  // -G
  Vec3 lam_a = Vec3::Zero();
  double lam_sum = 0.0, lam_s = 0.0;
  for (const Halfspace& h : p.rows()) {
    const double s = h.d - h.n.dot(d);
    const Vec3 w = c * h.n;
    const double psi = (s - w.norm()) * (s + w.norm());
    const double lam = 2.0 * s / (t * psi);
    const Vec3 u = -2.0 / (t * psi) * w;
    EXPECT_LE(u.norm(), lam * (1 + 1e-12));  // dual feasibility |u| <= λ
    const Mat3 ua = u * h.n.transpose();
    sum -= 0.5 * (ua + ua.transpose());
    lam_a += lam * h.n;
    lam_sum += lam;
    lam_s += lam * s;
  }
  Kkt k;
  k.stationarity_c = (Mat3::Identity() - c * sum).norm();
  k.stationarity_d = lam_a.norm() / lam_sum;
  // Dual objective Σ λ_i b_i - log det(-G) - 3 with the origin at d (the problem is translation
  // invariant, and there b_i = s_i, so the tiny residual Σ λ_i a_i does not multiply |d|).
  const double dual = lam_s - std::log(sum.determinant()) - 3.0;
  k.gap_mismatch = std::abs(dual - LogDet(c) - res.duality_gap);
  return k;
}

// KKT of the MVIE problem itself, independent of t: on the rows whose relative slack is below
// 1e-4 (the near-active set), solve C (Σ μ_i sym(C a_i a_iᵀ)) = I and Σ μ_i s_i a_i = 0 for
// μ_i = λ_i / s_i by least squares; report the relative residual and the most negative μ_i
// relative to the largest. Immune to the 1/ψ amplification of the barrier multipliers.
struct GeometricKkt {
  double residual = 0.0;
  double min_mu = 0.0;
};
GeometricKkt GeometricKktResiduals(const Polytope& p, const Ellipsoid& e) {
  std::vector<int> active;
  std::vector<double> slack;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Halfspace& h = p.row(i);
    const double s = h.d - h.n.dot(e.d);
    if ((s - (e.C * h.n).norm()) / s < 1e-4) active.push_back(static_cast<int>(i));
    slack.push_back(s);
  }
  const double scale = e.C.norm();
  Eigen::MatrixXd a(12, static_cast<int>(active.size()));
  for (std::size_t k = 0; k < active.size(); ++k) {
    const Halfspace& h = p.row(static_cast<std::size_t>(active[k]));
    const Mat3 ca = e.C * h.n * h.n.transpose();
    const Mat3 m = e.C * (0.5 * (ca + ca.transpose()));
    for (int j = 0; j < 9; ++j) a(j, static_cast<int>(k)) = m(j);
    a.block<3, 1>(9, static_cast<int>(k)) =
        slack[static_cast<std::size_t>(active[k])] / scale * h.n;
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(12);
  for (int j = 0; j < 3; ++j) b(4 * j) = 1.0;  // I, column-major
  const Eigen::VectorXd mu = a.completeOrthogonalDecomposition().solve(b);
  GeometricKkt g;
  g.residual = (a * mu - b).norm() / b.norm();
  g.min_mu = mu.minCoeff() / mu.maxCoeff();
  return g;
}

// The MVIE at a tight gap (1e-8) meets its own KKT system (GeometricKktResiduals) to 1e-6:
// the sharp check where the barrier multipliers carry too much rounding.
void ExpectSharpGeometricKkt(const Polytope& p, int k) {
  MvieOptions tight;
  tight.gap_tolerance = 1e-8;
  const MvieResult sharp = MaximumVolumeInscribedEllipsoid(p, tight);
  ASSERT_TRUE(sharp.converged) << k;
  const GeometricKkt kkt = GeometricKktResiduals(p, sharp.ellipsoid);
  EXPECT_LT(kkt.residual, 1e-6) << k;
  EXPECT_GT(kkt.min_mu, -1e-6) << k;
}

// No feasible point near (C, d) is better than the certificate allows: random perturbations,
// each scaled to the largest C that fits (so it lies on the boundary of the feasible set).
void ExpectNoBetterNeighbour(const Polytope& p, const MvieResult& res, Rng& rng) {
  const Ellipsoid& e = res.ellipsoid;
  const double scale = e.C.norm();
  const double best = LogDet(e.C);
  int tried = 0;
  for (int k = 0; k < 300; ++k) {
    const double eps = std::pow(10.0, -rng.Uniform(1.0, 6.0)) * scale;
    Mat3 dc;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) dc(i, j) = dc(j, i) = rng.Uniform(-eps, eps);
    const Vec3 dd(rng.Uniform(-eps, eps), rng.Uniform(-eps, eps), rng.Uniform(-eps, eps));
    Mat3 c = e.C + dc;
    const Vec3 d = e.d + dd;
    if (Eigen::SelfAdjointEigenSolver<Mat3>(c).eigenvalues().minCoeff() <= 0) continue;
    double ratio = std::numeric_limits<double>::infinity();
    for (const Halfspace& h : p.rows())
      ratio = std::min(ratio, (h.d - h.n.dot(d)) / (c * h.n).norm());
    if (!(ratio > 0)) continue;
    c *= ratio;
    ++tried;
    EXPECT_LE(LogDet(c), best + res.duality_gap + 1e-9) << "perturbation " << eps;
  }
  EXPECT_GT(tried, 100);
}

TEST(Mvie, BoxIsAxisAligned) {
  Rng rng(11);
  MvieOptions opt;
  for (int k = 0; k < 20; ++k) {
    const Vec3 c(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-5, 5));
    const Vec3 half(rng.Uniform(0.1, 3), rng.Uniform(0.1, 3), rng.Uniform(0.1, 3));
    const Polytope p = Polytope::FromAabb(Aabb::Centered(c, half));
    const MvieResult res = MaximumVolumeInscribedEllipsoid(p, opt);
    ASSERT_TRUE(res.converged);
    EXPECT_LE(res.duality_gap, 1e-6);
    EXPECT_LT((res.ellipsoid.C - Mat3(half.asDiagonal())).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((res.ellipsoid.d - c).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_GT(RelativeSlack(p, res.ellipsoid), 0.0);
  }
}

TEST(Mvie, AffineSimplexMapsInsphere) {
  Rng rng(12);
  const double s = 1.0 / std::sqrt(3.0);
  const Vec3 normals[4] = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
  for (int k = 0; k < 20; ++k) {
    const double rho = rng.Uniform(0.2, 2.0);
    Polytope simplex;  // Regular simplex whose insphere is the ball of radius rho at 0.
    for (const Vec3& n : normals) simplex.AddRow(n, rho);
    Mat3 a;
    do {
      for (int i = 0; i < 9; ++i) a(i) = rng.Uniform(-2, 2);
    } while (std::abs(a.determinant()) < 0.2);
    const Vec3 b(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(-10, 10));
    const Polytope p = Affine(simplex, a, b);
    const MvieResult res = MaximumVolumeInscribedEllipsoid(p);
    ASSERT_TRUE(res.converged);
    // Image of the ball: {ρ A u + b} = {ρ (A Aᵀ)^½ u + b} (polar decomposition of A).
    const Mat3 expected =
        rho * Eigen::SelfAdjointEigenSolver<Mat3>(a * a.transpose()).operatorSqrt();
    EXPECT_LT((res.ellipsoid.C - expected).norm() / expected.norm(), 1e-6) << k;
    EXPECT_LT((res.ellipsoid.d - b).norm() / expected.norm(), 1e-6) << k;
    EXPECT_GT(RelativeSlack(p, res.ellipsoid), 0.0);
  }
}

TEST(Mvie, RandomPolytopesAreCertified) {
  Rng rng(13);
  for (int k = 0; k < 200; ++k) {
    const auto rp = MakeRandomPolytope(rng, static_cast<int>(rng.Below(35)));
    const Polytope& p = rp.poly;
    const MvieResult res = MaximumVolumeInscribedEllipsoid(p);
    ASSERT_TRUE(res.converged) << k;
    EXPECT_LE(res.duality_gap, 1e-6);
    EXPECT_GT(RelativeSlack(p, res.ellipsoid), 0.0) << k;
    for (const Halfspace& h : p.rows()) {
      EXPECT_LT((res.ellipsoid.C * h.n).norm(), h.d - h.n.dot(res.ellipsoid.d));
    }
    const Kkt kkt = KktResiduals(p, res);
    EXPECT_LT(kkt.stationarity_c, 1e-6) << k;
    EXPECT_LT(kkt.stationarity_d, 1e-6) << k;
    EXPECT_LT(kkt.gap_mismatch, 1e-6) << k;
    // The MVIE's own KKT system at a tighter gap (its residual is ~the gap, as C is ~gap/m
    // from the optimum along the central path).
    ExpectSharpGeometricKkt(p, k);
    if (k % 10 == 0) ExpectNoBetterNeighbour(p, res, rng);
  }
}

TEST(Mvie, ThinSliversConverge) {
  Rng rng(14);
  for (int k = 0; k < 20; ++k) {
    const Mat3 r = RandomRotation(rng);
    const Vec3 c(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-5, 5));
    const Vec3 h(1.0, rng.Uniform(0.5, 1.0), 1e-3);
    const Polytope box = RotatedBox(r, c, h);
    const MvieResult rb = MaximumVolumeInscribedEllipsoid(box);
    ASSERT_TRUE(rb.converged);
    const Mat3 expected = r * h.asDiagonal() * r.transpose();
    EXPECT_LT((rb.ellipsoid.C - expected).norm(), 1e-6);
    EXPECT_LT((rb.ellipsoid.d - c).norm(), 1e-6);

    // A random polytope squashed by 1e3 along a random axis.
    const auto rp = MakeRandomPolytope(rng, 10 + static_cast<int>(rng.Below(20)));
    const Mat3 t = r * Vec3(1.0, 1.0, 1e-3).asDiagonal() * r.transpose();
    const Polytope p = Affine(rp.poly, t, c - t * rp.interior);
    const MvieResult res = MaximumVolumeInscribedEllipsoid(p);
    ASSERT_TRUE(res.converged) << k;
    EXPECT_GT(RelativeSlack(p, res.ellipsoid), 0.0);
    // The barrier multipliers are not usable here: near-active slacks are ~gap/m of the 1e-3 m
    // thickness (~1e-11 m) while b_i - a_i·d and C a_i carry ~1e-15 m of rounding, which the
    // 1/ψ weights amplify. The MVIE's own KKT system is well conditioned:
    ExpectSharpGeometricKkt(p, k);
    // Affine invariance: the squashed polytope's MVIE is the image of the original's.
    const MvieResult orig = MaximumVolumeInscribedEllipsoid(rp.poly);
    const Mat3 image =
        Eigen::SelfAdjointEigenSolver<Mat3>(t * orig.ellipsoid.C * orig.ellipsoid.C * t.transpose())
            .operatorSqrt();
    EXPECT_NEAR(LogDet(res.ellipsoid.C), LogDet(image), 1e-5);
  }
}

TEST(Mvie, TwoHundredRows) {
  Rng rng(15);
  for (int k = 0; k < 10; ++k) {
    const auto rp = MakeRandomPolytope(rng, 194 + static_cast<int>(rng.Below(2)) * 2);
    const MvieResult res = MaximumVolumeInscribedEllipsoid(rp.poly);
    ASSERT_TRUE(res.converged) << k;
    EXPECT_GT(RelativeSlack(rp.poly, res.ellipsoid), 0.0);
    // t = 2m / gap = 4e8 here, so the barrier multipliers carry ~1e-6 of rounding (1/ψ); the
    // MVIE's own KKT system is the sharp check.
    const Kkt kkt = KktResiduals(rp.poly, res);
    EXPECT_LT(kkt.stationarity_c, 1e-5) << k;
    EXPECT_LT(kkt.stationarity_d, 1e-5) << k;
    ExpectSharpGeometricKkt(rp.poly, k);
  }
}

TEST(Mvie, BadInputThrows) {
  const Polytope unit = Polytope::FromAabb(Aabb::Centered(Vec3::Zero(), Vec3::Ones()));
  Polytope empty = unit;
  empty.AddRow(Vec3::UnitX(), -2.0);  // x <= -2 against x >= -1
  EXPECT_THROW(MaximumVolumeInscribedEllipsoid(empty), Error);
  EXPECT_THROW(MaximumVolumeInscribedEllipsoid(Polytope{}), Error);
  Polytope prism;  // |x| <= 1, |y| <= 1, z free
  prism.AddRow(Vec3::UnitX(), 1);
  prism.AddRow(-Vec3::UnitX(), 1);
  prism.AddRow(Vec3::UnitY(), 1);
  prism.AddRow(-Vec3::UnitY(), 1);
  EXPECT_THROW(MaximumVolumeInscribedEllipsoid(prism), Error);
  Polytope cone = prism;  // z <= 0 only: still unbounded below
  cone.AddRow(Vec3::UnitZ(), 0);
  EXPECT_THROW(MaximumVolumeInscribedEllipsoid(cone), Error);
  const Polytope flat =
      Polytope::FromAabb(Aabb::FromCorners(Vec3(0, 0, 1), Vec3(1, 1, 1)));  // zero height
  EXPECT_THROW(MaximumVolumeInscribedEllipsoid(flat), Error);
  Polytope nan = unit;
  nan.AddUnitRow({Vec3::UnitZ(), std::numeric_limits<double>::quiet_NaN()});
  EXPECT_THROW(MaximumVolumeInscribedEllipsoid(nan), Error);
  Ellipsoid bad;
  bad.d.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(MaximumVolumeInscribedEllipsoid(unit, {}, &bad), Error);
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { MaximumVolumeInscribedEllipsoid(flat); },
                                       "lower-dimensional"));
}

TEST(Mvie, WarmStartSavesIterations) {
  Rng rng(16);
  int cold_total = 0, warm_total = 0, better = 0;
  const int n = 50;
  for (int k = 0; k < n; ++k) {
    const auto rp = MakeRandomPolytope(rng, 14);
    const MvieResult first = MaximumVolumeInscribedEllipsoid(rp.poly);
    Polytope moved;  // every row shifted by up to ±1 %
    for (const Halfspace& h : rp.poly.rows()) {
      const double s = h.d - h.n.dot(rp.interior);
      moved.AddRow(h.n, h.d + rng.Uniform(-0.01, 0.01) * s);
    }
    const MvieResult cold = MaximumVolumeInscribedEllipsoid(moved);
    const MvieResult warm = MaximumVolumeInscribedEllipsoid(moved, {}, &first.ellipsoid);
    ASSERT_TRUE(cold.converged && warm.converged);
    EXPECT_GT(RelativeSlack(moved, warm.ellipsoid), 0.0);
    EXPECT_NEAR(LogDet(warm.ellipsoid.C), LogDet(cold.ellipsoid.C), 2e-6);
    cold_total += cold.iterations;
    warm_total += warm.iterations;
    better += warm.iterations < cold.iterations ? 1 : 0;
  }
  std::printf("warm start: %d vs %d Newton steps over %d solves, fewer in %d\n", warm_total,
              cold_total, n, better);
  EXPECT_LT(warm_total, cold_total);
  EXPECT_GE(better, n * 8 / 10);
}

TEST(Mvie, EllipsoidHelpers) {
  Ellipsoid e;
  e.C = Vec3(1, 2, 3).asDiagonal();
  e.d = Vec3(1, 1, 1);
  EXPECT_NEAR(e.Volume(), 4.0 / 3.0 * std::numbers::pi * 6.0, 1e-12);
  EXPECT_TRUE(e.Contains(Vec3(1, 1, 3.9)));
  EXPECT_FALSE(e.Contains(Vec3(1, 1, 4.1)));
  EXPECT_FALSE(e.Contains(Vec3(1.8, 2.8, 1)));
}

// Prints the median time and Newton steps (not asserted: the suite also runs in debug builds).
TEST(Mvie, Timing) {
  for (const int rows : {20, 200}) {
    Rng rng(17);
    std::vector<double> times;
    std::vector<int> iters;
    for (int k = 0; k < 40; ++k) {
      const auto rp = MakeRandomPolytope(rng, rows - 6);
      const auto t0 = std::chrono::steady_clock::now();
      const int reps = 5;
      MvieResult res;
      for (int r = 0; r < reps; ++r) res = MaximumVolumeInscribedEllipsoid(rp.poly);
      const auto t1 = std::chrono::steady_clock::now();
      times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / reps);
      iters.push_back(res.iterations);
      EXPECT_TRUE(res.converged);
    }
    std::sort(times.begin(), times.end());
    std::sort(iters.begin(), iters.end());
    std::printf("MVIE ~%d rows: median %.1f us, median %d Newton steps (max %d)\n", rows,
                times[times.size() / 2], iters[iters.size() / 2], iters.back());
  }
}

}  // namespace
}  // namespace dfsr
