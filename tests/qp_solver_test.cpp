// The ADMM QP solver on both linear solvers: against a brute-force active-set reference on
// small random QPs, equality-constrained QPs against their KKT system, infeasibility, and the
// linear solvers against a dense Cholesky.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/planning/nav_seams.hpp"
#include "dfsr/planning/qp_solver.hpp"
#include "support/expect_error.hpp"

namespace dfsr::planning {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd RandomSpd(Rng& rng, int n, double ridge) {
  MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = rng.Uniform(-1, 1);
  return m * m.transpose() + ridge * MatrixXd::Identity(n, n);
}

SparseMatrix Sparse(const MatrixXd& m) { return m.sparseView(); }

// min 1/2 x'Px + q'x s.t. Gx <= h (dense, small), by trying every active set: the KKT point of
// each subset that is primal feasible with non-negative multipliers is the optimum (P > 0).
VectorXd BruteForceQp(const MatrixXd& p, const VectorXd& q, const MatrixXd& g, const VectorXd& h) {
  const int n = static_cast<int>(p.rows()), m = static_cast<int>(g.rows());
  double best = std::numeric_limits<double>::infinity();
  VectorXd best_x;
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> act;
    for (int i = 0; i < m; ++i)
      if (mask & (1 << i)) act.push_back(i);
    const int k = static_cast<int>(act.size());
    if (k > n) continue;
    MatrixXd kkt = MatrixXd::Zero(n + k, n + k);
    VectorXd rhs(n + k);
    kkt.topLeftCorner(n, n) = p;
    rhs.head(n) = -q;
    for (int a = 0; a < k; ++a) {
      kkt.block(0, n + a, n, 1) = g.row(act[a]).transpose();
      kkt.block(n + a, 0, 1, n) = g.row(act[a]);
      rhs[n + a] = h[act[a]];
    }
    Eigen::FullPivLU<MatrixXd> lu(kkt);
    if (lu.rank() < n + k) continue;
    const VectorXd sol = lu.solve(rhs);
    const VectorXd x = sol.head(n);
    if (((g * x - h).array() > 1e-9).any() || (sol.tail(k).array() < -1e-9).any()) continue;
    const double f = 0.5 * x.dot(p * x) + q.dot(x);
    if (f < best) {
      best = f;
      best_x = x;
    }
  }
  return best_x;
}

TEST(LinearSolver, EveryVariantSolvesSpdSystems) {
  RegisterNavigationVariants();
  Rng rng(11);
  for (const std::string& name : LinearSolvers().names()) {
    const auto solver = LinearSolvers().Create(name);
    for (int trial = 0; trial < 5; ++trial) {
      const int n = 3 + static_cast<int>(rng.Below(40));
      const MatrixXd k = RandomSpd(rng, n, 0.1);
      VectorXd b(n);
      for (int i = 0; i < n; ++i) b[i] = rng.Uniform(-1, 1);
      solver->Factor(Sparse(k));
      const VectorXd ref = k.llt().solve(b);
      EXPECT_LT((solver->Solve(b) - ref).norm(), 1e-8 * (1 + ref.norm())) << name;
    }
    EXPECT_TRUE(testing::ThrowsErrorWith([&] { solver->Solve(VectorXd::Ones(2)); }, "size"));
    MatrixXd indefinite = MatrixXd::Identity(3, 3);
    indefinite(1, 1) = -1;
    EXPECT_TRUE(testing::ThrowsErrorWith([&] { solver->Factor(Sparse(indefinite)); }, "SPD"))
        << name;
  }
}

