#include "dfsr/planning/qp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dfsr/geometry/types.hpp"

namespace dfsr::planning {
namespace {

using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Bounds beyond this are infinite (OSQP's OSQP_INFTY convention).
constexpr double kBig = 1e20;

double InfNorm(const VectorXd& v) { return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>(); }

// Column-wise infinity norms of a column-major sparse matrix.
VectorXd ColumnNorms(const SparseMatrix& m) {
  VectorXd out = VectorXd::Zero(m.cols());
  for (int j = 0; j < m.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(m, j); it; ++it)
      out[j] = std::max(out[j], std::abs(it.value()));
  return out;
}
VectorXd RowNorms(const SparseMatrix& m) {
  VectorXd out = VectorXd::Zero(m.rows());
  for (int j = 0; j < m.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(m, j); it; ++it)
      out[it.row()] = std::max(out[it.row()], std::abs(it.value()));
  return out;
}
// 1/sqrt(norm), with zero and tiny norms left unscaled and the factor kept in a sane range.
VectorXd ScaleOf(const VectorXd& norms) {
  VectorXd out(norms.size());
  for (Eigen::Index i = 0; i < norms.size(); ++i)
    out[i] = norms[i] < 1e-4 ? 1.0 : std::clamp(1.0 / std::sqrt(norms[i]), 1e-4, 1e4);
  return out;
}

void Check(const QpProblem& qp) {
  const Eigen::Index n = qp.p.rows(), m = qp.a.rows();
  if (qp.p.cols() != n || qp.q.size() != n || (m > 0 && qp.a.cols() != n) || qp.l.size() != m ||
      qp.u.size() != m)
    throw Error("SolveQp: inconsistent sizes (P " + std::to_string(n) + "x" +
                std::to_string(qp.p.cols()) + ", q " + std::to_string(qp.q.size()) + ", A " +
                std::to_string(m) + "x" + std::to_string(qp.a.cols()) + ", l " +
                std::to_string(qp.l.size()) + ", u " + std::to_string(qp.u.size()) + ")");
  if (n == 0) throw Error("SolveQp: no variables");
  if (!qp.q.allFinite()) throw Error("SolveQp: q is not finite");
  for (int j = 0; j < qp.p.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(qp.p, j); it; ++it)
      if (!std::isfinite(it.value())) throw Error("SolveQp: P is not finite");
  for (int j = 0; j < qp.a.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(qp.a, j); it; ++it)
      if (!std::isfinite(it.value())) throw Error("SolveQp: A is not finite");
  for (Eigen::Index i = 0; i < m; ++i)
    if (std::isnan(qp.l[i]) || std::isnan(qp.u[i]) || qp.l[i] > qp.u[i])
      throw Error("SolveQp: bounds of row " + std::to_string(i) + " are NaN or have l > u");
}

}  // namespace

const char* ToString(QpStatus s) {
  switch (s) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kAccepted:
      return "accepted";
    case QpStatus::kPrimalInfeasible:
      return "primal infeasible";
    case QpStatus::kMaxIterations:
      return "iteration limit";
  }
  return "?";
}

struct QpWorkspace::Scaled {
  Eigen::Index n = 0, m = 0;
  SparseMatrix ps, as, at;  // Scaled P, A and A'.
  VectorXd qs, d, e;        // Scaled q; x = D x̄, constraints scaled by E.
  double c = 1.0;           // Cost scale.
  VectorXd l_raw, u_raw;    // Unscaled bounds (for the infeasibility certificate).
  VectorXd l, u;            // Scaled bounds (±inf beyond kBig).
  double rho = 0.1;
  VectorXd r;                             // Per-row step sizes.
  std::size_t solver_factorizations = 0;  // The solver's count after our last Factor.
  bool factored = false;
};

QpWorkspace::QpWorkspace(const QpProblem& qp, LinearSolver& solver, const QpOptions& o)
    : solver_(solver), options_(o), s_(std::make_unique<Scaled>()) {
  Check(qp);
  if (!(o.rho > 0) || !(o.sigma > 0) || !(o.alpha > 0 && o.alpha < 2) || o.check_every < 1 ||
      !(o.accept_eps > 0))
    throw Error(
        "SolveQp: options need rho > 0, sigma > 0, alpha in (0, 2), check_every >= 1, "
        "accept_eps > 0");
  Scaled& w = *s_;
  const Eigen::Index n = qp.p.rows(), m = qp.a.rows();
  w.n = n;
  w.m = m;
  const SparseMatrix a = m > 0 ? qp.a : SparseMatrix(0, n);

  // Modified Ruiz equilibration of [P A'; A 0]: x = D x̄, constraints scaled by E, cost by c.
  w.d = VectorXd::Ones(n);
  w.e = VectorXd::Ones(m);
  w.ps = qp.p;
  w.as = a;
  for (int k = 0; k < o.scaling_iterations; ++k) {
    const VectorXd col = ColumnNorms(w.ps).cwiseMax(ColumnNorms(w.as));
    const VectorXd dk = ScaleOf(col);
    const VectorXd ek = ScaleOf(RowNorms(w.as));
    w.ps = dk.asDiagonal() * w.ps * dk.asDiagonal();
    w.as = ek.asDiagonal() * w.as * dk.asDiagonal();
    w.d = w.d.cwiseProduct(dk);
    w.e = w.e.cwiseProduct(ek);
  }
  w.qs = w.d.cwiseProduct(qp.q);
  if (o.scaling_iterations > 0) {
    const double mean_col = n > 0 ? ColumnNorms(w.ps).mean() : 0.0;
    const double scale = std::max(mean_col, InfNorm(w.qs));
    if (scale > 1e-4) w.c = std::clamp(1.0 / scale, 1e-4, 1e4);
  }
  w.ps *= w.c;
  w.qs *= w.c;
  w.at = w.as.transpose();
  w.rho = o.rho;
  SetBounds(qp.l, qp.u);
}

QpWorkspace::~QpWorkspace() = default;

void QpWorkspace::SetBounds(const VectorXd& l, const VectorXd& u) {
  Scaled& w = *s_;
  w.l_raw = l;
  w.u_raw = u;
  w.l.resize(w.m);
  w.u.resize(w.m);
  for (Eigen::Index i = 0; i < w.m; ++i) {
    w.l[i] = l[i] <= -kBig ? -kInf : l[i] * w.e[i];
    w.u[i] = u[i] >= kBig ? kInf : u[i] * w.e[i];
  }
  // The step sizes depend on which rows are equalities and which are free: a change there
  // needs a new factorisation.
  const VectorXd old = w.r;
  SetRho(w.rho);
  if (old.size() != w.r.size() || old != w.r) w.factored = false;
}

void QpWorkspace::SetRho(double rho) {
  Scaled& w = *s_;
  w.rho = rho;
  w.r.resize(w.m);
  for (Eigen::Index i = 0; i < w.m; ++i) {
    const bool free_row = w.l[i] == -kInf && w.u[i] == kInf;
    w.r[i] = free_row                            ? 1e-6
             : std::abs(w.u[i] - w.l[i]) < 1e-12 ? options_.eq_rho_scale * rho
                                                 : rho;
  }
}

void QpWorkspace::Factor() {
  Scaled& w = *s_;
  SparseMatrix identity(w.n, w.n);
  identity.setIdentity();
  SparseMatrix k = w.ps + options_.sigma * identity + SparseMatrix(w.at * w.r.asDiagonal() * w.as);
  k.makeCompressed();
  solver_.Factor(k);
  ++factorizations_;
  w.solver_factorizations = solver_.factorizations();
  w.factored = true;
}

void QpWorkspace::UpdateBounds(const VectorXd& l, const VectorXd& u) {
  const Eigen::Index m = s_->m;
  if (l.size() != m || u.size() != m)
    throw Error("QpWorkspace::UpdateBounds: bounds of size " + std::to_string(l.size()) + " and " +
                std::to_string(u.size()) + " for " + std::to_string(m) + " rows");
  for (Eigen::Index i = 0; i < m; ++i)
    if (std::isnan(l[i]) || std::isnan(u[i]) || l[i] > u[i])
      throw Error("SolveQp: bounds of row " + std::to_string(i) + " are NaN or have l > u");
  SetBounds(l, u);
}

void QpWorkspace::ResetRho() {
  if (s_->rho == options_.rho) return;
  SetRho(options_.rho);
  s_->factored = false;
}

QpResult QpWorkspace::Solve(const VectorXd& x0, const VectorXd& y0, const Accept& accept) {
  Scaled& w = *s_;
  const QpOptions& o = options_;
  const Eigen::Index n = w.n, m = w.m;
  const VectorXd &d = w.d, &e = w.e, &l = w.l, &u = w.u, &qs = w.qs;
  const SparseMatrix &ps = w.ps, &as = w.as, &at = w.at;
  const double c = w.c;
  // Another workspace may have used the solver since: its factorisation is then not ours.
  if (!w.factored || solver_.factorizations() != w.solver_factorizations) Factor();
  const std::size_t factorizations0 = factorizations_;

  VectorXd x = VectorXd::Zero(n);
  if (x0.size() == n) x = d.cwiseInverse().cwiseProduct(x0);
  VectorXd z = (as * x).cwiseMax(l).cwiseMin(u);
  VectorXd y = VectorXd::Zero(m);
  // y = E ȳ / c, so ȳ = c E^-1 y.
  if (y0.size() == m && m > 0) y = c * e.cwiseInverse().cwiseProduct(y0);
  QpResult res;
  VectorXd y_prev = y;
  for (int it = 1; it <= o.max_iterations; ++it) {
    y_prev = y;
    const VectorXd& r = w.r;
    const VectorXd rhs = o.sigma * x - qs + at * (r.cwiseProduct(z) - y);
    const VectorXd xt = solver_.Solve(rhs);
    const VectorXd zt = as * xt;
    x = o.alpha * xt + (1.0 - o.alpha) * x;
    const VectorXd zh = o.alpha * zt + (1.0 - o.alpha) * z;
    const VectorXd zn = (zh + r.cwiseInverse().cwiseProduct(y)).cwiseMax(l).cwiseMin(u);
    y += r.cwiseProduct(zh - zn);
    z = zn;
    res.iterations = it;

    const bool adapt = o.adaptive_rho_interval > 0 && it % o.adaptive_rho_interval == 0;
    if (it % o.check_every != 0 && !adapt && it != o.max_iterations) continue;
    // Unscaled residuals: A x - z = E^-1 (Ā x̄ - z̄), P x + q + A'y = (1/c) D^-1 (...).
    const VectorXd ax = as * x, px = ps * x, aty = at * y;
    const double ax_n = InfNorm(e.cwiseInverse().cwiseProduct(ax));
    const double z_n = InfNorm(e.cwiseInverse().cwiseProduct(z));
    const double px_n = InfNorm(d.cwiseInverse().cwiseProduct(px)) / c;
    const double aty_n = InfNorm(d.cwiseInverse().cwiseProduct(aty)) / c;
    const double q_n = InfNorm(d.cwiseInverse().cwiseProduct(qs)) / c;
    res.primal_residual = InfNorm(e.cwiseInverse().cwiseProduct(ax - z));
    res.dual_residual = InfNorm(d.cwiseInverse().cwiseProduct(px + qs + aty)) / c;
    const double eps_p = o.eps_abs + o.eps_rel * std::max(ax_n, z_n);
    const double eps_d = o.eps_abs + o.eps_rel * std::max({px_n, aty_n, q_n});
    if (res.primal_residual <= eps_p && res.dual_residual <= eps_d) {
      res.status = QpStatus::kSolved;
      break;
    }
    if (accept) {
      const double ea = o.accept_eps;
      if (res.primal_residual <= ea + ea * std::max(ax_n, z_n) &&
          res.dual_residual <= ea + ea * std::max({px_n, aty_n, q_n}) &&
          accept(d.cwiseProduct(x))) {
        res.status = QpStatus::kAccepted;
        break;
      }
    }
    // Primal infeasibility: δy with A'δy ≈ 0 and u'max(δy,0) + l'min(δy,0) < 0 (unscaled).
    if (m > 0) {
      const VectorXd dy = e.cwiseProduct(y - y_prev);  // E ȳ / c up to the positive factor c.
      const double dy_n = InfNorm(dy);
      if (dy_n > 1e-30) {
        const double eps = o.eps_primal_infeasible * dy_n;
        const VectorXd atdy = d.cwiseInverse().cwiseProduct(at * (y - y_prev));
        double support = 0.0;
        bool unbounded_side = false;
        for (Eigen::Index i = 0; i < m; ++i) {
          if (dy[i] > eps) {
            if (w.u_raw[i] >= kBig)
              unbounded_side = true;
            else
              support += w.u_raw[i] * dy[i];
          } else if (dy[i] < -eps) {
            if (w.l_raw[i] <= -kBig)
              unbounded_side = true;
            else
              support += w.l_raw[i] * dy[i];
          }
        }
        if (!unbounded_side && InfNorm(atdy) <= eps && support < -eps) {
          res.status = QpStatus::kPrimalInfeasible;
          break;
        }
      }
    }
    if (adapt) {
      // ρ ← ρ·sqrt(relative primal residual / relative dual residual), in scaled units.
      const double rp = InfNorm(ax - z) / std::max({InfNorm(ax), InfNorm(z), 1e-30});
      const double rd =
          InfNorm(px + qs + aty) / std::max({InfNorm(px), InfNorm(aty), InfNorm(qs), 1e-30});
      const double proposed = std::clamp(w.rho * std::sqrt(rp / std::max(rd, 1e-30)), 1e-6, 1e6);
      if (proposed > w.rho * o.adaptive_rho_tolerance ||
          proposed < w.rho / o.adaptive_rho_tolerance) {
        // y is kept, z is kept: the ADMM state stays valid under a new ρ.
        SetRho(proposed);
        Factor();
      }
    }
  }
  res.x = d.cwiseProduct(x);
  res.y = m > 0 ? VectorXd(e.cwiseProduct(y) / c) : VectorXd();
  // The objective of the unscaled problem: 1/2 x'Px + q'x = (1/c)(1/2 x̄'P̄x̄ + q̄'x̄).
  res.objective = (0.5 * x.dot(ps * x) + qs.dot(x)) / c;
  res.factorizations = factorizations_ - factorizations0;
  return res;
}

QpResult SolveQp(const QpProblem& qp, LinearSolver& solver, const QpOptions& o,
                 const VectorXd& x0) {
  QpWorkspace workspace(qp, solver, o);
  return workspace.Solve(x0);
}

}  // namespace dfsr::planning
