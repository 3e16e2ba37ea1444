// The oracles' own double-precision LP: a dense two-phase simplex method on the dual, written
// for the oracles so that they share no solver with the code they check (the roadmap's LPs are
// Seidel's method and a primal active-set method, dfsr/geometry/lp.hpp). Used for what the
// oracles need in double precision: a polytope's bounding box from its rows, and the largest
// ball of two leaves' intersection; the exact answers come from CGAL (exact_safety.hpp).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/geometry/polytope.hpp"

namespace dfsr::oracle {

/// One constraint a·x <= b of a DenseLp (the first `dim` entries of a are used).
struct DenseRow {
  Eigen::Vector4d a = Eigen::Vector4d::Zero();
  double b = 0.0;
};

struct DenseLpResult {
  enum class Status { kOptimal, kInfeasible, kUnbounded, kGaveUp };
  Status status = Status::kGaveUp;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();  ///< An optimal point (kOptimal).
  double value = 0.0;                           ///< c·x at the optimum.
  /// The dual solution y (one per row, >= 0; kOptimal): max c·x <= b·y when A^T y = c, a
  /// certificate a caller can check without trusting the pivots (BoundsOfRows does).
  std::vector<double> y;
};

/// maximise c·x subject to rows, x in R^dim (dim 1..4), by the two-phase simplex method on the
/// dual (min b·y, Σ y_i a_i = c, y >= 0) with Bland's rule (no cycling); x is read from the
/// final tableau's multipliers. kUnbounded: the dual is infeasible; kInfeasible: the dual is
/// unbounded; kGaveUp: the pivot limit 64 + 8 (m + dim) was hit (callers decide otherwise).
/// Accuracy: about 1e-12 relative on unit-scale rows.
DenseLpResult MaximizeDense(int dim, const Eigen::Vector4d& c, std::span<const DenseRow> rows);

/// The largest ball of the intersection of two row sets (normals need not be unit): radius
/// < 0 if empty (its magnitude then means nothing); radius capped at `cap`; ok false if the
/// solve gave up. Box rows |x_k| <= 1e4 m keep the LP bounded.
struct OracleBall {
  Vec3 center = Vec3::Zero();
  double radius = -1.0;
  bool ok = false;
};
OracleBall LargestBall(std::span<const Halfspace> a, std::span<const Halfspace> b,
                       double cap = 1e3);

/// A box that contains the polytope of `rows` (six LPs, one per axis direction), sound
/// whatever the pivots did: each side is the dual certificate's bound b·y + |A^T y - c|_1·1e4
/// (weak duality over the ±1e4 m box; y clamped to >= 0), so rounding or a wrong pivot can
/// only widen it; an LP that does not end optimal gives that side of the ±1e4 m box. Never
/// empty, even for empty rows (a candidate too many costs a check, one too few hides one).
/// Tight to about 1e-12 m when the LPs end optimal; callers pad it for rounding.
Aabb BoundsOfRows(std::span<const Halfspace> rows);

}  // namespace dfsr::oracle
