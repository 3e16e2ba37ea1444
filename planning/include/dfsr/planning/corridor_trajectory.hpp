// A smooth trajectory through a corridor of convex polytopes: one Bézier piece per polytope,
// minimum jerk (or snap), rest to rest, with velocity and acceleration limits, solved as one
// QP (qp_solver.hpp) and certified exactly.
//
// Constraints are exact, not sampled: every control point of piece i must satisfy the rows of
// polytope i (shrunk by `margin`, so the QP's residual cannot leave it), and every control
// point of the velocity and acceleration curves must lie in a polytope inscribed in the ball
// of the limit (26 directions: faces, edges and corners of the cube). By the convex-hull
// property of Bézier curves the whole piece then lies in its polytope and its speed and
// acceleration norms stay within their limits, at every instant. The certificate re-checks
// exactly that on the solution (true rows, no margin): control points inside the rows within
// Tolerance::kContain, derivative control points' norms within the limits (with
// accept_certified_iterate, on ADMM's iterates as it goes: the first that passes is the
// result). If the QP fails or the certificate does, the pieces' durations are stretched and the
// QP solved again; after `max_retimes` the door polyline flown rest to rest is returned
// (certified the same way).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "dfsr/geometry/polytope.hpp"
#include "dfsr/planning/bezier.hpp"
#include "dfsr/planning/linear_solver.hpp"
#include "dfsr/planning/qp_solver.hpp"

