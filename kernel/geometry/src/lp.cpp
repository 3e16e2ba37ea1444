// Seidel's randomized incremental LP, generic in the dimension (1..4).
//
// Every level solves  min c·x  s.t. rows, |x_j| <= B  in k variables. Rows are added in the
// caller's random order; when row i is violated by the current optimum, the new optimum lies on
// a·x = b, so one variable is substituted away (the one with the largest |a_j|, which keeps the
// substitution well conditioned) and the first i rows are projected to k - 1 variables.
// Substitution is exact algebra, so a projected row's violation equals the original row's
// violation at the lifted point: feasibility_tol keeps its meaning at every level.
#include "dfsr/geometry/lp.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace dfsr {
namespace {

// A coefficient below this (rows are unit-scale) is treated as zero: the row no longer
// constrains that variable.
constexpr double kZeroCoef = 1e-13;
// A projected objective component below this times |c|_inf is cancellation noise: the
// subproblem's objective is treated as zero (any feasible point is optimal). Noise taken for
// a direction drives the subproblem's optimum to the variable box (1e4 m), where a row's tiny
// coefficient times 1e4 exceeds feasibility_tol and the solve goes wrong: with 1e-13, 60 of
// 20000 orders of a door LP from cluster_paper (faithful) ended at a radius of -0.61 m
// instead of 0.184 m (tests/lp_test.cpp pins it). A real component this small moves the
// objective by at most 1e-9 per metre, below the tolerance at map scale.
constexpr double kZeroObjective = 1e-9;
// A coordinate within this relative distance of the bound counts as on the bound.
constexpr double kOnBound = 1e-9;

struct Level {
  double bound;
  double tol;
  double c_zero;  // Absolute threshold below which an objective component is zero.
};

// Optimum of the box alone: the corner opposite to c, 0 where c has no component.
template <int K>
void BoxOptimum(const double* c, const Level& lv, double* x) {
  for (int j = 0; j < K; ++j) {
    x[j] = c[j] > lv.c_zero ? -lv.bound : (c[j] < -lv.c_zero ? lv.bound : 0.0);
  }
}

// One variable: intersect the bounds of all rows with the box. The infeasibility test uses the
// two tightest bounds p (lower) and q (upper): the best point between them violates both by
// gap * |a_p| a_q / (|a_p| + a_q), which must not exceed tol.
bool SolveInterval(double c, const LpRow* rows, int m, const Level& lv, double* x) {
  double lo = -lv.bound, lo_a = 1.0;
  double hi = lv.bound, hi_a = 1.0;
  for (int i = 0; i < m; ++i) {
    const double a = rows[i].a[0];
    const double b = rows[i].b;
    if (a > kZeroCoef) {
      if (b < hi * a) {  // b / a < hi, without the division.
        hi = b / a;
        hi_a = a;
      }
    } else if (a < -kZeroCoef) {
      if (b < lo * a) {  // b / a > lo.
        lo = b / a;
        lo_a = -a;
      }
    } else if (b < -lv.tol) {
      return false;
    }
  }
  if (lo > hi) {
    if ((lo - hi) * lo_a * hi_a / (lo_a + hi_a) > lv.tol) return false;
    *x = (lo_a * lo + hi_a * hi) / (lo_a + hi_a);
    return true;
  }
  if (c > lv.c_zero) {
    *x = lo;
  } else if (c < -lv.c_zero) {
    *x = hi;
  } else {
    *x = std::clamp(0.0, lo, hi);  // Zero objective: the feasible point nearest the origin.
  }
  return true;
}

// Writes row r with variable e substituted by (b - sum_{j != e} a_j x_j) / a_e.
template <int K>
void ProjectRow(int e, const double* a, double b, double ae_inv, const LpRow& r, LpRow& out) {
  const double f = r.a[e] * ae_inv;
  double full[K];
  for (int j = 0; j < K; ++j) full[j] = r.a[j] - f * a[j];
  for (int j = 0; j < K - 1; ++j) out.a[j] = full[j < e ? j : j + 1];
  for (int j = K - 1; j < kLpMaxDim; ++j) out.a[j] = 0.0;
  out.b = r.b - f * b;
}

// Solves level K over rows[0, m) (reordered in place); `stack` has room for the deeper
// levels. Returns false if infeasible; x (K entries) is the optimum.
template <int K>
bool SolveLevel(const double* c, LpRow* rows, int m, LpRow* stack, const Level& lv, double* x) {
  if constexpr (K == 1) {
    return SolveInterval(c[0], rows, m, lv, x);
  } else {
    BoxOptimum<K>(c, lv, x);
    for (int i = 0; i < m; ++i) {
      const LpRow& h = rows[i];
      double ax = 0.0;
      for (int j = 0; j < K; ++j) ax += h.a[j] * x[j];
      if (ax - h.b <= lv.tol) continue;

      // The new optimum lies on h: eliminate its largest coefficient.
      int e = 0;
      for (int j = 1; j < K; ++j) {
        if (std::abs(h.a[j]) > std::abs(h.a[e])) e = j;
      }
      const double ae = h.a[e];
      if (std::abs(ae) <= kZeroCoef) return false;  // 0·x <= b with b < -tol.
      const double ae_inv = 1.0 / ae;
      const double* a = h.a.data();

      // Sub-rows: the box of x_e (now an ordinary row), then rows[0, i).
      LpRow* sub = stack;
      int ms = 0;
      LpRow box;
      box.a.setZero();
      box.b = lv.bound;
      box.a[e] = 1.0;
      ProjectRow<K>(e, a, h.b, ae_inv, box, sub[ms++]);
      box.a[e] = -1.0;
      ProjectRow<K>(e, a, h.b, ae_inv, box, sub[ms++]);
      for (int r = 0; r < i; ++r) ProjectRow<K>(e, a, h.b, ae_inv, rows[r], sub[ms++]);

      double cs[K - 1];
      const double fc = c[e] * ae_inv;
      for (int j = 0, jj = 0; j < K; ++j) {
        if (j != e) cs[jj++] = c[j] - fc * a[j];
      }
      double y[K - 1];
      if (!SolveLevel<K - 1>(cs, sub, ms, stack + ms, lv, y)) return false;

      double rest = h.b;
      for (int j = 0, jj = 0; j < K; ++j) {
        if (j == e) continue;
        x[j] = y[jj++];
        rest -= a[j] * x[j];
      }
      x[e] = rest * ae_inv;
      // Move-to-front: rows that were tight once tend to be tight at the optimum, and checking
      // them first makes the next subproblems start near their optimum. The set of the first
      // i + 1 rows is unchanged, so the loop invariant (x optimal for them) still holds.
      std::rotate(rows, rows + i, rows + i + 1);
    }
    return true;
  }
}

bool Solve(int dim, const double* c, LpRow* rows, int m, LpRow* stack, const Level& lv, double* x) {
  switch (dim) {
    case 1:
      return SolveLevel<1>(c, rows, m, stack, lv, x);
    case 2:
      return SolveLevel<2>(c, rows, m, stack, lv, x);
    case 3:
      return SolveLevel<3>(c, rows, m, stack, lv, x);
    default:
      return SolveLevel<4>(c, rows, m, stack, lv, x);
  }
}

}  // namespace

