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
    case QpStatus::kPrimalInfeasible:
      return "primal infeasible";
    case QpStatus::kMaxIterations:
      return "iteration limit";
  }
  return "?";
}

QpResult SolveQp(const QpProblem& qp, LinearSolver& solver, const QpOptions& o,
                 const VectorXd& x0) {
  Check(qp);
  if (!(o.rho > 0) || !(o.sigma > 0) || !(o.alpha > 0 && o.alpha < 2) || o.check_every < 1)
    throw Error("SolveQp: options need rho > 0, sigma > 0, alpha in (0, 2), check_every >= 1");
  const Eigen::Index n = qp.p.rows(), m = qp.a.rows();
  SparseMatrix a = m > 0 ? qp.a : SparseMatrix(0, n);

  // Modified Ruiz equilibration of [P A'; A 0]: x = D x̄, constraints scaled by E, cost by c.
  VectorXd d = VectorXd::Ones(n), e = VectorXd::Ones(m);
  SparseMatrix ps = qp.p;
  SparseMatrix as = a;
  for (int k = 0; k < o.scaling_iterations; ++k) {
    const VectorXd col = ColumnNorms(ps).cwiseMax(ColumnNorms(as));
    const VectorXd dk = ScaleOf(col);
    const VectorXd ek = ScaleOf(RowNorms(as));
    ps = dk.asDiagonal() * ps * dk.asDiagonal();
    as = ek.asDiagonal() * as * dk.asDiagonal();
    d = d.cwiseProduct(dk);
    e = e.cwiseProduct(ek);
  }
  VectorXd qs = d.cwiseProduct(qp.q);
  double c = 1.0;
  if (o.scaling_iterations > 0) {
    const double mean_col = n > 0 ? ColumnNorms(ps).mean() : 0.0;
    const double scale = std::max(mean_col, InfNorm(qs));
    if (scale > 1e-4) c = std::clamp(1.0 / scale, 1e-4, 1e4);
  }
  ps *= c;
  qs *= c;
  VectorXd l(m), u(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    l[i] = qp.l[i] <= -kBig ? -kInf : qp.l[i] * e[i];
    u[i] = qp.u[i] >= kBig ? kInf : qp.u[i] * e[i];
  }
  const SparseMatrix at = as.transpose();

  // Per-row step sizes.
  double rho = o.rho;
  VectorXd r(m);
  auto set_rho = [&] {
    for (Eigen::Index i = 0; i < m; ++i) {
      const bool free_row = l[i] == -kInf && u[i] == kInf;
      r[i] = free_row ? 1e-6 : std::abs(u[i] - l[i]) < 1e-12 ? o.eq_rho_scale * rho : rho;
    }
  };
  SparseMatrix identity(n, n);
  identity.setIdentity();
  auto factor = [&] {
    set_rho();
    SparseMatrix k = ps + o.sigma * identity + SparseMatrix(at * r.asDiagonal() * as);
    k.makeCompressed();
    solver.Factor(k);
  };
  const std::size_t factorizations0 = solver.factorizations();
  factor();

  VectorXd x = VectorXd::Zero(n);
  if (x0.size() == n) x = d.cwiseInverse().cwiseProduct(x0);
  VectorXd z = (as * x).cwiseMax(l).cwiseMin(u);
  VectorXd y = VectorXd::Zero(m);
  QpResult res;
  VectorXd y_prev = y;
  for (int it = 1; it <= o.max_iterations; ++it) {
    y_prev = y;
    const VectorXd rhs = o.sigma * x - qs + at * (r.cwiseProduct(z) - y);
    const VectorXd xt = solver.Solve(rhs);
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
            if (qp.u[i] >= kBig)
              unbounded_side = true;
            else
              support += qp.u[i] * dy[i];
          } else if (dy[i] < -eps) {
            if (qp.l[i] <= -kBig)
              unbounded_side = true;
            else
              support += qp.l[i] * dy[i];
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
      const double proposed = std::clamp(rho * std::sqrt(rp / std::max(rd, 1e-30)), 1e-6, 1e6);
      if (proposed > rho * o.adaptive_rho_tolerance || proposed < rho / o.adaptive_rho_tolerance) {
        // y is kept, z is kept: the ADMM state stays valid under a new ρ.
        rho = proposed;
        factor();
      }
    }
  }
  res.x = d.cwiseProduct(x);
  res.y = m > 0 ? VectorXd(e.cwiseProduct(y) / c) : VectorXd();
  res.objective = 0.5 * res.x.dot(qp.p * res.x) + qp.q.dot(res.x);
  res.factorizations = solver.factorizations() - factorizations0;
  return res;
}

}  // namespace dfsr::planning
