// Maximum-volume inscribed ellipsoid (MVIE) of a bounded 3-D polytope: the core of the IRIS and
// FIRI seed generators. A damped Newton barrier method over the 9 unknowns of (C, d); no conic
// solver needed. The formulation and its optimality certificate are derived in src/mvie.cpp.
#pragma once

#include <cstdint>

#include "dfsr/geometry/polytope.hpp"
#include "dfsr/geometry/types.hpp"

namespace dfsr {

/// E = {C u + d : |u| <= 1}, C symmetric positive definite.
struct Ellipsoid {
  Mat3 C = Mat3::Identity();
  Vec3 d = Vec3::Zero();

  double Volume() const;  ///< 4/3 π det C (m³).
  /// |C⁻¹(x - d)| <= 1, exactly (no tolerance); false if C is not positive definite.
  bool Contains(const Vec3& x) const;
};

struct MvieOptions {
  /// Stop when the duality gap in log det C is below this. The gap bounds log(vol*/vol), so it
  /// is a relative volume error; the ellipsoid itself is then accurate to about gap / m
  /// relative (the central path approaches the optimum linearly in 1/t).
  double gap_tolerance = 1e-6;
  /// Newton centering at intermediate t stops when (Newton decrement)² / 2 is below this: the
  /// barrier's excess over its minimum (dimensionless); loose, since only the last t counts.
  double newton_tolerance = 1e-3;
  /// Centering tolerance at the last t: tight, so that the 2m/t certificate holds.
  double final_newton_tolerance = 1e-14;
  /// (decrement)² / 2 below which a decrement that stops shrinking is taken as round-off
  /// (the gradient's noise grows with t); the point is then centred as far as doubles allow.
  double noise_floor = 1e-9;
  /// Barrier parameter growth per outer step: 9 unknowns keep Newton cheap, so long steps win.
  double t_growth = 20.0;
  /// The first barrier parameter is lowered (by t_growth steps) until the start's Newton
  /// decrement² there is at most this: a start far from central at a large t costs a damped
  /// phase of length ~t. Larger keeps more of a warm start's head start (dimensionless).
  /// 16 (λ = 4): measured on FIRI regions 26 Newton steps per MVIE (unbounded: 68 and 6 % at
  /// the iteration cap; 1: 34) and on tests/mvie_test.cpp's shifted warm starts the same
  /// savings as unbounded.
  double start_decrement = 16.0;
  /// Total Newton steps before giving up (converged = false); typical runs need 20-40.
  int max_iterations = 400;
  /// Quadratic-region Newton steps in a row that may fail to quarter the decrement before the
  /// centering stops as round-off bound (converged = false unless below noise_floor). Newton
  /// there shrinks it quadratically, so 3 misses in a row are noise, not progress.
  int max_stalled_steps = 3;
  /// Backtracking halvings per Newton step before the step is declared stalled.
  int max_line_search = 60;
  /// Armijo sufficient-decrease fraction of the line search (standard 0.01-0.3).
  double armijo = 0.25;
  /// Chebyshev radius (m) below which the polytope counts as lower-dimensional (no interior).
  /// Matches the kernel's 1e-7 m "meets" ball: thinner sets are treated as flat elsewhere too.
  double min_radius = 1e-7;
  /// The caller knows the rows bound the polytope (e.g. they include a box). With a warm start
  /// that is strictly inside and at least min_radius thick, the Chebyshev and boundedness LPs
  /// are then skipped (the warm start proves an interior). An unbounded polytope with this set
  /// gives an unspecified result.
  bool assume_bounded = false;
  /// Seed of the Chebyshev/boundedness LPs' random order (deterministic, no shared state).
  std::uint64_t lp_seed = 0x4D564945ULL;
};

struct MvieResult {
  Ellipsoid ellipsoid;
  int iterations = 0;  ///< Newton steps taken (all barrier parameters together).
  /// Upper bound on log det C* - log det C = log(vol*/vol): 2m/t at the final central point.
  double duality_gap = 0.0;
  bool converged = false;  ///< duality_gap <= gap_tolerance and the last point is centred.
};

/// maximise log det C subject to |C n_i| <= d_i - n_i·d for every row of p. The result is
/// strictly inside every row. Starts from the warm start if given (shrunk about its centre to
/// be strictly feasible if its centre is strictly inside p), else from the Chebyshev ball.
/// Throws dfsr::Error on non-finite input, an empty, unbounded (beyond the LP box of 1e4 m)
/// or lower-dimensional polytope.
MvieResult MaximumVolumeInscribedEllipsoid(const Polytope& p, const MvieOptions& options = {},
                                           const Ellipsoid* warm_start = nullptr);

}  // namespace dfsr
