#include "dfsr/planning/corridor_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "dfsr/roadmap/piece.hpp"

namespace dfsr::planning {
namespace {

using Eigen::VectorXd;
using Triplet = Eigen::Triplet<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();

int DegreeOf(const TrajectoryOptions& o) { return o.degree > 0 ? o.degree : 2 * o.order - 1; }

void CheckOptions(const TrajectoryOptions& o) {
  if (!(o.max_velocity > 0) || !std::isfinite(o.max_velocity) || !(o.max_acceleration > 0) ||
      !std::isfinite(o.max_acceleration))
    throw Error("trajectory: max_velocity and max_acceleration must be positive and finite");
  if (o.order < 2 || o.order > 4)
    throw Error("trajectory: order must be 2 (acceleration), 3 (jerk) or 4 (snap)");
  if (o.degree != 0 && (o.degree < 2 * o.order - 1 || o.degree > 12))
    throw Error("trajectory: degree must be 0 or in [2·order - 1, 12]");
  if (!(o.margin >= 0) || !(o.cruise > 0 && o.cruise <= 1) || !(o.min_duration > 0) ||
      o.max_retimes < 0 || !(o.retime_factor > 1))
    throw Error(
        "trajectory: need margin >= 0, cruise in (0, 1], min_duration > 0, "
        "max_retimes >= 0, retime_factor > 1");
}

// The 26 directions of the cube's faces, edges and corners, and the radius R of the polytope
// {v : d·v <= 1 for every d}: a vector that satisfies d·v <= limit / R for all d has |v| <= limit.
struct Directions {
  std::vector<Vec3> d;
  double vertex_radius = 0.0;
};
const Directions& LimitDirections() {
  static const Directions dirs = [] {
    Directions out;
    Polytope p;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          if (x == 0 && y == 0 && z == 0) continue;
          const Vec3 n = Vec3(x, y, z).normalized();
          out.d.push_back(n);
          p.AddRow(n, 1.0);
        }
    const Piece piece = Piece::FromPolytope(p);
    for (const Vec3& v : piece.geometry.vertices)
      out.vertex_radius = std::max(out.vertex_radius, v.norm());
    // Rounding of the vertex enumeration: a hair of slack so the bound stays a bound.
    out.vertex_radius *= 1.0 + 1e-9;
    return out;
  }();
  return dirs;
}

double Binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// ∫_0^1 B_i^m B_j^m du.
double BernsteinGram(int m, int i, int j) {
  return Binomial(m, i) * Binomial(m, j) / (Binomial(2 * m, i + j) * (2 * m + 1));
}

// The control points that fly segment a-b rest to rest on a degree-n piece with derivatives up
// to r-1 zero at both ends: r copies of a, r copies of b, a straight ramp in between.
std::vector<Vec3> RestToRest(const Vec3& a, const Vec3& b, int n, int r) {
  std::vector<Vec3> c(static_cast<std::size_t>(n + 1));
  const int ramp = n - 2 * r + 2;  // Steps from the last a (index r-1) to the first b (n-r+1).
  for (int k = 0; k <= n; ++k) {
    const double s = std::clamp(static_cast<double>(k - r + 1) / ramp, 0.0, 1.0);
    // The ends exactly (a + (b - a) need not be b): pieces join where their waypoints are.
    c[static_cast<std::size_t>(k)] = s == 0.0 ? a : s == 1.0 ? b : Vec3(a + s * (b - a));
  }
  return c;
}

// Row depth of a point: how far inside every row (m), negative outside.
double Depth(const Polytope& p, const Vec3& x) { return -p.MaxViolation(x); }

struct QpBuild {
  QpProblem qp;
  VectorXd warm;
};

// The j-th forward difference of the first control points that gives derivative j at the start:
// Δ^j c_0 = value · T^j (n-j)!/n!, for j = 1 (velocity), 2 (acceleration); higher ones zero.
Vec3 StartDifference(const StartState& st, int j, int n, double t) {
  if (j == 1) return st.velocity * t / n;
  if (j == 2) return st.acceleration * t * t / (n * (n - 1));
  return Vec3::Zero();
}

// The first r control points of the first piece for duration t, fixed by the start state: c_0
// the start, c_j from Δ^j c_0 = StartDifference (Δ^j c_0 = Σ_q (-1)^(j-q) C(j,q) c_q, solved
// for c_j).
std::vector<Vec3> StartControl(const Vec3& start, const StartState& st, int n, int r, double t) {
  std::vector<Vec3> c(static_cast<std::size_t>(r));
  c[0] = start;
  for (int j = 1; j < r; ++j) {
    Vec3 rest = StartDifference(st, j, n, t);
    for (int q = 0; q < j; ++q)
      rest -= ((j - q) % 2 == 0 ? 1.0 : -1.0) * Binomial(j, q) * c[static_cast<std::size_t>(q)];
    c[static_cast<std::size_t>(j)] = rest;
  }
  return c;
}

// A shorter first piece for an attempt whose start dooms it (ours; found flying at 6.5 m/s,
// docs/MEASUREMENTS.md 2026-12-24): the start state fixes the first piece's first r control
// points, which move away from the start as the duration t0 grows (c_1 = c_0 + v_0 t0 / n). If
// one lies outside polytope 0 by more than the certificate's tolerance, no solution at t0 can
// be certified, and a retime, which only stretches, moves it farther out (a replan from 3.9 m/s
// failed all five attempts so). Returns t0 divided by the retime factor until those points lie
// inside the QP's rows of polytope 0 (shrunk by `margin`), not below min_duration; 0 when the
// start does not doom the attempt (t0 stands, the attempt as before) or no such duration exists.
double ShortenedFirstPiece(const Polytope& first, const Vec3& start, const StartState& st, int n,
                           double t0, double margin, const TrajectoryOptions& o) {
  if (!o.shorten_doomed_first_piece || st.at_rest()) return 0.0;
  auto worst = [&](double t) {
    double v = -kInf;
    for (const Vec3& c : StartControl(start, st, n, o.order, t))
      v = std::max(v, first.MaxViolation(c));
    return v;
  };
  if (worst(t0) <= Tolerance::kContain) return 0.0;
  for (double t = t0; t > o.min_duration;) {
    t = std::max(t / o.retime_factor, o.min_duration);
    if (worst(t) <= -margin) return t;
  }
  return 0.0;
}

// The QP for durations stretch · t. Its matrices do not depend on the stretch (the cost is
// built from t: a uniform stretch scales it by a constant, which moves no minimiser; the rows
// hold duration ratios only), its bounds do: a retime is a bounds update (QpWorkspace).
QpBuild BuildQp(std::span<const Polytope> corridor, std::span<const Vec3> w,
                const std::vector<double>& t_base, double stretch, const TrajectoryOptions& o,
                const StartState& st) {
  const std::vector<double>& t = t_base;
  auto ts = [&](std::size_t i) { return stretch * t_base[i]; };
  const int n = DegreeOf(o), r = o.order;
  const auto pieces = static_cast<int>(corridor.size());
  const int per = (n + 1) * 3;
  const int nv = pieces * per;
  auto var = [&](int i, int k, int a) { return i * per + k * 3 + a; };

  // Cost: Σ_i ∫ |p^(r)|² dt = Σ_i T_i^(1-2r) (n!/(n-r)!)² (Δ^r c)' G (Δ^r c), per axis.
  const int m = n - r;
  double falling = 1.0;
  for (int k = 0; k < r; ++k) falling *= n - k;
  // Δ^r as an (m+1) x (n+1) matrix.
  Eigen::MatrixXd diff = Eigen::MatrixXd::Zero(m + 1, n + 1);
  for (int row = 0; row <= m; ++row)
    for (int j = 0; j <= r; ++j)
      diff(row, row + j) = ((r - j) % 2 == 0 ? 1.0 : -1.0) * Binomial(r, j);
  Eigen::MatrixXd gram(m + 1, m + 1);
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= m; ++j) gram(i, j) = BernsteinGram(m, i, j);
  const Eigen::MatrixXd hess = diff.transpose() * gram * diff;
  std::vector<Triplet> pt;
  for (int i = 0; i < pieces; ++i) {
    const double s = falling * falling * std::pow(ts(static_cast<std::size_t>(i)), 1 - 2 * r);
    for (int k = 0; k <= n; ++k)
      for (int l = 0; l <= n; ++l)
        if (hess(k, l) != 0.0)
          for (int a = 0; a < 3; ++a) pt.emplace_back(var(i, k, a), var(i, l, a), s * hess(k, l));
  }

