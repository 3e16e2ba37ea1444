// Corridor trajectories on random corridors: the certificate's claims re-checked by dense
// sampling and at the extreme points of every row (an independent check), the limits, both
// linear solvers alike, the comparison with the door polyline, and bad input.
#include <gtest/gtest.h>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/planning/corridor_trajectory.hpp"
#include "dfsr/planning/nav_seams.hpp"
#include "support/expect_error.hpp"

namespace dfsr::planning {
namespace {

struct RandomCorridor {
  std::vector<Polytope> polys;
  std::vector<Vec3> waypoints;
};

// A random walk of waypoints; polytope i is the padded box of segment i cut by random planes
// that keep both of its waypoints at least 5 cm inside.
RandomCorridor MakeCorridor(Rng& rng, int pieces) {
  RandomCorridor c;
  c.waypoints.push_back(Vec3::Zero());
  for (int i = 0; i < pieces; ++i)
    c.waypoints.push_back(c.waypoints.back() +
                          Vec3(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-1, 1)));
  for (int i = 0; i < pieces; ++i) {
    const Vec3& a = c.waypoints[static_cast<std::size_t>(i)];
    const Vec3& b = c.waypoints[static_cast<std::size_t>(i) + 1];
    Aabb box;
    box.Extend(a);
    box.Extend(b);
    const Vec3 pad(rng.Uniform(0.1, 0.6), rng.Uniform(0.1, 0.6), rng.Uniform(0.1, 0.6));
    Polytope p = Polytope::FromAabb({box.lo - pad, box.hi + pad});
    for (int k = 0; k < 4; ++k) {
      const Vec3 n = Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)).normalized();
      p.AddRow(n, std::max(n.dot(a), n.dot(b)) + rng.Uniform(0.05, 0.4));
    }
    c.polys.push_back(p);
  }
  return c;
}

// The largest row violation and the largest speed and acceleration of a piece, from 400
// samples refined by ternary search around the worst sample of each row (the extreme points).
struct Sampled {
  double violation = -1e300, speed = 0.0, accel = 0.0;
};
Sampled Sample(const BezierPiece& piece, const Polytope& poly) {
  Sampled s;
  const int k = 400;
  for (const Halfspace& h : poly.rows()) {
    auto f = [&](double t) { return h.SignedDistance(piece.Evaluate(t)); };
    int worst = 0;
    for (int i = 0; i <= k; ++i)
      if (f(piece.duration * i / k) > f(piece.duration * worst / k)) worst = i;
    double lo = piece.duration * std::max(0, worst - 1) / k;
    double hi = piece.duration * std::min(k, worst + 1) / k;
    for (int it = 0; it < 60; ++it) {
      const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      (f(m1) < f(m2) ? lo : hi) = f(m1) < f(m2) ? m1 : m2;
    }
    s.violation = std::max({s.violation, f(lo), f(piece.duration * worst / k)});
  }
  for (int i = 0; i <= k; ++i) {
    const double t = piece.duration * i / k;
    s.speed = std::max(s.speed, piece.Evaluate(t, 1).norm());
    s.accel = std::max(s.accel, piece.Evaluate(t, 2).norm());
  }
  return s;
}