namespace {

// The result at optimum x (first dim entries): kUnbounded if x lies on the variable box.
template <class X>
LpResult Optimum(int dim, const LpVec& c, const X& x, const LpOptions& options) {
  LpResult res;
  res.status = LpStatus::kOptimal;
  for (int j = 0; j < dim; ++j) {
    res.x[j] = x[j];
    res.value += c[j] * x[j];
    if (std::abs(x[j]) >= options.bound * (1.0 - kOnBound)) res.status = LpStatus::kUnbounded;
  }
  return res;
}

}  // namespace

LpResult SolveLp(int dim, const LpVec& c, std::span<const LpRow> rows, Rng& rng, LpWorkspace& ws,
                 const LpOptions& options) {
  if (dim < 1 || dim > kLpMaxDim) throw Error("SolveLp: dimension must be in 1..4");
  if (!(options.bound > 0.0) || !std::isfinite(options.bound)) {
    throw Error("SolveLp: options.bound must be finite and > 0");
  }
  const int m = static_cast<int>(rows.size());

  // Random order (Fisher-Yates), then the permuted copy at the bottom of the scratch stack,
  // then room for dim - 1 levels of at most m + 2 * dim rows each.
  if (ws.order.size() < rows.size()) ws.order.resize(rows.size());
  for (int i = 0; i < m; ++i) ws.order[static_cast<std::size_t>(i)] = i;
  for (int i = m - 1; i > 0; --i) {
    const auto j = static_cast<std::size_t>(rng.Below(static_cast<std::uint64_t>(i) + 1));
    std::swap(ws.order[static_cast<std::size_t>(i)], ws.order[j]);
  }
  const std::size_t need =
      static_cast<std::size_t>(m) +
      static_cast<std::size_t>(dim) * (rows.size() + std::size_t{2} * kLpMaxDim);
  if (ws.scratch.size() < need) ws.scratch.resize(need);
  LpRow* base = ws.scratch.data();
  for (int i = 0; i < m; ++i) {
    base[i] = rows[static_cast<std::size_t>(ws.order[static_cast<std::size_t>(i)])];
  }

  Level lv{options.bound, options.feasibility_tol, 0.0};
  double cmax = 0.0;
  for (int j = 0; j < dim; ++j) cmax = std::max(cmax, std::abs(c[j]));
  lv.c_zero = kZeroObjective * cmax;

  double cc[kLpMaxDim];
  for (int j = 0; j < dim; ++j) cc[j] = c[j];
  double x[kLpMaxDim] = {0.0, 0.0, 0.0, 0.0};
  LpResult res;
  if (!Solve(dim, cc, base, m, base + m, lv, x)) {
    res.status = LpStatus::kInfeasible;
    return res;
  }
  return Optimum(dim, c, x, options);
}

