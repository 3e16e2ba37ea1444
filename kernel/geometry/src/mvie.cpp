// Maximum-volume inscribed ellipsoid by a Newton barrier method.
//
// Problem (rows a_i·x <= b_i, |a_i| = 1; E = {C u + d : |u| <= 1}):
//   maximise log det C  subject to  |C a_i| <= s_i := b_i - a_i·d,  i = 1..m.
// Each constraint says (C a_i, s_i) lies in the second-order cone K = {(w, s) : |w| <= s}.
//
// Barrier. We use the canonical SOC barrier -log(s² - |w|²) on s > 0 (not -log(s - |w|)):
// it is smooth on the whole cone interior, self-concordant with parameter 2, and gives an
// exact dual certificate below. -log(s - |w|) is also smooth for C > 0, but it is not the
// standard self-concordant cone barrier, so neither the Newton theory nor the m/t gap applies
// to it as they stand. The centering problem is
//   f_t(C, d) = -t log det C - Σ log ψ_i,   ψ_i = s_i² - a_iᵀC²a_i  (s_i > 0, ψ_i > 0, C > 0),
// over x = (C00, C11, C22, C01, C02, C12, d) ∈ R⁹; f_t is self-concordant for t >= 1 (a sum of
// self-concordant terms), so damped Newton with backtracking converges from any feasible point.
// ψ_i is evaluated as (s - |w|)(s + |w|) so that near-active rows keep their relative accuracy.
//
// Dual (Lagrangian with multipliers (u_i, λ_i) ∈ K, the cone being self-dual):
//   minimise Σ λ_i b_i - log det(-G) - 3,  G = sym(Σ u_i a_iᵀ),
//   subject to |u_i| <= λ_i,  Σ λ_i a_i = 0,  -G > 0,
// and at the optimum C⁻¹ = -G (KKT: C⁻¹ = Σ (λ_i / s_i) sym(C a_i a_iᵀ), Σ λ_i a_i = 0,
// λ_i (s_i - |C a_i|) = 0, λ_i >= 0).
// Certificate. At the minimiser of f_t, ∇_d = 0 and ∇_C = 0 read
//   Σ (2 s_i / ψ_i) a_i = 0,   t C⁻¹ = Σ (C a_i a_iᵀ + a_i a_iᵀ C) / ψ_i,
// so λ_i = 2 s_i / (t ψ_i), u_i = -2 C a_i / (t ψ_i) is dual feasible (|u_i| <= λ_i since
// |C a_i| < s_i) with -G = C⁻¹, and the gap is Σ (λ_i s_i + u_iᵀ C a_i) = Σ 2ψ_i/(tψ_i) = 2m/t.
// The gap is in log det C, i.e. it bounds log(vol*/vol): a relative volume error. We stop at
// t = 2m / gap_tolerance, centred to a Newton decrement² of 1e-14 or to round-off (the
// decrement stops shrinking below noise_floor), so the bound holds to rounding.
// tests/mvie_test.cpp recomputes these multipliers and checks the KKT residuals, and also
// solves the t-free KKT system above for λ on the near-active rows.
//
// Conditioning: first x = c + r y with (c, r) the Chebyshev ball (start C = 0.99 I, d = 0,
// every row at distance >= 1); then, before each new t, the frame is re-centred on the current
// ellipsoid (x = o + T y with the iterate back at C = I, d = 0), so slivers do not make the
// Hessian ill conditioned. The result is mapped back by a polar decomposition (SVD).
#include "dfsr/geometry/mvie.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>
#include "dfsr/geometry/lp.hpp"
#include "dfsr/geometry/rng.hpp"