  std::vector<Triplet> at;
  std::vector<double> lo, hi;
  int row = 0;
  auto add_row = [&](double l, double u) {
    lo.push_back(l);
    hi.push_back(u);
    return row++;
  };
  // Containment of every control point in its (shrunk) polytope.
  for (int i = 0; i < pieces; ++i) {
    const Polytope& p = corridor[static_cast<std::size_t>(i)];
    const double depth = std::min(Depth(p, w[static_cast<std::size_t>(i)]),
                                  Depth(p, w[static_cast<std::size_t>(i) + 1]));
    const double margin = std::clamp(0.5 * depth, 0.0, o.margin);
    for (int k = 0; k <= n; ++k)
      for (const Halfspace& h : p.rows()) {
        const int rr = add_row(-kInf, h.d - margin);
        for (int a = 0; a < 3; ++a)
          if (h.n[a] != 0.0) at.emplace_back(rr, var(i, k, a), h.n[a]);
      }
  }
  // Velocity and acceleration control points inside the inscribed direction polytopes, each row
  // divided by its derivative's factor n/T (resp. n(n-1)/T²) to keep coefficients O(1).
  const Directions& dirs = LimitDirections();
  const double rv = o.max_velocity / dirs.vertex_radius;
  const double ra = o.max_acceleration / dirs.vertex_radius;
  for (int i = 0; i < pieces; ++i) {
    const double ti = ts(static_cast<std::size_t>(i));
    for (int k = 0; k < n; ++k)
      for (const Vec3& d : dirs.d) {
        const int rr = add_row(-kInf, rv * ti / n);
        for (int a = 0; a < 3; ++a)
          if (d[a] != 0.0) {
            at.emplace_back(rr, var(i, k + 1, a), d[a]);
            at.emplace_back(rr, var(i, k, a), -d[a]);
          }
      }
    for (int k = 0; k + 1 < n; ++k)
      for (const Vec3& d : dirs.d) {
        const int rr = add_row(-kInf, ra * ti * ti / (n * (n - 1)));
        for (int a = 0; a < 3; ++a)
          if (d[a] != 0.0) {
            at.emplace_back(rr, var(i, k + 2, a), d[a]);
            at.emplace_back(rr, var(i, k + 1, a), -2.0 * d[a]);
            at.emplace_back(rr, var(i, k, a), d[a]);
          }
      }
  }
  // j-th difference at the start (control points 0..j) or the end (n-j..n) of piece i, scaled.
  auto add_diff = [&](int rr, int i, int j, bool at_end, int a, double scale) {
    for (int q = 0; q <= j; ++q) {
      const double coef = ((j - q) % 2 == 0 ? 1.0 : -1.0) * Binomial(j, q) * scale;
      at.emplace_back(rr, var(i, at_end ? n - j + q : q, a), coef);
    }
  };
  for (int a = 0; a < 3; ++a) {
    // Rest at both ends.
    const double s0 = w.front()[a], s1 = w.back()[a];
    at.emplace_back(add_row(s0, s0), var(0, 0, a), 1.0);
    at.emplace_back(add_row(s1, s1), var(pieces - 1, n, a), 1.0);
    for (int j = 1; j < r; ++j) {
      const double v = StartDifference(st, j, n, ts(0))[a];
      add_diff(add_row(v, v), 0, j, false, a, 1.0);
      add_diff(add_row(0.0, 0.0), pieces - 1, j, true, a, 1.0);
    }
    // Continuity of derivatives 0..r-1 at the junctions: Δ^j c_i(end)/T_i^j = Δ^j
    // c_{i+1}(start)/T_{i+1}^j, the row multiplied by min(T_i, T_{i+1})^j.
    for (int i = 0; i + 1 < pieces; ++i) {
      const double ta = t[static_cast<std::size_t>(i)], tb = t[static_cast<std::size_t>(i) + 1];
      const double tm = std::min(ta, tb);
      for (int j = 0; j < r; ++j) {
        const int rr = add_row(0.0, 0.0);
        add_diff(rr, i, j, true, a, std::pow(tm / ta, j));
        add_diff(rr, i + 1, j, false, a, -std::pow(tm / tb, j));
      }
    }
  }
  QpBuild b;
  b.qp.p.resize(nv, nv);
  b.qp.p.setFromTriplets(pt.begin(), pt.end());
  if (o.normalize_cost) {
    double big = 0.0;
    for (int j = 0; j < b.qp.p.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(b.qp.p, j); it; ++it)
        big = std::max(big, std::abs(it.value()));
    if (big > 0.0) b.qp.p /= big;
  }
  b.qp.q = VectorXd::Zero(nv);
  b.qp.a.resize(row, nv);
  b.qp.a.setFromTriplets(at.begin(), at.end());
  b.qp.l = Eigen::Map<VectorXd>(lo.data(), row);
  b.qp.u = Eigen::Map<VectorXd>(hi.data(), row);
  b.warm = VectorXd::Zero(nv);
  for (int i = 0; i < pieces; ++i) {
    const auto c =
        RestToRest(w[static_cast<std::size_t>(i)], w[static_cast<std::size_t>(i) + 1], n, r);
    for (int k = 0; k <= n; ++k)
      for (int a = 0; a < 3; ++a) b.warm[var(i, k, a)] = c[static_cast<std::size_t>(k)][a];
  }
  return b;
}