// Eigen 3.4's partialPivLu().solve() on a 4×4, step for step: see lp.hpp.
LpVec SolveLinear4(Eigen::Matrix4d a, LpVec b) {
  int swap_with[kLpMaxDim];
  for (int k = 0; k < kLpMaxDim - 1; ++k) {
    int p = k;
    double big = std::abs(a(k, k));
    for (int i = k + 1; i < kLpMaxDim; ++i) {
      const double s = std::abs(a(i, k));
      if (s > big) {
        big = s;
        p = i;
      }
    }
    swap_with[k] = p;
    if (big != 0.0) {
      if (p != k) a.row(k).swap(a.row(p));
      for (int i = k + 1; i < kLpMaxDim; ++i) a(i, k) /= a(k, k);
    }
    for (int j = k + 1; j < kLpMaxDim; ++j)
      for (int i = k + 1; i < kLpMaxDim; ++i) a(i, j) -= a(i, k) * a(k, j);
  }
  swap_with[kLpMaxDim - 1] = kLpMaxDim - 1;
  for (int k = 0; k < kLpMaxDim; ++k) std::swap(b[k], b[swap_with[k]]);
  b[1] -= a(1, 0) * b[0];
  b[2] -= a(2, 0) * b[0] + a(2, 1) * b[1];
  b[3] -= a(3, 0) * b[0] + (a(3, 1) * b[1] + a(3, 2) * b[2]);
  b[3] /= a(3, 3);
  b[2] -= a(2, 3) * b[3];
  b[2] /= a(2, 2);
  b[1] -= a(1, 2) * b[2] + a(1, 3) * b[3];
  b[1] /= a(1, 1);
  b[0] -= a(0, 1) * b[1] + (a(0, 2) * b[2] + a(0, 3) * b[3]);
  b[0] /= a(0, 0);
  return b;
}

