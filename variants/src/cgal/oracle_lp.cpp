// The oracles' dense simplex method. Nothing here calls dfsr/geometry/lp.hpp.
#include "dfsr/variants/oracle_lp.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "dfsr/geometry/types.hpp"

namespace dfsr::oracle {
namespace {

constexpr double kPivotTol = 1e-11;    // A tableau entry below this is no pivot.
constexpr double kReducedTol = 1e-11;  // A reduced cost above -this is optimal.
constexpr double kBox = 1e4;           // |x_k| <= kBox m: beyond any map.

// The dual's tableau: `dim` equality rows over m dual variables y and `dim` artificials, the
// right-hand side last. Row k was multiplied by sign[k] so that its right-hand side is >= 0.
struct Tableau {
  int dim = 0, m = 0;
  std::vector<double> t;  // dim rows of (m + dim + 1) entries.
  std::vector<int> basis;
  std::vector<double> sign;
  int cols() const { return m + dim + 1; }
  double& at(int r, int c) { return t[static_cast<std::size_t>(r * cols() + c)]; }
  double rhs(int r) const { return t[static_cast<std::size_t>(r * cols() + m + dim)]; }
  void Pivot(int r, int c) {
    const double p = at(r, c);
    for (int j = 0; j < cols(); ++j) at(r, j) /= p;
    for (int k = 0; k < dim; ++k) {
      if (k == r) continue;
      const double f = at(k, c);
      if (f == 0.0) continue;
      for (int j = 0; j < cols(); ++j) at(k, j) -= f * at(r, j);
      at(k, c) = 0.0;
    }
    basis[static_cast<std::size_t>(r)] = c;
  }
};

// Reduced costs of every column under `cost` (size m + dim) and the current basis.
void ReducedCosts(Tableau& tb, const std::vector<double>& cost, std::vector<double>& red) {
  red.assign(static_cast<std::size_t>(tb.m + tb.dim), 0.0);
  for (int j = 0; j < tb.m + tb.dim; ++j) {
    double r = cost[static_cast<std::size_t>(j)];
    for (int k = 0; k < tb.dim; ++k)
      r -= cost[static_cast<std::size_t>(tb.basis[static_cast<std::size_t>(k)])] * tb.at(k, j);
    red[static_cast<std::size_t>(j)] = r;
  }
}

enum class Phase { kOptimal, kUnbounded, kGaveUp };

// Minimises cost over the tableau by Bland's rule; columns >= `enter_limit` never enter.
Phase Simplex(Tableau& tb, const std::vector<double>& cost, int enter_limit, int& pivots,
              int max_pivots) {
  std::vector<double> red;
  for (;;) {
    ReducedCosts(tb, cost, red);
    int enter = -1;
    for (int j = 0; j < enter_limit; ++j)
      if (red[static_cast<std::size_t>(j)] < -kReducedTol) {
        enter = j;
        break;
      }
    if (enter < 0) return Phase::kOptimal;
    int leave = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < tb.dim; ++k) {
      const double a = tb.at(k, enter);
      if (a <= kPivotTol) continue;
      const double ratio = tb.rhs(k) / a;
      if (ratio < best || (ratio == best && tb.basis[static_cast<std::size_t>(k)] <
                                                tb.basis[static_cast<std::size_t>(leave)])) {
        best = ratio;
        leave = k;
      }
    }
    if (leave < 0) return Phase::kUnbounded;
    if (++pivots > max_pivots) return Phase::kGaveUp;
    tb.Pivot(leave, enter);
  }
}

}  // namespace