namespace dfsr {

double Ellipsoid::Volume() const { return 4.0 / 3.0 * std::numbers::pi * C.determinant(); }

bool Ellipsoid::Contains(const Vec3& x) const {
  const Eigen::LLT<Mat3> llt(C);
  if (llt.info() != Eigen::Success) return false;
  // |C⁻¹ v|² = vᵀ C⁻² v; solve rather than invert for accuracy.
  return llt.solve(x - d).squaredNorm() <= 1.0;
}

namespace {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Index pairs (i, j) of the symmetric basis E_k = e_i e_jᵀ (+ e_j e_iᵀ off the diagonal).
constexpr int kI[6] = {0, 1, 2, 0, 0, 1};
constexpr int kJ[6] = {0, 1, 2, 1, 2, 2};

struct Row {
  Vec3 a;
  double b;
};

Mat3 ToC(const Vec9& x) {
  Mat3 c;
  c << x[0], x[3], x[4], x[3], x[1], x[5], x[4], x[5], x[2];
  return c;
}

Vec9 Pack(const Mat3& c, const Vec3& d) {
  Vec9 x;
  x << c(0, 0), c(1, 1), c(2, 2), c(0, 1), c(0, 2), c(1, 2), d;
  return x;
}

// log det C if C > 0, else nullopt-like NaN (the caller treats it as outside the domain).
double LogDet(const Mat3& c) {
  const Eigen::LLT<Mat3> llt(c);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const Mat3 l = llt.matrixL();
  if (!(l(0, 0) > 0.0 && l(1, 1) > 0.0 && l(2, 2) > 0.0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return 2.0 * (std::log(l(0, 0)) + std::log(l(1, 1)) + std::log(l(2, 2)));
}

// f_t(x), or +inf outside the strict domain (C > 0, s_i > |C a_i| for every row).
double Barrier(const std::vector<Row>& rows, const Vec9& x, double t) {
  const Mat3 c = ToC(x);
  const double ld = LogDet(c);
  if (!std::isfinite(ld)) return kInf;
  const Vec3 d = x.tail<3>();
  double f = -t * ld;
  for (const Row& r : rows) {
    const double s = r.b - r.a.dot(d);
    const double wn = (c * r.a).norm();
    const double e = s - wn;
    if (!(e > 0.0)) return kInf;
    f -= std::log(e * (s + wn));  // ψ as (s - |w|)(s + |w|): no cancellation in s² - |w|².
  }
  return f;
}

// tr(E_k P E_l Q) for the symmetric basis: Σ over the terms e_i e_jᵀ of E_k and e_p e_qᵀ of
// E_l of P(j, p) Q(q, i).
double TraceBasis(int k, int l, const Mat3& pm, const Mat3& qm) {
  double v = 0.0;
  const bool offk = kI[k] != kJ[k];
  const bool offl = kI[l] != kJ[l];
  for (int sk = 0; sk < (offk ? 2 : 1); ++sk) {
    const int i = sk == 0 ? kI[k] : kJ[k];
    const int j = sk == 0 ? kJ[k] : kI[k];
    for (int sl = 0; sl < (offl ? 2 : 1); ++sl) {
      const int p = sl == 0 ? kI[l] : kJ[l];
      const int q = sl == 0 ? kJ[l] : kI[l];
      v += pm(j, p) * qm(q, i);
    }
  }
  return v;
}

// Gradient and Hessian of f_t at a strictly feasible x.
void Derivatives(const std::vector<Row>& rows, const Vec9& x, double t, Vec9& g, Mat9& h) {
  const Mat3 c = ToC(x);
  const Mat3 ci = c.inverse();  // 3x3, and C ~ I in the re-centred frame.
  const Vec3 d = x.tail<3>();
  // -log ψ with ψ = s² - |w|², z = (w, s) = L x + const:
  //   ∇_z = (2w, -2s)/ψ,  ∇²_z = diag(2, 2, 2, -2)/ψ + ∇_z ∇_zᵀ.
  // The diagonal part summed over rows only needs S = Σ (2/ψ) a aᵀ, since
  // (E_k a)·(E_l a) = tr(E_k E_l a aᵀ); the rank-one parts are v vᵀ with v = Lᵀ∇_z, summed
  // into the lower triangle by plain fixed-size loops (Eigen's rankUpdate and a 9 x m product
  // both go through its generic kernels, which cost more than the arithmetic at this size).
  h.setZero();
  Mat3 sm = Mat3::Zero();
  g.setZero();
  for (std::size_t ri = 0; ri < rows.size(); ++ri) {
    const Row& r = rows[ri];
    const double s = r.b - r.a.dot(d);
    const Vec3 w = c * r.a;
    const double wn = w.norm();
    const double psi = (s - wn) * (s + wn);
    const Vec3 gw = (2.0 / psi) * w;
    Vec9 col;
    // Jᵀ gw with J = ∂(C a)/∂x_k = E_k a.
    col[0] = gw[0] * r.a[0];
    col[1] = gw[1] * r.a[1];
    col[2] = gw[2] * r.a[2];
    col[3] = gw[0] * r.a[1] + gw[1] * r.a[0];
    col[4] = gw[0] * r.a[2] + gw[2] * r.a[0];
    col[5] = gw[1] * r.a[2] + gw[2] * r.a[1];
    col.tail<3>() = (2.0 * s / psi) * r.a;  // ∂s/∂d = -a times ∂/∂s = -2s/ψ.
    sm.noalias() += (2.0 / psi) * (r.a * r.a.transpose());
    g += col;
    for (int k = 0; k < 9; ++k)
      for (int l = 0; l <= k; ++l) h(k, l) += col[k] * col[l];
  }
  for (int k = 0; k < 9; ++k)
    for (int l = 0; l < k; ++l) h(l, k) = h(k, l);
  // -t log det C: gradient -t tr(C⁻¹E_k), Hessian t tr(E_k C⁻¹ E_l C⁻¹); plus tr(E_k E_l S).
  const Mat3 id = Mat3::Identity();
  for (int k = 0; k < 6; ++k) {
    g[k] -= t * (kI[k] != kJ[k] ? 2.0 * ci(kI[k], kJ[k]) : ci(kI[k], kI[k]));
    for (int l = 0; l <= k; ++l) {
      const double add = t * TraceBasis(k, l, ci, ci) + TraceBasis(k, l, id, sm);
      h(k, l) += add;
      if (l != k) h(l, k) += add;  // TraceBasis is symmetric in (k, l) for symmetric P, Q.
    }
  }
  h.bottomRightCorner<3, 3>() -= sm;
}

[[noreturn]] void Fail(const std::string& what) {
  throw Error("MaximumVolumeInscribedEllipsoid: " + what);
}

}  // namespace

MvieResult MaximumVolumeInscribedEllipsoid(const Polytope& p, const MvieOptions& options,
                                           const Ellipsoid* warm_start) {
  const std::size_t m = p.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Halfspace& h = p.row(i);
    if (!h.n.allFinite() || !std::isfinite(h.d)) {
      Fail("row " + std::to_string(i) + " is not finite");
    }
  }
  if (warm_start != nullptr && (!warm_start->C.allFinite() || !warm_start->d.allFinite())) {
    Fail("the warm start is not finite");
  }

  if (m == 0) Fail("the polytope has no rows (unbounded)");
  std::vector<Row> rows(m);
  Vec3 c0 = Vec3::Zero();  // Start frame: x = c0 + r0 y.
  double r0 = 1.0;
  const auto scale_rows = [&] {  // a·(c + r y) <= b  <=>  a·y <= (b - a·c) / r.
    for (std::size_t i = 0; i < m; ++i)
      rows[i] = {p.row(i).n, (p.row(i).d - p.row(i).n.dot(c0)) / r0};
  };
  // The warm start in the start frame, kept about its centre and shrunk C just enough to be
  // strictly inside; false if its centre is not strictly inside.
  const auto warm_in_frame = [&](Vec9& xw) {
    const Mat3 cw = 0.5 * (warm_start->C + warm_start->C.transpose()) / r0;
    const Vec3 dw = (warm_start->d - c0) / r0;
    double ratio = kInf;  // min s_i / |C a_i|
    bool inside = std::isfinite(LogDet(cw));
    for (const Row& r : rows) {
      const double s = r.b - r.a.dot(dw);
      if (!(s > 0.0)) inside = false;
      ratio = std::min(ratio, s / (cw * r.a).norm());
    }
    if (!inside) return false;
    const double shrink = ratio > 1.0 ? 1.0 : 0.99 * ratio;
    xw = Pack(shrink * cw, dw);
    return std::isfinite(Barrier(rows, xw, 1.0));
  };
  Vec9 x;
  bool started = false;
  if (options.assume_bounded && warm_start != nullptr) {
    // A strictly feasible warm start proves an interior (and, at least min_radius thick, full
    // dimension) without the Chebyshev LP; the caller vouches for boundedness.
    c0 = warm_start->d;
    scale_rows();
    if (warm_in_frame(x)) {
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(ToC(x), Eigen::EigenvaluesOnly);
      started = eig.eigenvalues()[0] >= options.min_radius;
    }
  }
  if (!started) {
    Rng rng(options.lp_seed);
    LpWorkspace ws;
    const ChebyshevBall ball = Chebyshev(p, rng, ws);
    if (ball.radius < 0.0) Fail("the polytope is empty");
    if (ball.unbounded) Fail("the polytope is unbounded");
    // Bounded iff the support function is finite in 4 directions that positively span R³.
    const double s3 = 1.0 / std::sqrt(3.0);
    const Vec3 dirs[4] = {{s3, s3, s3}, {s3, -s3, -s3}, {-s3, s3, -s3}, {-s3, -s3, s3}};
    for (const Vec3& u : dirs) {
      const LpResult lp = MaximizeOver(p, u, rng, ws);
      if (lp.status == LpStatus::kUnbounded) Fail("the polytope is unbounded");
      if (lp.status == LpStatus::kInfeasible) Fail("the polytope is empty");
    }
    if (!(ball.radius >= options.min_radius)) {
      std::ostringstream os;
      os << "the polytope is lower-dimensional (Chebyshev radius " << ball.radius << " m < "
         << options.min_radius << " m)";
      Fail(os.str());
    }
    // In the ball's frame every row is at distance >= 1.
    c0 = ball.center;
    r0 = ball.radius;
    scale_rows();
    // The LP's centre may sit up to its 1e-9 tolerance closer to a row than r: take the ball's
    // true clearance (~1 in this frame), so the start is strictly feasible for any radius.
    double clearance = kInf;
    for (const Row& r : rows) clearance = std::min(clearance, r.b);
    if (!(clearance > 0.0)) Fail("the polytope is lower-dimensional (no interior point found)");
    x = Pack(0.99 * clearance * Mat3::Identity(), Vec3::Zero());
    Vec9 xw;
    if (warm_start != nullptr && warm_in_frame(xw)) x = xw;
  }

  MvieResult result;
  const double t_final = 2.0 * static_cast<double>(m) / options.gap_tolerance;
  // Affine frame x = o + T y, re-centred on the current ellipsoid before each barrier step so
  // that the iterate is C = I, d = 0: Newton's Hessian then stays well conditioned on slivers
  // (the central path is a property of the ellipsoid, not of the frame). Rows are re-normalised.
  Mat3 frame_t = r0 * Mat3::Identity();
  Vec3 frame_o = c0;
  const auto reframe = [&] {
    frame_o += frame_t * x.tail<3>();
    frame_t = frame_t * ToC(x);
    for (std::size_t i = 0; i < m; ++i) {
      const Vec3 a = frame_t.transpose() * p.row(i).n;
      const double len = a.norm();
      rows[i] = {a / len, (p.row(i).d - p.row(i).n.dot(frame_o)) / len};
    }
    x = Pack(Mat3::Identity(), Vec3::Zero());
  };
  reframe();
  Vec9 g;
  Mat9 h;
  // Initial t: the one that makes x most nearly central, min_t |t g0 + g1| (g0, H0 of
  // -log det C; g1, H1 of the rows), so that a warm start near the optimum starts at a large t;
  // then lowered by t_growth steps until x's Newton decrement² there,
  // (t g0 + g1)ᵀ(t H0 + H1)⁻¹(t g0 + g1), is at most start_decrement. Without that check a warm
  // start that is not central (FIRI's previous ellipsoid in the new polytope) starts at a t where
  // damped Newton needs a phase of length ~t: measured, hundreds of steps and the iteration cap.
  Derivatives(rows, x, 0.0, g, h);
  const Vec9 g1 = g;
  const Mat9 h1 = h;
  Derivatives(rows, x, 1.0, g, h);
  const Vec9 g0 = g - g1;
  const Mat9 h0 = h - h1;
  double t = std::clamp(-g0.dot(g1) / g0.squaredNorm(), 1.0, t_final);
  if (!std::isfinite(t)) t = 1.0;
  for (; t > 1.0; t /= options.t_growth) {
    const Vec9 gt = t * g0 + g1;
    const Eigen::LLT<Mat9> llt(t * h0 + h1);
    if (llt.info() == Eigen::Success && gt.dot(llt.solve(gt)) <= options.start_decrement) break;
  }
  t = std::max(t, 1.0);

  bool centred = false;
  for (;;) {
    const bool last = t >= t_final;
    const double tol = last ? options.final_newton_tolerance : options.newton_tolerance;
    centred = false;
    double f = Barrier(rows, x, t);
    double prev_dec2 = kInf;
    int stalled = 0;  // Consecutive quadratic-region steps that did not shrink the decrement.
    while (result.iterations < options.max_iterations) {
      Derivatives(rows, x, t, g, h);
      Eigen::LLT<Mat9> llt(h);
      Vec9 step;
      if (llt.info() == Eigen::Success) {
        step = -llt.solve(g);
      } else {
        step = -h.ldlt().solve(g);  // Round-off made H indefinite: still a usable direction.
      }
      const double dec2 = -g.dot(step);  // Newton decrement squared.
      if (!std::isfinite(dec2)) break;
      if (dec2 / 2.0 <= tol) {
        centred = true;
        break;
      }
      // Round-off floor: Newton converges quadratically, so a decrement that stops shrinking
      // while already tiny is the noise of g (which grows with t), not distance to the centre.
      if (dec2 / 2.0 <= options.noise_floor && dec2 > 0.25 * prev_dec2) {
        centred = true;
        break;
      }
      // In the quadratic region the decrement at least quarters per step; if it keeps not doing
      // so, round-off in g and H (thin polytopes at large t) has taken over: stop instead of
      // spending max_iterations on noise. Centred only if already below the noise floor.
      stalled = dec2 < 1.0 / 16.0 && dec2 > 0.25 * prev_dec2 ? stalled + 1 : 0;
      if (stalled > options.max_stalled_steps) {
        centred = dec2 / 2.0 <= options.noise_floor;
        break;
      }
      prev_dec2 = dec2;
      ++result.iterations;
      // Inside the quadratic region (λ < 1/4) the full step is feasible and decreases f_t for
      // a self-concordant f_t; there f_t's decrease is below round-off at large t, so Armijo
      // would reject good steps. Elsewhere: backtracking with Armijo, feasibility first.
      const bool quadratic = dec2 < 1.0 / 16.0;
      double alpha = 1.0;
      bool moved = false;
      for (int ls = 0; ls < options.max_line_search; ++ls, alpha *= 0.5) {
        const Vec9 xn = x + alpha * step;
        const double fn = Barrier(rows, xn, t);
        if (fn == kInf) continue;
        if (quadratic || fn <= f - options.armijo * alpha * dec2) {
          x = xn;
          f = fn;
          moved = true;
          break;
        }
      }
      if (!moved) {
        // Stalled at round-off level: the point is as central as doubles allow.
        centred = dec2 / 2.0 <= options.noise_floor;
        break;
      }
    }
    if (last || !centred) break;
    t = std::min(t * options.t_growth, t_final);
    reframe();
  }

  result.duality_gap = 2.0 * static_cast<double>(m) / t;
  result.converged = centred && t >= t_final;

  // Undo the frame: {o + T (C u + d)} = {(T C² Tᵀ)^½ u + o + T d}. The slack of near-active
  // rows is ~1/t relative, far above the rounding of this map, but re-check below so that
  // strict containment is guaranteed, not just likely.
  Ellipsoid& e = result.ellipsoid;
  const Mat3 tc = frame_t * ToC(x);
  // Polar factor by SVD (tc = U S Vᵀ, C = U S Uᵀ), not the square root of tc tcᵀ: squaring
  // would cost the short axes of a sliver half their digits, and with them the 1/t slacks.
  const Eigen::JacobiSVD<Mat3> svd(tc, Eigen::ComputeFullU);
  e.C = svd.matrixU() * svd.singularValues().asDiagonal() * svd.matrixU().transpose();
  e.C = 0.5 * (e.C + e.C.transpose()).eval();
  e.d = frame_o + frame_t * x.tail<3>();
  double ratio = kInf;
  for (std::size_t i = 0; i < m; ++i) {
    const Halfspace& hs = p.row(i);
    ratio = std::min(ratio, (hs.d - hs.n.dot(e.d)) / (e.C * hs.n).norm());
  }
  if (!(ratio > 1.0)) e.C *= ratio * (1.0 - 1e-12);
  return result;
}

}  // namespace dfsr