namespace {

// The variable box as rows (+x_j <= bound, -x_j <= bound for j < dim), written to out[0, 2 dim).
void StageBoxRows(int dim, double bound, LpRow* out) {
  for (int j = 0; j < dim; ++j) {
    for (int s = 0; s < 2; ++s) {
      LpRow& r = out[2 * j + s];
      r.a.setZero();
      r.a[j] = s == 0 ? 1.0 : -1.0;
      r.b = bound;
    }
  }
}

// The multipliers mu of the projection of g on the working set's rows: G mu = M g with G the
// rows' Gram matrix, by LDL^T with diagonal pivoting (k <= 4, written out: this runs at every
// pivot of every door LP). False if the rows are nearly dependent (a pivot below 1e-9 of the
// largest), when the multipliers would be noise.
bool WorkingSetMultipliers(const LpRow* all, const int* work, int k, const LpVec& g, double* mu) {
  double a[kLpMaxDim][kLpMaxDim];
  double r[kLpMaxDim];
  int perm[kLpMaxDim];
  for (int u = 0; u < k; ++u) {
    perm[u] = u;
    r[u] = all[work[u]].a.dot(g);
    for (int v = 0; v <= u; ++v) a[u][v] = a[v][u] = all[work[u]].a.dot(all[work[v]].a);
  }
  double dmax = 0.0;
  double dmin = std::numeric_limits<double>::infinity();
  for (int j = 0; j < k; ++j) {
    int q = j;
    for (int i = j + 1; i < k; ++i)
      if (a[i][i] > a[q][q]) q = i;
    if (q != j) {  // Symmetric swap of j and q.
      for (int i = 0; i < k; ++i) std::swap(a[i][j], a[i][q]);
      for (int i = 0; i < k; ++i) std::swap(a[j][i], a[q][i]);
      std::swap(r[j], r[q]);
      std::swap(perm[j], perm[q]);
    }
    const double d = a[j][j];
    if (!(d > 0.0)) return false;
    dmax = std::max(dmax, d);
    dmin = std::min(dmin, d);
    for (int i = j + 1; i < k; ++i) a[i][j] /= d;  // L below the diagonal.
    for (int i = j + 1; i < k; ++i)
      for (int l = j + 1; l <= i; ++l) {
        a[i][l] -= a[i][j] * a[l][j] * d;
        a[l][i] = a[i][l];
      }
  }
  if (!(dmin > 1e-9 * dmax)) return false;
  double y[kLpMaxDim];
  for (int i = 0; i < k; ++i) {  // L y = r.
    y[i] = r[i];
    for (int j = 0; j < i; ++j) y[i] -= a[i][j] * y[j];
  }
  for (int i = 0; i < k; ++i) y[i] /= a[i][i];
  for (int i = k - 1; i >= 0; --i)  // L^T w = y.
    for (int j = i + 1; j < k; ++j) y[i] -= a[j][i] * y[j];
  for (int i = 0; i < k; ++i) mu[perm[i]] = y[i];
  return true;
}

// SolveLpFrom's method. `trusted_start`: the caller built the start to be feasible (the
// Chebyshev LPs' t = the smallest slack), so the check of every row at it is skipped.
// With `warm` (warm->count == dim), the method starts at the vertex of those rows instead of
// `start` if that vertex is feasible; otherwise it gives up at once (the caller then starts
// cold). `basis`, if given, receives the working set of an optimal end (count 0 otherwise).
LpResult ActiveSet(int dim, const LpVec& c, std::span<const LpRow> rows, const LpVec& start,
                   LpWorkspace& ws, const LpOptions& options, int max_pivots, bool trusted_start,
                   const LpBasis* warm = nullptr, LpBasis* basis = nullptr,
                   bool box_follows_rows = false) {
  if (basis != nullptr) basis->count = 0;
  const int m = static_cast<int>(rows.size());
  const int total = m + 2 * dim;  // The rows, then the variable box (+x_j <= B, -x_j <= B).
  const LpRow* all = rows.data();
  // box_follows_rows: the caller staged the box rows (StageBoxRows) right after `rows`, and
  // dim is kLpMaxDim (no padding), so the rows are read in place instead of copied.
  if (!box_follows_rows) {
    if (ws.scratch.size() < static_cast<std::size_t>(total))
      ws.scratch.resize(static_cast<std::size_t>(total));
    LpRow* staged = ws.scratch.data();
    for (int i = 0; i < m; ++i) {
      staged[i] = rows[static_cast<std::size_t>(i)];
      for (int j = dim; j < kLpMaxDim; ++j) staged[i].a[j] = 0.0;
    }
    StageBoxRows(dim, options.bound, staged + m);
    all = staged;
  }
  // Maximise g·x with g = -c; padding entries stay zero so 4-vectors serve every dim.
  LpVec g = LpVec::Zero();
  LpVec x = LpVec::Zero();
  for (int j = 0; j < dim; ++j) {
    g[j] = -c[j];
    x[j] = start[j];
  }
  for (int i = 0; i < total && !trusted_start; ++i) {
    const double v = all[i].a.dot(x) - all[i].b;
    if (!(v <= options.feasibility_tol))
      throw Error("SolveLpFrom: the start violates row " + std::to_string(i) + " by " +
                  std::to_string(v));
  }
  const double gnorm = g.norm();
  LpResult res;
  res.status = LpStatus::kGaveUp;  // Every early return below gives up; Seidel's method answers.
  // The variable box's rows (+x_j <= B, -x_j <= B, after the m rows) are e_j and -e_j: their
  // a·y is +-y_j exactly (the other products are zeros), so they are tested without dot
  // products, with the same results bit for bit (y finite, as at every call).
  auto feasible = [&](const LpVec& y) {
    for (int i = 0; i < m; ++i)
      if (all[i].a.dot(y) - all[i].b > options.feasibility_tol) return false;
    for (int j = 0; j < dim; ++j)
      if (y[j] - all[m + 2 * j].b > options.feasibility_tol ||
          -y[j] - all[m + 2 * j + 1].b > options.feasibility_tol)
        return false;
    return true;
  };
  // Working set: independent rows tight at x (at most dim), kept in ascending order.
  int work[kLpMaxDim];
  int k = 0;
  bool moved = true;  // x is not (yet) the exact vertex of a warm start's rows.
  if (warm != nullptr) {
    const int kw = warm->count;
    if (kw < 1 || kw > dim || gnorm == 0.0) return res;
    for (int u = 0; u < kw; ++u) {
      work[u] = warm->rows[static_cast<std::size_t>(u)];
      if (work[u] < 0 || work[u] >= total || (u > 0 && work[u] <= work[u - 1])) return res;
    }
    LpVec point;
    if (kw == dim) {  // The vertex of the rows.
      Eigen::Matrix<double, kLpMaxDim, kLpMaxDim> a = Eigen::Matrix4d::Identity();
      Eigen::Matrix<double, kLpMaxDim, 1> b = Eigen::Matrix<double, kLpMaxDim, 1>::Zero();
      for (int u = 0; u < kw; ++u) {
        a.row(u) = all[work[u]].a.transpose();
        b[u] = all[work[u]].b;
      }
      point = SolveLinear4(a, b);
    } else {  // The point of the rows' planes nearest warm->point: point + A^T y.
      Eigen::Matrix<double, kLpMaxDim, kLpMaxDim> gram = Eigen::Matrix4d::Identity();
      Eigen::Matrix<double, kLpMaxDim, 1> r = Eigen::Matrix<double, kLpMaxDim, 1>::Zero();
      for (int u = 0; u < kw; ++u) {
        r[u] = all[work[u]].b - all[work[u]].a.dot(warm->point);
        for (int v = 0; v < kw; ++v) gram(u, v) = all[work[u]].a.dot(all[work[v]].a);
      }
      const LpVec y = SolveLinear4(gram, r);
      point = warm->point;
      for (int u = 0; u < kw; ++u) point += y[u] * all[work[u]].a;
    }
    if (!point.allFinite() || !feasible(point)) return res;  // Not a point of this LP.
    x = point;
    k = kw;
    moved = false;
  }
  if (gnorm == 0.0) {  // Zero objective: the start is optimal.
    res.status = LpStatus::kOptimal;
    res.x = x;
    return res;
  }
  const int limit = max_pivots > 0 ? max_pivots : 64 + 4 * total;
  bool optimal = false;
  for (int pivot = 0; pivot < limit && !optimal; ++pivot) {
    // Projected gradient p = g - M^T mu, with M mu the projection of g on the rows of W.
    LpVec p = g;
    Eigen::Matrix<double, kLpMaxDim, 1> mu = Eigen::Matrix<double, kLpMaxDim, 1>::Zero();
    if (k > 0) {
      // Nearly dependent rows: their multipliers are noise, so give up (Seidel answers).
      if (!WorkingSetMultipliers(all, work, k, g, mu.data())) return res;
      for (int u = 0; u < k; ++u) p -= mu[u] * all[work[u]].a;
    }
    const double pn = p.norm();
    // dim rows whose gradient projection is not zero are dependent (a row entered almost in
    // their span): the multipliers mean nothing, so give up and let Seidel's method answer.
    if (k == dim && pn > 1e-10 * gnorm) return res;
    // In exact arithmetic g·p = |p|^2. A projection that misses this by half is rounding noise
    // from a badly conditioned working set (a thin wedge of nearly parallel rows): stepping
    // along it can lower the objective, so x counts as stationary on W.
    if (pn <= 1e-10 * gnorm || g.dot(p) < 0.5 * pn * pn) {
      // Stationary on W: optimal unless a multiplier is negative; then leave that row
      // (the lowest-index one: Bland's rule).
      int leave = -1;
      for (int u = 0; u < k; ++u)
        if (mu[u] < -1e-11 * gnorm && (leave < 0 || work[u] < work[leave])) leave = u;
      if (leave < 0) {
        // Stationary with multipliers >= 0 proves x optimal only if the working rows are
        // tight at x: long steps leave x off them by rounding (3.7e-7 m was seen), and then
        // g·y - g·x <= sum mu_u (b_u - a_u·x) for every feasible y is the certificate. A gap
        // above the feasibility tolerance gives up, and Seidel's method answers.
        double gap = 0.0;
        for (int u = 0; u < k; ++u)
          gap += std::max(mu[u], 0.0) * std::max(all[work[u]].b - all[work[u]].a.dot(x), 0.0);
        if (!(gap <= options.feasibility_tol * gnorm)) return res;
        optimal = true;
        break;
      }
      for (int u = leave; u + 1 < k; ++u) work[u] = work[u + 1];
      --k;
      continue;
    }
    p /= pn;
    // Ratio test: the first row met along p (lowest index on ties).
    int enter = -1;
    double step = std::numeric_limits<double>::infinity();
    // Row i, with a·p = ap and (asked only if ap > 0) a·x = ax(). True when the step becomes
    // zero: every alpha is >= 0 (or -0), so no later row can be met first and the test ends.
    auto meet = [&](int i, double ap, auto ax) {
      if (ap <= 1e-12) return false;
      const double alpha = std::max(all[i].b - ax(), 0.0) / ap;
      if (!(alpha < step)) return false;
      // Rows of W are not met; asked only of a row that would be the first met (few are).
      for (int u = 0; u < k; ++u)
        if (work[u] == i) return false;
      step = alpha;
      enter = i;
      return alpha == 0.0;
    };
    bool blocked = false;  // A zero step: a degenerate vertex (~a quarter of the tests).
    for (int i = 0; i < m; ++i)
      if (meet(i, all[i].a.dot(p), [&] { return all[i].a.dot(x); })) {
        blocked = true;
        break;
      }
    // The box rows in their order, a·p = +-p_j and a·x = +-x_j exactly (as in `feasible`; x
    // stays finite: a finite start, finite steps). A p that is not finite has every a·p NaN or
    // zero, so it meets no box row, as the dot products gave.
    if (std::isfinite(pn))
      for (int j = 0; j < dim && !blocked; ++j)
        blocked = meet(m + 2 * j, p[j], [&] { return x[j]; }) ||
                  meet(m + 2 * j + 1, -p[j], [&] { return -x[j]; });
    if (enter < 0) break;  // Cannot happen: the box rows bound every direction.
    x += step * p;
    moved = true;
    int pos = k++;
    while (pos > 0 && work[pos - 1] > enter) {
      work[pos] = work[pos - 1];
      --pos;
    }
    work[pos] = enter;
  }
  if (!optimal) return res;  // The pivot limit: give up.
  auto done = [&](const LpVec& y) {
    if (basis != nullptr) {
      basis->count = k;
      for (int u = 0; u < k; ++u) basis->rows[static_cast<std::size_t>(u)] = work[u];
      basis->point = y;
    }
    return Optimum(dim, c, y, options);
  };
  // A warm start that is optimal: x is its point (the vertex solved exactly), checked feasible.
  if (!moved) return done(x);
  if (k == dim) {
    // A vertex: solve its rows exactly, removing the rounding the steps accumulated.
    Eigen::Matrix<double, kLpMaxDim, kLpMaxDim> a = Eigen::Matrix4d::Identity();
    Eigen::Matrix<double, kLpMaxDim, 1> b = Eigen::Matrix<double, kLpMaxDim, 1>::Zero();
    for (int u = 0; u < k; ++u) {
      a.row(u) = all[work[u]].a.transpose();
      b[u] = all[work[u]].b;
    }
    const LpVec exact = SolveLinear4(a, b);
    if (exact.allFinite() && (exact - x).lpNorm<Eigen::Infinity>() <= 1e-7 && feasible(exact))
      return done(exact);
  }
  // The steps' rounding must not have left the feasible set; if it did, Seidel's method answers.
  if (!feasible(x)) return res;
  return done(x);
}

}  // namespace

