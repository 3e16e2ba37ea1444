// The point of minimum norm in the convex hull of a few 3-D points (Wolfe 1976): the
// least-distance problem of the IRIS seed generator, where the points are an obstacle's
// vertices in ellipsoid coordinates.
#pragma once

#include <span>
#include <vector>

#include "dfsr/geometry/types.hpp"

namespace dfsr {

struct MinNormPointResult {
  Vec3 point = Vec3::Zero();    ///< argmin |x| over conv(points).
  std::vector<int> support;     ///< Indices of the points whose convex combination is `point`.
  std::vector<double> weights;  ///< Their weights: positive, summing to 1.
  int iterations = 0;           ///< Major (point-adding) steps of Wolfe's algorithm.
  /// Optimality certificate holds: min_i p_i·x >= |x|² - tol · max_i |p_i|².
  bool converged = false;
};

/// Wolfe's min-norm-point algorithm: an active set of at most 4 affinely independent points;
/// each major step adds the point most violating p·x >= |x|², each minor step moves to the
/// affine minimiser of the set, dropping points whose weight would turn negative. `tol` is
/// relative to the largest squared point norm (1e-12 gives about 1e-12 relative accuracy on
/// the optimality condition). Throws dfsr::Error on no points or a non-finite one.
MinNormPointResult MinNormPoint(std::span<const Vec3> points, double tol = 1e-12);

}  // namespace dfsr