TEST(QpSolver, BothSolversMatchTheBruteForceReference) {
  RegisterNavigationVariants();
  Rng rng(5);
  for (int trial = 0; trial < 25; ++trial) {
    const int n = 2 + static_cast<int>(rng.Below(4));
    const int m = 2 + static_cast<int>(rng.Below(6));
    const MatrixXd p = RandomSpd(rng, n, 0.2);
    VectorXd q(n), h(m);
    MatrixXd g(m, n);
    for (int i = 0; i < n; ++i) q[i] = rng.Uniform(-3, 3);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) g(i, j) = rng.Uniform(-1, 1);
      h[i] = rng.Uniform(0.1, 1.0);  // x = 0 is feasible.
    }
    const VectorXd ref = BruteForceQp(p, q, g, h);
    ASSERT_EQ(ref.size(), n);
    QpProblem qp{Sparse(p), q, Sparse(g),
                 VectorXd::Constant(m, -std::numeric_limits<double>::infinity()), h};
    VectorXd first;
    for (const std::string& name : LinearSolvers().names()) {
      const auto solver = LinearSolvers().Create(name);
      QpOptions o;
      o.eps_abs = o.eps_rel = 1e-9;
      const QpResult r = SolveQp(qp, *solver, o);
      ASSERT_EQ(r.status, QpStatus::kSolved) << name << " trial " << trial;
      EXPECT_LT((r.x - ref).lpNorm<Eigen::Infinity>(), 1e-5) << name << " trial " << trial;
      if (first.size() == 0)
        first = r.x;
      else
        EXPECT_LT((r.x - first).lpNorm<Eigen::Infinity>(), 1e-6) << "solvers disagree";
    }
  }
}

TEST(QpSolver, EqualityConstrainedQpMatchesItsKktSystem) {
  RegisterNavigationVariants();
  Rng rng(8);
  const int n = 12, m = 4;
  MatrixXd p = RandomSpd(rng, n, 0.0);  // Only PSD in the null space directions: well posed.
  p += 1e-3 * MatrixXd::Identity(n, n);
  MatrixXd a(m, n);
  VectorXd q(n), b(m);
  for (int i = 0; i < n; ++i) q[i] = rng.Uniform(-1, 1);
  for (int i = 0; i < m; ++i) {
    b[i] = rng.Uniform(-1, 1);
    for (int j = 0; j < n; ++j) a(i, j) = rng.Uniform(-1, 1);
  }
  MatrixXd kkt = MatrixXd::Zero(n + m, n + m);
  kkt << p, a.transpose(), a, MatrixXd::Zero(m, m);
  VectorXd rhs(n + m);
  rhs << -q, b;
  const VectorXd ref = kkt.fullPivLu().solve(rhs).head(n);
  const auto solver = LinearSolvers().Create("cholmod(mode=supernodal)");
  QpOptions o;
  o.eps_abs = o.eps_rel = 1e-10;
  const QpResult r = SolveQp({Sparse(p), q, Sparse(a), b, b}, *solver, o);
  ASSERT_EQ(r.status, QpStatus::kSolved);
  EXPECT_LT((r.x - ref).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(QpSolver, InfeasibleProblemsAreReportedAndBadDataIsAnError) {
  RegisterNavigationVariants();
  const auto solver = LinearSolvers().Create("eigen_ldlt");
  // x <= -1 and x >= 1.
  MatrixXd a(2, 1);
  a << 1, 1;
  VectorXd l(2), u(2);
  l << -1e30, 1;
  u << -1, 1e30;
  const QpProblem qp{Sparse(MatrixXd::Identity(1, 1)), VectorXd::Zero(1), Sparse(a), l, u};
  EXPECT_EQ(SolveQp(qp, *solver).status, QpStatus::kPrimalInfeasible);
  QpProblem bad = qp;
  bad.q[0] = std::nan("");
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { SolveQp(bad, *solver); }, "not finite"));
  bad = qp;
  bad.l[0] = 5;
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { SolveQp(bad, *solver); }, "l > u"));
  bad = qp;
  bad.u.resize(1);
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { SolveQp(bad, *solver); }, "sizes"));
}