LpResult SolveLpFrom(int dim, const LpVec& c, std::span<const LpRow> rows, const LpVec& start,
                     LpWorkspace& ws, const LpOptions& options, int max_pivots) {
  if (dim < 1 || dim > kLpMaxDim) throw Error("SolveLpFrom: dimension must be in 1..4");
  if (!(options.bound > 0.0) || !std::isfinite(options.bound))
    throw Error("SolveLpFrom: options.bound must be finite and > 0");
  return ActiveSet(dim, c, rows, start, ws, options, max_pivots, false);
}

namespace {

void StageChebyshevRow(const Halfspace& h, LpWorkspace& ws) {
  LpRow r;
  r.a << h.n.x(), h.n.y(), h.n.z(), 1.0;
  r.b = h.d;
  ws.rows.push_back(r);
}

// max t s.t. n·x + t <= d over the rows staged in ws.rows, and t <= cap. Starts at the hint
// with t the smallest slack there (a feasible point of every Chebyshev LP); Seidel's method
// answers if the active-set method gives up (LpStatus::kGaveUp).
ChebyshevBall SolveStagedChebyshev(Rng& rng, LpWorkspace& ws, double cap, const Vec3& hint,
                                   LpMethod method, const LpBasis* warm = nullptr,
                                   LpBasis* basis = nullptr) {
  if (basis != nullptr) basis->count = 0;
  LpRow top;
  top.a << 0.0, 0.0, 0.0, 1.0;
  top.b = cap;
  ws.rows.push_back(top);

  LpVec c(0.0, 0.0, 0.0, -1.0);
  const LpOptions options;
  LpVec start(hint.x(), hint.y(), hint.z(), cap);
  for (const LpRow& r : ws.rows)
    start[3] = std::min(start[3], r.b - r.a.head<3>().dot(start.head<3>()));
  // The box rows once, after the rows: both active-set calls read them in place.
  const std::size_t m = ws.rows.size();
  ws.rows.resize(m + 2 * kLpMaxDim);
  StageBoxRows(kLpMaxDim, options.bound, ws.rows.data() + m);
  const std::span<const LpRow> rows(ws.rows.data(), m);
  LpResult lp;
  lp.status = LpStatus::kGaveUp;  // A hint outside the variable box: Seidel's method only.
  // A warm start first (its vertex, if feasible); the cold start from the hint otherwise.
  if (method == LpMethod::kActiveSet && warm != nullptr && warm->count > 0)
    lp = ActiveSet(4, c, rows, start, ws, options, 0, true, warm, basis, true);
  if (lp.status == LpStatus::kGaveUp && method == LpMethod::kActiveSet && hint.allFinite() &&
      hint.cwiseAbs().maxCoeff() < options.bound && start[3] > -options.bound)
    lp = ActiveSet(4, c, rows, start, ws, options, 0, true, nullptr, basis,
                   true);  // start feasible by construction
  if (lp.status == LpStatus::kGaveUp) lp = SolveLp(4, c, rows, rng, ws, options);
  ws.rows.resize(m);
  ChebyshevBall ball;
  if (lp.status == LpStatus::kInfeasible) return ball;
  ball.center = lp.x.head<3>();
  ball.radius = std::min(lp.x[3], cap);
  ball.unbounded = lp.status == LpStatus::kUnbounded &&
                   (ball.center.cwiseAbs().array() >= options.bound * (1.0 - kOnBound)).any();
  return ball;
}

}  // namespace