DenseLpResult MaximizeDense(int dim, const Eigen::Vector4d& c, std::span<const DenseRow> rows) {
  if (dim < 1 || dim > 4) throw Error("MaximizeDense: dimension must be 1..4");
  DenseLpResult out;
  Tableau tb;
  tb.dim = dim;
  tb.m = static_cast<int>(rows.size());
  tb.t.assign(static_cast<std::size_t>(tb.dim * tb.cols()), 0.0);
  tb.basis.resize(static_cast<std::size_t>(dim));
  tb.sign.resize(static_cast<std::size_t>(dim));
  for (int k = 0; k < dim; ++k) {
    const double s = c[k] < 0.0 ? -1.0 : 1.0;
    tb.sign[static_cast<std::size_t>(k)] = s;
    for (int i = 0; i < tb.m; ++i) tb.at(k, i) = s * rows[static_cast<std::size_t>(i)].a[k];
    tb.at(k, tb.m + k) = 1.0;
    tb.at(k, tb.m + dim) = s * c[k];
    tb.basis[static_cast<std::size_t>(k)] = tb.m + k;
  }
  const int max_pivots = 64 + 8 * (tb.m + dim);
  int pivots = 0;
  // Phase 1: minimise the artificials' sum (a feasible dual point, if there is one).
  std::vector<double> cost(static_cast<std::size_t>(tb.m + dim), 0.0);
  for (int k = 0; k < dim; ++k) cost[static_cast<std::size_t>(tb.m + k)] = 1.0;
  if (Simplex(tb, cost, tb.m + dim, pivots, max_pivots) == Phase::kGaveUp) return out;
  double infeasibility = 0.0, scale = 1.0;
  for (int k = 0; k < dim; ++k) {
    if (tb.basis[static_cast<std::size_t>(k)] >= tb.m) infeasibility += tb.rhs(k);
    scale = std::max(scale, std::abs(c[k]));
  }
  if (infeasibility > 1e-9 * scale) {
    out.status = DenseLpResult::Status::kUnbounded;  // The dual is infeasible.
    return out;
  }
  // Drive the artificials left in the basis (at zero) out where a real column can replace them.
  for (int k = 0; k < dim; ++k) {
    if (tb.basis[static_cast<std::size_t>(k)] < tb.m) continue;
    for (int j = 0; j < tb.m; ++j)
      if (std::abs(tb.at(k, j)) > 1e-9) {
        tb.Pivot(k, j);
        break;
      }
  }
  // Phase 2: the dual objective; artificials never enter again.
  for (int i = 0; i < tb.m; ++i)
    cost[static_cast<std::size_t>(i)] = rows[static_cast<std::size_t>(i)].b;
  for (int k = 0; k < dim; ++k) cost[static_cast<std::size_t>(tb.m + k)] = 0.0;
  const Phase p2 = Simplex(tb, cost, tb.m, pivots, max_pivots);
  if (p2 == Phase::kGaveUp) return out;
  if (p2 == Phase::kUnbounded) {
    out.status = DenseLpResult::Status::kInfeasible;  // The dual is unbounded.
    return out;
  }
  // The primal point is the multiplier vector: the artificial column of row k has reduced
  // cost -sign[k] * x_k.
  std::vector<double> red;
  ReducedCosts(tb, cost, red);
  for (int k = 0; k < dim; ++k)
    out.x[k] = -tb.sign[static_cast<std::size_t>(k)] * red[static_cast<std::size_t>(tb.m + k)];
  out.value = c.head(dim).dot(out.x.head(dim));
  out.y.assign(rows.size(), 0.0);
  for (int k = 0; k < dim; ++k)
    if (tb.basis[static_cast<std::size_t>(k)] < tb.m)
      out.y[static_cast<std::size_t>(tb.basis[static_cast<std::size_t>(k)])] = tb.rhs(k);
  out.status = DenseLpResult::Status::kOptimal;
  return out;
}

namespace {

// The box rows |x_k| <= kBox (zero in the fourth coordinate).
void AddBoxRows(std::vector<DenseRow>& lp) {
  for (int k = 0; k < 3; ++k)
    for (double s : {1.0, -1.0}) {
      DenseRow r;
      r.a[k] = s;
      r.b = kBox;
      lp.push_back(r);
    }
}

}  // namespace

OracleBall LargestBall(std::span<const Halfspace> a, std::span<const Halfspace> b, double cap) {
  std::vector<DenseRow> lp;
  lp.reserve(a.size() + b.size() + 7);
  for (auto rows : {a, b})
    for (const Halfspace& h : rows) {
      DenseRow r;
      r.a << h.n, h.n.norm();
      r.b = h.d;
      lp.push_back(r);
    }
  AddBoxRows(lp);
  DenseRow top;  // t <= cap.
  top.a[3] = 1.0;
  top.b = cap;
  lp.push_back(top);
  const DenseLpResult s = MaximizeDense(4, Eigen::Vector4d(0, 0, 0, 1), lp);
  OracleBall ball;
  if (s.status != DenseLpResult::Status::kOptimal) return ball;
  ball.ok = true;
  ball.center = s.x.head<3>();
  ball.radius = s.x[3];
  return ball;
}

Aabb BoundsOfRows(std::span<const Halfspace> rows) {
  std::vector<DenseRow> lp;
  lp.reserve(rows.size() + 6);
  for (const Halfspace& h : rows) {
    DenseRow r;
    r.a.head<3>() = h.n;
    r.b = h.d;
    lp.push_back(r);
  }
  AddBoxRows(lp);
  Aabb box = Aabb::FromCorners(Vec3::Constant(-kBox), Vec3::Constant(kBox));
  for (int k = 0; k < 3; ++k)
    for (double s : {1.0, -1.0}) {
      const Eigen::Vector4d c = s * Eigen::Vector4d::Unit(k);
      const DenseLpResult r = MaximizeDense(3, c, lp);
      if (r.status != DenseLpResult::Status::kOptimal) continue;  // Keep the ±1e4 m side.
      // Weak duality: for every feasible x (|x_j| <= kBox by the box rows),
      // c·x = y·(A x) + (c - A^T y)·x <= b·y + |c - A^T y|_1 · kBox, for y >= 0.
      Eigen::Vector3d residual = c.head<3>();
      double bound = 0.0, scale = 0.0;
      for (std::size_t i = 0; i < lp.size(); ++i) {
        const double y = std::max(0.0, r.y[i]);
        residual -= y * lp[i].a.head<3>();
        bound += y * lp[i].b;
        scale += y * (std::abs(lp[i].b) + lp[i].a.head<3>().lpNorm<1>() * kBox);
      }
      // Plus the rounding of those sums (a generous bound on it).
      bound += residual.lpNorm<1>() * kBox + 1e-14 * scale;
      if (bound < kBox) (s > 0.0 ? box.hi : box.lo)[k] = s * bound;
    }
  return box;
}

}  // namespace dfsr::oracle