PiecewiseBezier FromSolution(const VectorXd& x, std::span<const Vec3> w,
                             const std::vector<double>& t, int n, int r, const StartState& st) {
  const std::size_t pieces = t.size();
  std::vector<BezierPiece> out(pieces);
  for (std::size_t i = 0; i < pieces; ++i) {
    out[i].duration = t[i];
    for (int k = 0; k <= n; ++k) {
      const auto base = static_cast<Eigen::Index>(
          (i * static_cast<std::size_t>(n + 1) + static_cast<std::size_t>(k)) * 3);
      out[i].control.emplace_back(x[base], x[base + 1], x[base + 2]);
    }
  }
  // The boundary states exactly (the QP's equality residual is ~1e-5): the last r control
  // points are the goal (rest), the first r those of the start state's differences.
  for (int k = 0; k < r; ++k) out.back().control[static_cast<std::size_t>(n - k)] = w.back();
  const std::vector<Vec3> fixed = StartControl(w.front(), st, n, r, t.front());
  std::copy(fixed.begin(), fixed.end(), out.front().control.begin());
  // Positions join exactly: each junction is the mean of the two pieces' end points.
  for (std::size_t i = 0; i + 1 < pieces; ++i) {
    const Vec3 mid = 0.5 * (out[i].control.back() + out[i + 1].control.front());
    out[i].control.back() = mid;
    out[i + 1].control.front() = mid;
  }
  return PiecewiseBezier(std::move(out));
}

}  // namespace