ChebyshevBall Chebyshev(std::span<const Polytope* const> parts, Rng& rng, LpWorkspace& ws,
                        double cap, const Vec3& hint, LpMethod method) {
  ws.rows.clear();
  for (const Polytope* p : parts)
    for (const Halfspace& h : p->rows()) StageChebyshevRow(h, ws);
  return SolveStagedChebyshev(rng, ws, cap, hint, method);
}

ChebyshevBall ChebyshevOfHalfspaces(std::span<const Halfspace> rows, Rng& rng, LpWorkspace& ws,
                                    double cap, const Vec3& hint, LpMethod method) {
  ws.rows.clear();
  for (const Halfspace& h : rows) StageChebyshevRow(h, ws);
  return SolveStagedChebyshev(rng, ws, cap, hint, method);
}

ChebyshevBall ChebyshevOfHalfspaces(std::span<const Halfspace> rows, const LpBasis* warm,
                                    LpBasis& basis, Rng& rng, LpWorkspace& ws, double cap,
                                    const Vec3& hint, LpMethod method) {
  ws.rows.clear();
  for (const Halfspace& h : rows) StageChebyshevRow(h, ws);
  return SolveStagedChebyshev(rng, ws, cap, hint, method, warm, &basis);
}

ChebyshevBall Chebyshev(const Polytope& p, Rng& rng, LpWorkspace& ws, double cap, const Vec3& hint,
                        LpMethod method) {
  const Polytope* parts[1] = {&p};
  return Chebyshev(parts, rng, ws, cap, hint, method);
}

ChebyshevBall ChebyshevOfIntersection(const Polytope& a, const Polytope& b, Rng& rng,
                                      LpWorkspace& ws, double cap, const Vec3& hint,
                                      LpMethod method) {
  const Polytope* parts[2] = {&a, &b};
  return Chebyshev(parts, rng, ws, cap, hint, method);
}

LpResult MaximizeOver(const Polytope& p, const Vec3& n, Rng& rng, LpWorkspace& ws) {
  ws.rows.clear();
  for (const Halfspace& h : p.rows()) {
    LpRow r;
    r.a << h.n.x(), h.n.y(), h.n.z(), 0.0;
    r.b = h.d;
    ws.rows.push_back(r);
  }
  LpVec c = LpVec::Zero();
  c.head<3>() = -n;
  LpResult res = SolveLp(3, c, ws.rows, rng, ws);
  res.value = -res.value;  // Report max n·x, not the minimised -n·x.
  return res;
}

}  // namespace dfsr
