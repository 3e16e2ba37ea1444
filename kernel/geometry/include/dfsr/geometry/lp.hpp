// Small fixed-dimension linear programs (dimension 1..4), Seidel's randomized incremental
// algorithm: expected O(m) for m constraints. The random order comes from a caller-owned Rng,
// so the solver has no static state and is thread safe.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "dfsr/geometry/polytope.hpp"
#include "dfsr/geometry/rng.hpp"

namespace dfsr {

inline constexpr int kLpMaxDim = 4;
using LpVec = Eigen::Matrix<double, kLpMaxDim, 1>;

/// One constraint a·x <= b (only the first `dim` entries of a are used).
struct LpRow {
  LpVec a = LpVec::Zero();
  double b = 0.0;
};

enum class LpStatus {
  kOptimal,
  kInfeasible,
  kUnbounded,
  /// The method gave up without an answer (SolveLpFrom only: pivot limit, a nearly dependent
  /// working set, or an end point that rounding left outside the feasible set). Says nothing
  /// about the LP: solve it by SolveLp.
  kGaveUp,
};

struct LpResult {
  LpStatus status = LpStatus::kInfeasible;
  LpVec x = LpVec::Zero();  ///< An optimal point (first `dim` entries).
  double value = 0.0;       ///< c·x at the optimum.
};

/// Reusable buffers, so that repeated solves do not allocate once warmed up.
struct LpWorkspace {
  std::vector<LpRow> rows;     ///< Input staging for the helpers below.
  std::vector<double> slack;   ///< SolveLpFrom: b - a·x per row.
  std::vector<LpRow> scratch;  ///< Projected constraints of the recursion levels.
  std::vector<int> order;      ///< Random permutation.
};

struct LpOptions {
  /// Every variable is boxed to |x_j| <= bound, so each subproblem is bounded; an optimum on
  /// that box is reported as kUnbounded. 1e4 m is beyond any map, and small enough that the
  /// rounding the box carries into projected rows (~bound * 1e-16 per level) stays far below
  /// feasibility_tol: with 1e6 and 1e-10, 0.2 % of random orders of a feasible door LP were
  /// reported infeasible (tests/lp_test.cpp pins that case).
  double bound = 1e4;
  /// A constraint counts as violated when a·x > b + feasibility_tol (rows are unit-scale).
  double feasibility_tol = 1e-9;
};

/// minimise c·x subject to rows (dimension dim in 1..4). Never kGaveUp.
LpResult SolveLp(int dim, const LpVec& c, std::span<const LpRow> rows, Rng& rng, LpWorkspace& ws,
                 const LpOptions& options = {});

/// a x = b for a 4×4 a, as Eigen 3.4's a.partialPivLu().solve(b) computes it, operation for
/// operation in its order, so bit for bit the same (a test checks this on random systems), but
/// without its dynamic-size kernel (~480 instructions a call, up to twice per door LP): partial
/// pivoting on the first largest |a_ik|, the column below the pivot divided by it, a rank-1
/// update; then the row swaps on b and the unit-lower and upper solves with Eigen's unrolled
/// sums (two terms p0 + p1, three p0 + (p1 + p2)). A singular a gives non-finite entries.
LpVec SolveLinear4(Eigen::Matrix4d a, LpVec b);

/// minimise c·x subject to rows, starting from a point `start` that satisfies every row (within
/// options.feasibility_tol; otherwise dfsr::Error). A primal active-set method (the simplex
/// method on the vertices of the feasible set, with Bland's lowest-index rule against cycling):
/// deterministic for a given row order, and for LPs with a feasible point at hand - every
/// Chebyshev LP - several times cheaper than Seidel's method (no recursion, one ratio test over
/// the rows per pivot). Variables are boxed as in SolveLp. The LP is feasible (the start is in
/// it), so the status is kOptimal, kUnbounded or kGaveUp: the method gave up (the pivot limit
/// `max_pivots`, 0: 64 + 4 (m + 2 dim) for m rows; a nearly dependent working set; rounding that
/// left the end point infeasible), which the callers below answer with SolveLp.
LpResult SolveLpFrom(int dim, const LpVec& c, std::span<const LpRow> rows, const LpVec& start,
                     LpWorkspace& ws, const LpOptions& options = {}, int max_pivots = 0);

/// Largest ball inside a polytope (or inside the intersection of several).
struct ChebyshevBall {
  Vec3 center = Vec3::Zero();
  double radius = -1.0;  ///< < 0: the polytope is empty (radius is -distance of infeasibility
                         ///< bound, not meaningful beyond its sign).
  /// The LP left the centre on the variable box (|x_j| = LpOptions::bound): the set is
  /// unbounded in a direction the solve did not pin down. radius == cap also means "at least".
  bool unbounded = false;
};

/// How the Chebyshev LPs below are solved.
enum class LpMethod : std::uint8_t {
  /// The active-set method from the hint (SolveLpFrom), Seidel's only if it gives up: dfsr's
  /// choice, several times faster on door LPs.
  kActiveSet,
  /// Seidel's randomized incremental algorithm alone (SolveLp): the textbook method.
  kSeidel,
};

/// Chebyshev centre of the intersection of the given polytopes: max t s.t. n·x + t <= d for
/// every row of every part. Radius is clamped to `cap` (the solve is bounded by it).
/// `hint`: a point near the set, where the solve starts (any point works; a near one saves
/// pivots). With kActiveSet, Seidel's method (with `rng`) answers only if the active-set method
/// gives up; with kSeidel it answers alone (the hint is then unused).
ChebyshevBall Chebyshev(std::span<const Polytope* const> parts, Rng& rng, LpWorkspace& ws,
                        double cap = 1e3, const Vec3& hint = Vec3::Zero(),
                        LpMethod method = LpMethod::kActiveSet);
ChebyshevBall Chebyshev(const Polytope& p, Rng& rng, LpWorkspace& ws, double cap = 1e3,
                        const Vec3& hint = Vec3::Zero(), LpMethod method = LpMethod::kActiveSet);
/// The same over a list of unit rows (no polytope needed).
ChebyshevBall ChebyshevOfHalfspaces(std::span<const Halfspace> rows, Rng& rng, LpWorkspace& ws,
                                    double cap = 1e3, const Vec3& hint = Vec3::Zero(),
                                    LpMethod method = LpMethod::kActiveSet);
/// The working set an active-set solve ended on: `count` row indices, ascending (rows of the
/// LP's input first, in their order; then the radius cap; then the variable box).
struct LpBasis {
  int count = 0;
  std::array<int, kLpMaxDim> rows{};
  /// Where the solve ended (x, then t): with fewer rows than the dimension, a warm start
  /// begins at the point of the rows' planes nearest to it.
  LpVec point = LpVec::Zero();
};
/// ChebyshevOfHalfspaces with a warm start: with `warm` (rows of `rows`, ascending) and
/// kActiveSet, the solve starts on those rows if that start is feasible - at their vertex, or
/// with fewer than 4 rows at the point of their planes nearest warm->point - so one optimality
/// test replaces the pivots from the hint when the guess is right; from the hint otherwise. The
/// answer is an optimum either way (a guess only changes the path, and, where the largest ball is
/// not unique, which centre). `basis` receives the optimal working set (count 0 if Seidel's method
/// answered or the end was not a vertex), a guess for a next, similar LP.
ChebyshevBall ChebyshevOfHalfspaces(std::span<const Halfspace> rows, const LpBasis* warm,
                                    LpBasis& basis, Rng& rng, LpWorkspace& ws, double cap = 1e3,
                                    const Vec3& hint = Vec3::Zero(),
                                    LpMethod method = LpMethod::kActiveSet);
ChebyshevBall ChebyshevOfIntersection(const Polytope& a, const Polytope& b, Rng& rng,
                                      LpWorkspace& ws, double cap = 1e3,
                                      const Vec3& hint = Vec3::Zero(),
                                      LpMethod method = LpMethod::kActiveSet);

/// max n·x over the polytope (the support function). status kInfeasible if empty (by SolveLp:
/// never kGaveUp).
LpResult MaximizeOver(const Polytope& p, const Vec3& n, Rng& rng, LpWorkspace& ws);

}  // namespace dfsr