const char* ToString(TrajectorySource s) {
  return s == TrajectorySource::kOptimised ? "optimised" : "polyline";
}

Certificate CertifyTrajectory(const PiecewiseBezier& traj, std::span<const Polytope> corridor,
                              const TrajectoryOptions& o) {
  Certificate c;
  c.max_violation = -kInf;
  if (traj.pieces().size() != corridor.size()) {
    c.why = "the trajectory has " + std::to_string(traj.pieces().size()) + " pieces for " +
            std::to_string(corridor.size()) + " polytopes";
    return c;
  }
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    const BezierPiece& p = traj.pieces()[i];
    for (const Vec3& q : p.control)
      c.max_violation = std::max(c.max_violation, corridor[i].MaxViolation(q));
    for (const Vec3& v : p.DerivativeControl(1)) c.speed_bound = std::max(c.speed_bound, v.norm());
    for (const Vec3& v : p.DerivativeControl(2)) c.accel_bound = std::max(c.accel_bound, v.norm());
    if (i + 1 < corridor.size()) {
      const BezierPiece& next = traj.pieces()[i + 1];
      if (p.control.back() != next.control.front()) c.continuity_defect = kInf;
      for (int j = 1; j < o.order; ++j)
        c.continuity_defect = std::max(c.continuity_defect,
                                       (p.Evaluate(p.duration, j) - next.Evaluate(0.0, j)).norm());
    }
  }
  const double slack = 1.0 + 1e-9;
  if (c.max_violation > Tolerance::kContain)
    c.why = "a control point is " + std::to_string(c.max_violation) + " m outside its polytope";
  else if (c.speed_bound > o.max_velocity * slack)
    c.why = "speed bound " + std::to_string(c.speed_bound) + " m/s over the limit";
  else if (c.accel_bound > o.max_acceleration * slack)
    c.why = "acceleration bound " + std::to_string(c.accel_bound) + " m/s² over the limit";
  else if (!(c.continuity_defect <= 1e-2))
    c.why = "derivatives jump by " + std::to_string(c.continuity_defect) + " at a junction";
  c.ok = c.why.empty();
  return c;
}