TEST(CorridorTrajectory, RandomCorridorsStayInsideAndWithinLimits) {
  RegisterNavigationVariants();
  Rng rng(21);
  for (const std::string& solver_name : LinearSolvers().names()) {
    const auto solver = LinearSolvers().Create(solver_name);
    int optimised = 0, faster = 0;
    for (int trial = 0; trial < 8; ++trial) {
      const RandomCorridor c = MakeCorridor(rng, 2 + static_cast<int>(rng.Below(5)));
      TrajectoryOptions o;
      o.max_velocity = trial % 2 == 0 ? 1.0 : 6.5;
      o.max_acceleration = trial % 2 == 0 ? 3.0 : 10.0;
      const TrajectoryResult r = PlanCorridorTrajectory(c.polys, c.waypoints, *solver, o);
      ASSERT_TRUE(r.certificate.ok) << r.certificate.why;
      optimised += r.source == TrajectorySource::kOptimised;
      const PiecewiseBezier& traj = r.trajectory;
      ASSERT_EQ(traj.pieces().size(), c.polys.size());
      EXPECT_LT((traj.Evaluate(0.0) - c.waypoints.front()).norm(), 1e-12);
      EXPECT_LT((traj.Evaluate(traj.duration()) - c.waypoints.back()).norm(), 1e-12);
      EXPECT_LT(traj.Evaluate(0.0, 1).norm(), 1e-5);
      EXPECT_LT(traj.Evaluate(traj.duration(), 1).norm(), 1e-5);
      for (std::size_t i = 0; i < c.polys.size(); ++i) {
        const Sampled s = Sample(traj.pieces()[i], c.polys[i]);
        EXPECT_LE(s.violation, 1e-9) << solver_name << " trial " << trial << " piece " << i;
        EXPECT_LE(s.speed, o.max_velocity * (1 + 1e-9));
        EXPECT_LE(s.accel, o.max_acceleration * (1 + 1e-9));
      }
      // Against the door polyline flown rest to rest: usually faster (not always: a retimed
      // QP can be slower), never shorter than the straight line.
      const PiecewiseBezier line = PolylineTrajectory(c.waypoints, o);
      faster += traj.duration() < line.duration();
      EXPECT_GE(traj.Length(), (c.waypoints.back() - c.waypoints.front()).norm() - 1e-9);
    }
    EXPECT_GE(optimised, 6) << solver_name << ": the QP should solve most random corridors";
    EXPECT_GE(faster, 6) << solver_name << ": the QP should beat the polyline on most corridors";
  }
}

TEST(CorridorTrajectory, BothSolversGiveTheSameTrajectory) {
  RegisterNavigationVariants();
  Rng rng(4);
  const RandomCorridor c = MakeCorridor(rng, 4);
  const auto a = LinearSolvers().Create("cholmod");
  const auto b = LinearSolvers().Create("eigen_ldlt");
  TrajectoryOptions o;
  const TrajectoryResult ra = PlanCorridorTrajectory(c.polys, c.waypoints, *a, o);
  const TrajectoryResult rb = PlanCorridorTrajectory(c.polys, c.waypoints, *b, o);
  ASSERT_EQ(ra.source, TrajectorySource::kOptimised);
  ASSERT_EQ(rb.source, TrajectorySource::kOptimised);
  ASSERT_NEAR(ra.trajectory.duration(), rb.trajectory.duration(), 1e-12);
  for (int i = 0; i <= 100; ++i) {
    const double t = ra.trajectory.duration() * i / 100;
    EXPECT_LT((ra.trajectory.Evaluate(t) - rb.trajectory.Evaluate(t)).norm(), 1e-3);
  }
}

TEST(CorridorTrajectory, TheCertificateCatchesAViolation) {
  Rng rng(6);
  const RandomCorridor c = MakeCorridor(rng, 3);
  TrajectoryOptions o;
  PiecewiseBezier line = PolylineTrajectory(c.waypoints, o);
  EXPECT_TRUE(CertifyTrajectory(line, c.polys, o).ok);
  std::vector<BezierPiece> pieces = line.pieces();
  pieces[1].control[2] += Vec3(5, 5, 5);  // Far outside polytope 1.
  const Certificate bad = CertifyTrajectory(PiecewiseBezier(pieces), c.polys, o);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.why.find("outside"), std::string::npos);
  o.max_velocity = 1e-3;  // The same polyline is now far too fast.
  EXPECT_FALSE(CertifyTrajectory(line, c.polys, o).ok);
}