namespace dfsr::planning {

struct TrajectoryOptions {
  double max_velocity = 1.0;      ///< m/s: the paper's slow experiment (6.5 m/s the fast one).
  double max_acceleration = 3.0;  ///< m/s²: ours; a small quadrotor's comfortable limit.
  /// The derivative whose squared integral is minimised: 3 = jerk, 4 = snap. Pieces join with
  /// continuous derivatives up to order - 1.
  int order = 3;
  /// Bézier degree; 0 = 2·order - 1 (the smallest that solves the rest-to-rest problem). A
  /// higher degree gives the control polygon more freedom inside a polytope.
  int degree = 0;
  /// The QP keeps control points this far inside each row (m); certification uses the true
  /// rows. Capped per piece at half the depth of its two waypoints.
  double margin = 0.01;
  /// Initial durations: segment length / (cruise · max_velocity), plus max_velocity /
  /// max_acceleration on the first and last piece to speed up and slow down.
  double cruise = 0.7;
  double min_duration = 0.05;  ///< s: no piece is shorter (a zero-length segment).
  int max_retimes = 4;         ///< Retries with stretched durations before the fallback.
  /// Shorten a doomed first piece (ours; off by default, `dfsr navigate --shorten-first-piece`):
  /// from a moving start the start state fixes the first piece's first `order` control points,
  /// which leave polytope 0 as its duration grows; an attempt at a duration that puts one
  /// outside (beyond Tolerance::kContain) cannot be certified, and stretching makes it worse,
  /// so its first piece is shortened by the retime factor until they lie in the QP's rows, and
  /// shortened again after each failed attempt. Attempts whose start does not doom them are
  /// unchanged. Off keeps every earlier flight; on, replans fail less at 6.5 m/s and at 1 m/s
  /// too (docs/MEASUREMENTS.md, 2026-12-24).
  bool shorten_doomed_first_piece = false;
  double retime_factor = 1.5;  ///< Every duration is multiplied by this per retry.
  /// Divide the cost by its largest Hessian entry (ours): the same minimiser, but ADMM's
  /// equilibration then sees a cost and constraints of one scale. The jerk cost carries
  /// (n!/(n-3)!)² T^-5 ~ 1e3..1e5 against constraint rows of O(1); without this, QPs on the
  /// real map took 4 000 to 20 000 iterations, with it 40 to 3 000 (docs/MEASUREMENTS.md).
  bool normalize_cost = true;
  /// Stop ADMM at the first iterate whose trajectory passes the certificate (ours): checked at
  /// every convergence check once the residuals are within qp.accept_eps (1e-3). ADMM reaches
  /// such residuals in tens to hundreds of iterations and then crawls to 1e-4 (real map: 2 000
  /// to 12 000 iterations; most attempts that hit the cap were feasible, not infeasible), while
  /// the certificate, not the QP tolerance, is what decides acceptance: the result is exactly
  /// as certified as before, only less converged towards the jerk optimum
  /// (docs/MEASUREMENTS.md, 2026-12-23).
  bool accept_certified_iterate = true;
  /// The QP's options; its tolerances are looser than SolveQp's defaults because the result is
  /// certified exactly afterwards (and the margin absorbs the residual): 1e-4.
  QpOptions qp = LooseQp();
  static QpOptions LooseQp() {
    QpOptions o;
    o.eps_abs = o.eps_rel = 1e-4;
    // With the cost normalised a solvable corridor QP converges in tens to a few thousand
    // iterations; past this an attempt is retimed (ADMM proves infeasibility slowly).
    o.max_iterations = 4000;
    return o;
  }
};

struct Certificate {
  bool ok = false;
  double max_violation = 0.0;  ///< Largest row violation of a control point (m); <= 0 inside.
  double speed_bound = 0.0;    ///< Largest velocity control-point norm (m/s).
  double accel_bound = 0.0;    ///< Largest acceleration control-point norm (m/s²).
  /// Largest jump of a derivative of order 1..order-1 at a junction (units of that derivative);
  /// positions join exactly. The certificate accepts 1e-2 (the QP residual; physically nothing).
  double continuity_defect = 0.0;
  std::string why;  ///< Empty if ok.
};

/// Checks a trajectory against its corridor (piece i in polytope i) and limits as the header
/// describes.
Certificate CertifyTrajectory(const PiecewiseBezier& trajectory, std::span<const Polytope> corridor,
                              const TrajectoryOptions& options);

enum class TrajectorySource { kOptimised, kPolyline };
const char* ToString(TrajectorySource s);

struct TrajectoryResult {
  PiecewiseBezier trajectory;
  TrajectorySource source = TrajectorySource::kOptimised;
  Certificate certificate;
  int attempts = 0;       ///< QP solves.
  int qp_iterations = 0;  ///< Sum over the attempts.
  std::size_t factorizations = 0;
  /// The factor the accepted optimised trajectory's durations carry over the initial ones
  /// (warm start's stretch · retime_factor^retries); 0 for the polyline.
  double stretch = 0.0;
  std::string note;  ///< Why the fallback was taken (empty for kOptimised).
};

/// The state the trajectory starts in at waypoints.front() (a replan starts from the reference
/// it was tracking); it ends at rest. Both must be finite; a state outside the limits' inscribed
/// polytopes makes the QP infeasible.
struct StartState {
  Vec3 velocity = Vec3::Zero();      ///< m/s.
  Vec3 acceleration = Vec3::Zero();  ///< m/s².
  bool at_rest() const { return velocity.isZero(0.0) && acceleration.isZero(0.0); }
};

/// What a replan carries over from the plan before it (ours, not the paper's: it keeps 10 Hz
/// replanning affordable). Neither changes what is accepted: the result is certified the same.
struct TrajectoryWarmStart {
  /// The durations are multiplied by this before the first attempt (>= 1): the stretch the
  /// previous plan needed, so that a replan does not repeat the infeasible attempts before it
  /// (ADMM proves infeasibility slowly: thousands of iterations).
  double stretch = 1.0;
  /// Control points to start ADMM from, per piece (degree + 1 points, or none for the
  /// rest-to-rest default); empty: the default for every piece.
  std::vector<std::vector<Vec3>> control;
};

/// The trajectory from waypoints.front() (in state `start`) to waypoints.back() (at rest)
/// through the corridor: waypoints has corridor.size() + 1 points and waypoints i, i+1 lie in
/// polytope i (a Corridor's leaves and waypoints). Throws dfsr::Error on inconsistent sizes,
/// non-finite points, bad options, or a waypoint outside its polytopes. From a moving start the
/// polyline fallback is not available (it starts at rest): a failed QP is then reported with
/// an empty trajectory and certificate.ok false. Retimes reuse one QpWorkspace: only the
/// bounds change, so the KKT factorisation is kept and each attempt is warm-started from the
/// last. Throws dfsr::Error for a warm start of the wrong shape or a stretch below 1.
TrajectoryResult PlanCorridorTrajectory(std::span<const Polytope> corridor,
                                        std::span<const Vec3> waypoints, LinearSolver& solver,
                                        const TrajectoryOptions& options = {},
                                        const StartState& start = {},
                                        const TrajectoryWarmStart& warm = {});

/// The door polyline flown rest to rest, one piece per segment with every derivative up to
/// order - 1 zero at the waypoints, each piece as short as its control points allow within
/// the limits.
PiecewiseBezier PolylineTrajectory(std::span<const Vec3> waypoints,
                                   const TrajectoryOptions& options);

}  // namespace dfsr::planning
