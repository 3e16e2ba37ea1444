// A small convex QP solver: ADMM in the form of OSQP (Stellato et al., "OSQP: an operator
// splitting solver for quadratic programs", 2020), written here because Debian 12 packages no
// QP solver (no OSQP, MOSEK, ECOS or Clarabel).
//
//   minimise 1/2 x'Px + q'x   subject to   l <= Ax <= u      (P symmetric PSD; l_i may be -inf,
//                                                             u_i +inf; l_i = u_i: an equality)
//
// Each iteration solves (P + σI + A'RA) x = rhs, with R the diagonal of per-row step sizes ρ_i
// (ρ for inequalities, eq_rho_scale·ρ for equalities). That matrix is symmetric positive
// definite for σ > 0, so it is factored by Cholesky (the `linear_solver` seam: CHOLMOD or
// Eigen's LDLT) once per value of ρ and reused by every iteration with that ρ. The problem is
// equilibrated first (modified Ruiz scaling of the KKT matrix, then a cost scale), and ρ adapts
// to the ratio of the primal and dual residuals (refactoring only when it changes by more than
// adaptive_rho_tolerance). Termination and infeasibility tests are OSQP's, on the unscaled
// residuals.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>

#include "dfsr/planning/linear_solver.hpp"

namespace dfsr::planning {

struct QpProblem {
  SparseMatrix p;  ///< n x n, symmetric (both triangles stored), PSD.
  Eigen::VectorXd q;
  SparseMatrix a;  ///< m x n.
  Eigen::VectorXd l, u;
};

struct QpOptions {
  /// Initial ADMM step size ρ; OSQP's default.
  double rho = 0.1;
  /// Proximal term σ: keeps the linear system SPD when P is only semidefinite.
  double sigma = 1e-6;
  /// Over-relaxation α in (0, 2): 1.6 speeds ADMM up on most problems (OSQP's default).
  double alpha = 1.6;
  /// Absolute and relative tolerances of the primal and dual residuals (problem units).
  double eps_abs = 1e-6;
  double eps_rel = 1e-6;
  /// Tolerance of the primal infeasibility certificate.
  double eps_primal_infeasible = 1e-7;
  int max_iterations = 20000;
  /// Check termination every k iterations (a check costs two sparse products).
  int check_every = 10;
  /// Adapt ρ every this many iterations (0: never).
  int adaptive_rho_interval = 50;
  /// Refactor only when the proposed ρ differs by more than this factor.
  double adaptive_rho_tolerance = 5.0;
  /// Step size of equality rows relative to ρ (OSQP: 1e3).
  double eq_rho_scale = 1e3;
  /// Ruiz equilibration passes (0: no scaling).
  int scaling_iterations = 10;
  /// With an acceptance test (QpWorkspace::Solve's `accept`): it is asked at every check whose
  /// residuals are within this (absolute and relative, looser than eps_abs/eps_rel).
  double accept_eps = 1e-3;
};

/// kAccepted: the caller's acceptance test took an iterate within accept_eps (not eps_abs).
enum class QpStatus { kSolved, kAccepted, kPrimalInfeasible, kMaxIterations };
const char* ToString(QpStatus s);

struct QpResult {
  QpStatus status = QpStatus::kMaxIterations;
  Eigen::VectorXd x, y;  ///< Primal and dual solution (unscaled).
  int iterations = 0;
  double primal_residual = 0.0;  ///< ||Ax - z||_inf.
  double dual_residual = 0.0;    ///< ||Px + q + A'y||_inf.
  double objective = 0.0;
  std::size_t factorizations = 0;
};

/// A QP set up once and solved many times (OSQP's workspace): the scaling and the KKT
/// factorisation are kept between solves, so a change of the bounds only (a retimed
/// trajectory, whose matrices stay the same) costs no new factorisation unless the rows that
/// are equalities change, and each solve can start from a previous primal and dual solution.
/// The solver is borrowed: it must outlive the workspace; if something else factors with it in
/// between, the next Solve factors again.
class QpWorkspace {
 public:
  /// Throws dfsr::Error on inconsistent sizes, non-finite data, l > u or bad options.
  QpWorkspace(const QpProblem& qp, LinearSolver& solver, const QpOptions& options = {});
  ~QpWorkspace();
  QpWorkspace(const QpWorkspace&) = delete;
  QpWorkspace& operator=(const QpWorkspace&) = delete;

  /// New bounds for the same rows. Throws dfsr::Error on a size mismatch, NaN or l > u.
  void UpdateBounds(const Eigen::VectorXd& l, const Eigen::VectorXd& u);
  /// ρ back to options.rho (the next Solve factors again if it had adapted): for a problem
  /// whose last solve ended infeasible, where the adapted ρ fits the divergence, not a solution.
  void ResetRho();
  /// An early stop on the caller's own criterion, given the unscaled primal iterate: ADMM's
  /// tolerance is a proxy when the caller checks the result exactly anyway (a certificate).
  using Accept = std::function<bool(const Eigen::VectorXd& x)>;
  /// Runs ADMM from x0 and y0 (unscaled primal and dual warm starts; empty: zero). With
  /// `accept`, a check whose residuals are within options.accept_eps and whose x it accepts
  /// ends the solve with kAccepted.
  QpResult Solve(const Eigen::VectorXd& x0 = {}, const Eigen::VectorXd& y0 = {},
                 const Accept& accept = {});
  /// Factorisations this workspace made (setup, ρ changes, equality pattern changes).
  std::size_t factorizations() const { return factorizations_; }

 private:
  struct Scaled;
  void SetBounds(const Eigen::VectorXd& l, const Eigen::VectorXd& u);
  void SetRho(double rho);
  void Factor();
  LinearSolver& solver_;
  QpOptions options_;
  std::unique_ptr<Scaled> s_;
  std::size_t factorizations_ = 0;
};

/// Solves the QP with `solver` for its linear systems, from x0 (warm start; empty: zero): a
/// QpWorkspace solved once. Throws dfsr::Error on inconsistent sizes, non-finite data or l > u.
QpResult SolveQp(const QpProblem& qp, LinearSolver& solver, const QpOptions& options = {},
                 const Eigen::VectorXd& x0 = {});

}  // namespace dfsr::planning
