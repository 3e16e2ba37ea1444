// Piecewise Bézier curves in 3-D: the trajectories of the planning stack. A piece of degree n
// on [0, T] is p(t) = Σ_k c_k B_k^n(t/T); its derivatives are Bézier curves of lower degree
// whose control points are scaled differences of c. By the convex-hull property each piece,
// and each of its derivatives, lies in the convex hull of its control points: this is what
// certifies corridor containment and the velocity and acceleration limits exactly.
#pragma once

#include <vector>

#include "dfsr/geometry/types.hpp"

namespace dfsr::planning {

struct BezierPiece {
  double duration = 0.0;      ///< T (s), > 0.
  std::vector<Vec3> control;  ///< n + 1 control points (m).

  int degree() const { return static_cast<int>(control.size()) - 1; }
  /// Control points of the r-th derivative (n - r + 1 of them; units m/s^r).
  std::vector<Vec3> DerivativeControl(int r) const;
  /// The r-th derivative at local time s in [0, T] (de Casteljau; clamped to [0, T]).
  Vec3 Evaluate(double s, int r = 0) const;
};

class PiecewiseBezier {
 public:
  PiecewiseBezier() = default;
  explicit PiecewiseBezier(std::vector<BezierPiece> pieces);

  const std::vector<BezierPiece>& pieces() const { return pieces_; }
  bool empty() const { return pieces_.empty(); }
  double duration() const { return total_; }
  /// The r-th derivative at time t (clamped to [0, duration]).
  Vec3 Evaluate(double t, int r = 0) const;
  /// The piece that holds time t and t's local time in it.
  std::size_t PieceAt(double t, double* local = nullptr) const;
  /// Length by sampling (m): `samples_per_piece` chords per piece.
  double Length(int samples_per_piece = 64) const;

 private:
  std::vector<BezierPiece> pieces_;
  std::vector<double> start_;  ///< Start time of each piece.
  double total_ = 0.0;
};

}  // namespace dfsr::planning