TEST(CorridorTrajectory, BadInputIsAnError) {
  RegisterNavigationVariants();
  Rng rng(7);
  RandomCorridor c = MakeCorridor(rng, 2);
  const auto solver = LinearSolvers().Create("eigen_ldlt");
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [&] {
        PlanCorridorTrajectory(c.polys, std::span<const Vec3>(c.waypoints).first(2), *solver);
      },
      "waypoints"));
  std::vector<Vec3> w = c.waypoints;
  w[1] = Vec3(std::nan(""), 0, 0);
  EXPECT_TRUE(
      testing::ThrowsErrorWith([&] { PlanCorridorTrajectory(c.polys, w, *solver); }, "not finite"));
  w = c.waypoints;
  w[1] += Vec3(50, 0, 0);
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { PlanCorridorTrajectory(c.polys, w, *solver); },
                                       "must lie in polytope"));
  TrajectoryOptions o;
  o.order = 7;
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [&] { PlanCorridorTrajectory(c.polys, c.waypoints, *solver, o); }, "order"));
}

}  // namespace
}  // namespace dfsr::planning

namespace dfsr::planning {
namespace {

// The largest distance between two trajectories of the same duration, sampled.
double Distance(const PiecewiseBezier& a, const PiecewiseBezier& b) {
  double d = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double t = a.duration() * i / 200;
    d = std::max(d, (a.Evaluate(t) - b.Evaluate(t)).norm());
  }
  return d;
}

TEST(CorridorTrajectory, AWarmStartGivesTheColdStartsTrajectory) {
  // Warm-started from a perturbed copy of its own solution (its duals cold), ADMM converges to
  // the same QP optimum within its tolerance. (Fewer iterations are not promised per problem:
  // with cold duals the first checks can fail; the flights' figures are in MEASUREMENTS.md.)
  RegisterNavigationVariants();
  Rng rng(12);
  const auto solver = LinearSolvers().Create("cholmod");
  int compared = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const RandomCorridor c = MakeCorridor(rng, 2 + static_cast<int>(rng.Below(4)));
    // A claim about the QP's optimum: run to tolerance, not stopped at a certified iterate.
    TrajectoryOptions o;
    o.accept_certified_iterate = false;
    const TrajectoryResult cold = PlanCorridorTrajectory(c.polys, c.waypoints, *solver, o);
    if (cold.source != TrajectorySource::kOptimised) continue;
    TrajectoryWarmStart warm;
    warm.stretch = cold.stretch;
    for (const BezierPiece& p : cold.trajectory.pieces()) {
      warm.control.push_back(p.control);
      for (Vec3& q : warm.control.back())
        q += 1e-3 * Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    }
    const TrajectoryResult hot = PlanCorridorTrajectory(c.polys, c.waypoints, *solver, o, {}, warm);
    ASSERT_EQ(hot.source, TrajectorySource::kOptimised);
    ASSERT_TRUE(hot.certificate.ok) << hot.certificate.why;
    ASSERT_NEAR(hot.trajectory.duration(), cold.trajectory.duration(), 1e-9);
    EXPECT_LT(Distance(hot.trajectory, cold.trajectory), 2e-2) << "trial " << trial;
    ++compared;
  }
  EXPECT_GE(compared, 4);
}

TEST(CorridorTrajectory, TheNormalisedCostHasTheSameMinimiser) {
  RegisterNavigationVariants();
  Rng rng(8);
  const auto solver = LinearSolvers().Create("eigen_ldlt");
  const RandomCorridor c = MakeCorridor(rng, 3);
  TrajectoryOptions plain;
  plain.accept_certified_iterate = false;  // A claim about the minimiser: run to tolerance.
  plain.normalize_cost = false;
  plain.qp.max_iterations = 20000;
  TrajectoryOptions normalised = plain;
  normalised.normalize_cost = true;
  const TrajectoryResult a = PlanCorridorTrajectory(c.polys, c.waypoints, *solver, plain);
  const TrajectoryResult b = PlanCorridorTrajectory(c.polys, c.waypoints, *solver, normalised);
  ASSERT_EQ(a.source, TrajectorySource::kOptimised);
  ASSERT_EQ(b.source, TrajectorySource::kOptimised);
  if (a.stretch == b.stretch) EXPECT_LT(Distance(a.trajectory, b.trajectory), 2e-2);
}