TEST(QpSolver, AWorkspaceWithNewBoundsSolvesLikeAFreshSolveWithoutRefactoring) {
  // OSQP's bounds update: the same matrices, new bounds; the kept factorisation and a warm
  // start from the previous solution give the fresh solve's optimum.
  RegisterNavigationVariants();
  Rng rng(31);
  const int n = 6, m = 8;
  const MatrixXd p = RandomSpd(rng, n, 0.5);
  VectorXd q(n);
  MatrixXd g(m, n);
  VectorXd h(m), h2(m);
  for (int i = 0; i < n; ++i) q[i] = rng.Uniform(-3, 3);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) g(i, j) = rng.Uniform(-1, 1);
    h[i] = rng.Uniform(0.1, 1.0);
    h2[i] = h[i] * rng.Uniform(0.3, 1.0);  // Tighter, x = 0 still feasible.
  }
  const VectorXd lo = VectorXd::Constant(m, -std::numeric_limits<double>::infinity());
  QpOptions o;
  o.eps_abs = o.eps_rel = 1e-9;
  o.adaptive_rho_interval = 0;  // ρ fixed: the factorisation must survive the update.
  const auto solver = LinearSolvers().Create("eigen_ldlt");
  QpWorkspace ws({Sparse(p), q, Sparse(g), lo, h}, *solver, o);
  const QpResult first = ws.Solve();
  ASSERT_EQ(first.status, QpStatus::kSolved);
  EXPECT_LT((first.x - BruteForceQp(p, q, g, h)).lpNorm<Eigen::Infinity>(), 1e-5);
  const std::size_t factored = ws.factorizations();
  ws.UpdateBounds(lo, h2);
  const QpResult second = ws.Solve(first.x, first.y);
  ASSERT_EQ(second.status, QpStatus::kSolved);
  EXPECT_EQ(ws.factorizations(), factored) << "only the bounds changed";
  EXPECT_LT((second.x - BruteForceQp(p, q, g, h2)).lpNorm<Eigen::Infinity>(), 1e-5);
  const QpResult fresh = SolveQp({Sparse(p), q, Sparse(g), lo, h2}, *solver, o);
  EXPECT_LT((second.x - fresh.x).lpNorm<Eigen::Infinity>(), 1e-6);
  // Re-solving the solved problem from its own solution converges at the first check.
  const QpResult again = ws.Solve(second.x, second.y);
  EXPECT_LE(again.iterations, o.check_every);
  // Bad bounds are an error.
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { ws.UpdateBounds(lo, VectorXd::Zero(2)); }, "size"));
  VectorXd crossed = lo;
  crossed[0] = 5.0;
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { ws.UpdateBounds(crossed, h); }, "l > u"));
}

}  // namespace
}  // namespace dfsr::planning

namespace dfsr::planning {
namespace {

TEST(QpSolver, AnAcceptanceTestStopsEarlyOnlyWithinItsTolerance) {
  // Solve's `accept`: asked only at checks whose residuals are within accept_eps; the iterate
  // it accepts is returned (kAccepted); one that never accepts leaves the solve unchanged.
  RegisterNavigationVariants();
  Rng rng(44);
  const int n = 6, m = 8;
  const MatrixXd p = RandomSpd(rng, n, 0.5);
  VectorXd q(n), h(m);
  MatrixXd g(m, n);
  for (int i = 0; i < n; ++i) q[i] = rng.Uniform(-3, 3);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) g(i, j) = rng.Uniform(-1, 1);
    h[i] = rng.Uniform(0.1, 1.0);
  }
  const VectorXd lo = VectorXd::Constant(m, -std::numeric_limits<double>::infinity());
  const QpProblem qp{Sparse(p), q, Sparse(g), lo, h};
  QpOptions o;
  o.eps_abs = o.eps_rel = 1e-9;
  o.accept_eps = 1e-2;
  const auto solver = LinearSolvers().Create("eigen_ldlt");
  const QpResult full = SolveQp(qp, *solver, o);
  ASSERT_EQ(full.status, QpStatus::kSolved);

  int asked = 0;
  VectorXd seen;
  QpWorkspace ws(qp, *solver, o);
  const QpResult early = ws.Solve({}, {}, [&](const VectorXd& x) {
    ++asked;
    seen = x;
    // Within accept_eps (relative part bounded by the data's norms): the primal residual of
    // the iterate's constraints is small.
    EXPECT_LE(((g * x) - h).maxCoeff(), 0.1);
    return true;
  });
  ASSERT_EQ(early.status, QpStatus::kAccepted);
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(early.x, seen);
  EXPECT_LT(early.iterations, full.iterations);
  EXPECT_LT((early.x - full.x).lpNorm<Eigen::Infinity>(), 0.5);

  QpWorkspace never(qp, *solver, o);
  const QpResult same = never.Solve({}, {}, [](const VectorXd&) { return false; });
  ASSERT_EQ(same.status, QpStatus::kSolved);
  EXPECT_EQ(same.iterations, full.iterations);
  EXPECT_EQ(same.x, full.x);

  o.accept_eps = 0.0;
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { SolveQp(qp, *solver, o); }, "accept_eps"));
}

}  // namespace
}  // namespace dfsr::planning