PiecewiseBezier PolylineTrajectory(std::span<const Vec3> w, const TrajectoryOptions& o) {
  CheckOptions(o);
  if (w.size() < 2) throw Error("PolylineTrajectory: needs at least two waypoints");
  const int n = DegreeOf(o), r = o.order;
  const int ramp = n - 2 * r + 2;  // As in RestToRest.
  std::vector<BezierPiece> pieces;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double len = (w[i + 1] - w[i]).norm();
    // Velocity control points: n/T · len/ramp; acceleration ones: n(n-1)/T² · len/ramp at most.
    const double step = len / ramp;
    const double t = std::max({o.min_duration, n * step / o.max_velocity,
                               std::sqrt(n * (n - 1) * step / o.max_acceleration)});
    pieces.push_back({t, RestToRest(w[i], w[i + 1], n, r)});
  }
  return PiecewiseBezier(std::move(pieces));
}

TrajectoryResult PlanCorridorTrajectory(std::span<const Polytope> corridor, std::span<const Vec3> w,
                                        LinearSolver& solver, const TrajectoryOptions& o,
                                        const StartState& start, const TrajectoryWarmStart& warm) {
  CheckOptions(o);
  if (!start.velocity.allFinite() || !start.acceleration.allFinite())
    throw Error("trajectory: the start state is not finite");
  if (corridor.empty() || w.size() != corridor.size() + 1)
    throw Error("trajectory: " + std::to_string(w.size()) + " waypoints for " +
                std::to_string(corridor.size()) + " polytopes (need one more waypoint)");
  for (std::size_t i = 0; i < w.size(); ++i)
    if (!w[i].allFinite())
      throw Error("trajectory: waypoint " + std::to_string(i) + " is not finite");
  for (std::size_t i = 0; i < corridor.size(); ++i)
    if (!corridor[i].Contains(w[i], 1e-6) || !corridor[i].Contains(w[i + 1], 1e-6))
      throw Error("trajectory: waypoints " + std::to_string(i) + " and " + std::to_string(i + 1) +
                  " must lie in polytope " + std::to_string(i));
  if (!(warm.stretch >= 1.0) || !std::isfinite(warm.stretch))
    throw Error("trajectory: the warm start's stretch must be finite and at least 1");
  if (!warm.control.empty() && warm.control.size() != corridor.size())
    throw Error("trajectory: the warm start has " + std::to_string(warm.control.size()) +
                " pieces for " + std::to_string(corridor.size()) + " polytopes");
  const int n = DegreeOf(o);
  for (const std::vector<Vec3>& c : warm.control)
    if (!c.empty() && c.size() != static_cast<std::size_t>(n + 1))
      throw Error("trajectory: a warm-start piece has " + std::to_string(c.size()) +
                  " control points for degree " + std::to_string(n));
  std::vector<double> t(corridor.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = (w[i + 1] - w[i]).norm() / (o.cruise * o.max_velocity);
    if (i == 0 || i + 1 == t.size()) t[i] += o.max_velocity / o.max_acceleration;
    t[i] = std::max(t[i], o.min_duration);
  }
  TrajectoryResult res;
  std::string last;
  // Each attempt is its own QP: a retime scales the cost by stretch^(1-2·order) and the
  // equilibration (so ADMM's progress) depends on that scale; keeping one workspace and
  // updating only the bounds (the cost scale left at the first attempt's) made ADMM stall on
  // the real map (docs/MEASUREMENTS.md, Navigation).
  Eigen::VectorXd x0, y0;
  double stretch = warm.stretch;
  // The first piece's duration cap of ShortenedFirstPiece: after a shortened attempt failed,
  // the next one is shorter still (a piece must also stay in its polytope while it flies).
  double first_cap = kInf;
  const double first_margin =
      std::clamp(0.5 * std::min(Depth(corridor[0], w[0]), Depth(corridor[0], w[1])), 0.0, o.margin);
  for (int attempt = 0; attempt <= o.max_retimes; ++attempt) {
    std::vector<double> ts(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) ts[i] = stretch * t[i];
    const double capped = std::min(ts[0], first_cap);
    const double shortened =
        ShortenedFirstPiece(corridor[0], w.front(), start, n, capped, first_margin, o);
    const bool first_changed = shortened > 0.0 || capped < ts[0];
    ts[0] = shortened > 0.0 ? shortened : capped;
    // Unchanged, the QP as always (its cost built from t, the stretch applied to the bounds).
    const QpBuild b = first_changed ? BuildQp(corridor, w, ts, 1.0, o, start)
                                    : BuildQp(corridor, w, t, stretch, o, start);
    auto ws = std::make_unique<QpWorkspace>(b.qp, solver, o.qp);
    if (attempt == 0) {
      x0 = b.warm;
      for (std::size_t i = 0; i < warm.control.size(); ++i)
        for (std::size_t k = 0; k < warm.control[i].size(); ++k)
          for (int a = 0; a < 3; ++a)
            x0[static_cast<Eigen::Index>((i * static_cast<std::size_t>(n + 1) + k) * 3) + a] =
                warm.control[i][k][a];
    }
    // The first ADMM iterate (within qp.accept_eps) whose trajectory passes the certificate.
    PiecewiseBezier accepted;
    Certificate accepted_certificate;
    const QpWorkspace::Accept accept = [&](const Eigen::VectorXd& x) {
      PiecewiseBezier traj = FromSolution(x, w, ts, n, o.order, start);
      Certificate c = CertifyTrajectory(traj, corridor, o);
      if (!c.ok) return false;
      accepted = std::move(traj);
      accepted_certificate = std::move(c);
      return true;
    };
    const QpResult qr =
        ws->Solve(x0, y0, o.accept_certified_iterate ? accept : QpWorkspace::Accept{});
    ++res.attempts;
    res.qp_iterations += qr.iterations;
    res.factorizations += qr.factorizations;
    if (qr.status == QpStatus::kAccepted || qr.status == QpStatus::kSolved) {
      // An accepted iterate is certified already; a solved one is certified here.
      const bool solved = qr.status == QpStatus::kSolved;
      PiecewiseBezier traj =
          solved ? FromSolution(qr.x, w, ts, n, o.order, start) : std::move(accepted);
      Certificate c = solved ? CertifyTrajectory(traj, corridor, o) : accepted_certificate;
      if (c.ok) {
        res.trajectory = std::move(traj);
        res.certificate = c;
        res.source = TrajectorySource::kOptimised;
        res.stretch = stretch;
        return res;
      }
      last = "not certified: " + c.why;
      y0 = qr.y;
    } else {
      last = std::string("QP ") + ToString(qr.status);
      // A failed solve's iterate fits its divergence, not the next problem: the next attempt
      // starts from the default point.
      x0 = b.warm;
      y0.resize(0);
      stretch *= o.retime_factor;
      if (first_changed) first_cap = std::max(ts[0] / o.retime_factor, o.min_duration);
      continue;
    }
    x0 = qr.x;
    stretch *= o.retime_factor;
    if (first_changed) first_cap = std::max(ts[0] / o.retime_factor, o.min_duration);
  }
  res.source = TrajectorySource::kPolyline;
  res.note = last;
  if (!start.at_rest()) {
    res.note += "; no polyline fallback from a moving start";
    res.certificate = Certificate{};
    res.certificate.why = res.note;
    return res;
  }
  res.trajectory = PolylineTrajectory(w, o);
  res.certificate = CertifyTrajectory(res.trajectory, corridor, o);
  return res;
}

}  // namespace dfsr::planning