TEST(CorridorTrajectory, ABadWarmStartIsRefused) {
  RegisterNavigationVariants();
  Rng rng(3);
  const RandomCorridor c = MakeCorridor(rng, 2);
  const auto solver = LinearSolvers().Create("cholmod");
  TrajectoryWarmStart warm;
  warm.stretch = 0.5;
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [&] { PlanCorridorTrajectory(c.polys, c.waypoints, *solver, {}, {}, warm); }, "stretch"));
  warm.stretch = 1.0;
  warm.control.resize(5);
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [&] { PlanCorridorTrajectory(c.polys, c.waypoints, *solver, {}, {}, warm); }, "pieces"));
  warm.control.assign(2, std::vector<Vec3>(3, Vec3::Zero()));
  EXPECT_TRUE(testing::ThrowsErrorWith(
      [&] { PlanCorridorTrajectory(c.polys, c.waypoints, *solver, {}, {}, warm); },
      "control points"));
}

}  // namespace
}  // namespace dfsr::planning

namespace dfsr::planning {
namespace {

// ∫ |jerk|² dt by the midpoint rule (1 000 samples per piece).
double JerkCost(const PiecewiseBezier& traj) {
  double sum = 0.0;
  for (const BezierPiece& p : traj.pieces()) {
    const int k = 1000;
    for (int i = 0; i < k; ++i)
      sum += p.Evaluate(p.duration * (i + 0.5) / k, 3).squaredNorm() * p.duration / k;
  }
  return sum;
}

TEST(CorridorTrajectory, StoppingAtACertifiedIterateIsAsCertifiedAndCheaper) {
  // TrajectoryOptions::accept_certified_iterate: the result passes the same certificate and
  // the independent sampled check, and the QPs take fewer ADMM iterations than run to their
  // tolerance (per corridor with as many attempts at most as many; in sum fewer).
  RegisterNavigationVariants();
  Rng rng(27);
  const auto solver = LinearSolvers().Create("cholmod");
  int iterations_on = 0, iterations_off = 0, accepted = 0;
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    const RandomCorridor c = MakeCorridor(rng, 2 + static_cast<int>(rng.Below(5)));
    TrajectoryOptions on;
    on.max_velocity = trial % 2 == 0 ? 1.0 : 6.5;
    on.max_acceleration = trial % 2 == 0 ? 3.0 : 10.0;
    TrajectoryOptions off = on;
    off.accept_certified_iterate = false;
    const TrajectoryResult a = PlanCorridorTrajectory(c.polys, c.waypoints, *solver, on);
    const TrajectoryResult b = PlanCorridorTrajectory(c.polys, c.waypoints, *solver, off);
    ASSERT_TRUE(a.certificate.ok) << a.certificate.why;
    ASSERT_TRUE(b.certificate.ok) << b.certificate.why;
    // The certificate is recomputed here from the returned trajectory, not taken on trust.
    ASSERT_TRUE(CertifyTrajectory(a.trajectory, c.polys, on).ok);
    for (std::size_t i = 0; i < c.polys.size(); ++i) {
      const Sampled s = Sample(a.trajectory.pieces()[i], c.polys[i]);
      EXPECT_LE(s.violation, 1e-9) << "trial " << trial << " piece " << i;
      EXPECT_LE(s.speed, on.max_velocity * (1 + 1e-9));
      EXPECT_LE(s.accel, on.max_acceleration * (1 + 1e-9));
    }
    if (a.attempts == b.attempts) EXPECT_LE(a.qp_iterations, b.qp_iterations) << "trial " << trial;
    accepted += a.source == TrajectorySource::kOptimised;
    // What it gives up: optimality. The run to tolerance is the optimum (within its residual),
    // so the stopped iterate costs no less; on these corridors it costs at most 1.5 times as
    // much (1.42 here; docs/MEASUREMENTS.md, 2026-12-23).
    if (a.stretch == b.stretch) {
      const double ratio = JerkCost(a.trajectory) / JerkCost(b.trajectory);
      EXPECT_GE(ratio, 0.99) << "trial " << trial;
      worst_ratio = std::max(worst_ratio, ratio);
    }
    iterations_on += a.qp_iterations;
    iterations_off += b.qp_iterations;
  }
  EXPECT_GE(accepted, 6);
  EXPECT_LT(iterations_on, iterations_off);
  EXPECT_LT(worst_ratio, 1.5);
  RecordProperty("worst_jerk_cost_ratio", std::to_string(worst_ratio));
}

// TrajectoryOptions::shorten_doomed_first_piece, at 6.5 m/s: a replan from 6.5 m/s along +x
// in a first polytope that ends 1.6 m ahead (the corridor goes on straight). The initial first
// piece (1.3 m at cruise plus the v/a ramp, 1.29 s) puts the start's fixed control point c_1 =
// c_0 + v_0 T/5 outside it, and every retime moves it farther: without the switch all five
// attempts fail (no trajectory, no fallback from a moving start); with it the first piece is
// shortened until the start fits, and the trajectory is certified (checked here again, and by
// sampling). At rest the switch changes nothing: the same trajectory bit for bit.
TEST(CorridorTrajectory, AFastStartThatDoomsTheFirstPieceIsShortened) {
  RegisterNavigationVariants();
  const auto solver = LinearSolvers().Create("cholmod");
  const std::vector<Polytope> polys = {Polytope::FromAabb({Vec3(-1, -1, -1), Vec3(1.6, 1, 1)}),
                                       Polytope::FromAabb({Vec3(1, -1, -1), Vec3(7, 1, 1)})};
  const std::vector<Vec3> w = {Vec3::Zero(), Vec3(1.3, 0, 0), Vec3(5, 0, 0)};
  TrajectoryOptions on;
  on.max_velocity = 6.5;
  on.max_acceleration = 6.5;
  on.shorten_doomed_first_piece = true;
  TrajectoryOptions off = on;
  off.shorten_doomed_first_piece = false;
  StartState fast;
  fast.velocity = Vec3(4, 0, 0);
  const TrajectoryResult before = PlanCorridorTrajectory(polys, w, *solver, off, fast);
  EXPECT_FALSE(before.certificate.ok);
  EXPECT_EQ(before.attempts, off.max_retimes + 1);
  const TrajectoryResult after = PlanCorridorTrajectory(polys, w, *solver, on, fast);
  ASSERT_TRUE(after.certificate.ok) << after.certificate.why;
  EXPECT_EQ(after.source, TrajectorySource::kOptimised);
  ASSERT_TRUE(CertifyTrajectory(after.trajectory, polys, on).ok);
  EXPECT_LT(after.trajectory.pieces()[0].duration, 0.5);
  EXPECT_NEAR((after.trajectory.Evaluate(0.0, 1) - fast.velocity).norm(), 0.0, 1e-9);
  for (std::size_t i = 0; i < polys.size(); ++i) {
    const Sampled s = Sample(after.trajectory.pieces()[i], polys[i]);
    EXPECT_LE(s.violation, 1e-9) << "piece " << i;
    EXPECT_LE(s.speed, on.max_velocity * (1 + 1e-9));
    EXPECT_LE(s.accel, on.max_acceleration * (1 + 1e-9));
  }
  const TrajectoryResult rest_on = PlanCorridorTrajectory(polys, w, *solver, on);
  const TrajectoryResult rest_off = PlanCorridorTrajectory(polys, w, *solver, off);
  ASSERT_TRUE(rest_on.certificate.ok);
  EXPECT_EQ(rest_on.attempts, rest_off.attempts);
  for (std::size_t i = 0; i < polys.size(); ++i)
    EXPECT_EQ(rest_on.trajectory.pieces()[i].control, rest_off.trajectory.pieces()[i].control);
}

}  // namespace
}  // namespace dfsr::planning
