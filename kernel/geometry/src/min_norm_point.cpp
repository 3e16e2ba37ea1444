#include "dfsr/geometry/min_norm_point.hpp"

#include <Eigen/QR>
#include <algorithm>

namespace dfsr {

namespace {

// Affine minimiser of the active points: min |p0 + D a| over a, D = [p_i - p0]. Weights sum to
// 1 but may be negative. A rank-revealing solve keeps nearly dependent sets finite.
std::vector<double> AffineMinimiser(std::span<const Vec3> points, const std::vector<int>& set) {
  const int k = static_cast<int>(set.size());
  std::vector<double> w(k, 0.0);
  if (k == 1) {
    w[0] = 1.0;
    return w;
  }
  const Vec3& p0 = points[set[0]];
  Eigen::Matrix<double, 3, Eigen::Dynamic> d(3, k - 1);
  for (int i = 1; i < k; ++i) d.col(i - 1) = points[set[i]] - p0;
  const Eigen::VectorXd a = d.completeOrthogonalDecomposition().solve(-p0);
  w[0] = 1.0 - a.sum();
  for (int i = 1; i < k; ++i) w[i] = a(i - 1);
  return w;
}

Vec3 Combine(std::span<const Vec3> points, const std::vector<int>& set,
             const std::vector<double>& w) {
  Vec3 x = Vec3::Zero();
  for (std::size_t i = 0; i < set.size(); ++i) x += w[i] * points[set[i]];
  return x;
}

}  // namespace

MinNormPointResult MinNormPoint(std::span<const Vec3> points, double tol) {
  if (points.empty()) throw Error("MinNormPoint: no points");
  double scale = 0.0;
  int first = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw Error("MinNormPoint: a point is not finite");
    scale = std::max(scale, points[i].squaredNorm());
    if (points[i].squaredNorm() < points[first].squaredNorm()) first = static_cast<int>(i);
  }
  constexpr double kWeight = 1e-14;  // Weights below this are round-off: the point leaves.
  MinNormPointResult r;
  std::vector<int> set{first};
  std::vector<double> w{1.0};
  Vec3 x = points[first];
  // Each major step strictly decreases |x| over finitely many active sets; the cap only
  // guards against round-off cycling.
  const int max_major = 50 + 10 * static_cast<int>(points.size());
  for (r.iterations = 0; r.iterations < max_major; ++r.iterations) {
    int j = 0;
    double best = points[0].dot(x);
    for (std::size_t i = 1; i < points.size(); ++i)
      if (points[i].dot(x) < best) best = points[i].dot(x), j = static_cast<int>(i);
    if (best >= x.squaredNorm() - tol * scale) {
      r.converged = true;
      break;
    }
    if (std::ranges::find(set, j) != set.end() || set.size() >= 4) break;  // Round-off.
    set.push_back(j);
    w.push_back(0.0);
    for (int minor = 0; minor < 8; ++minor) {
      const std::vector<double> v = AffineMinimiser(points, set);
      if (std::ranges::all_of(v, [](double t) { return t > kWeight; })) {
        w = v;
        break;
      }
      // Walk from w towards v until the first weight reaches zero, then drop it.
      double theta = 1.0;
      for (std::size_t i = 0; i < set.size(); ++i)
        if (v[i] <= kWeight && w[i] - v[i] > 0.0) theta = std::min(theta, w[i] / (w[i] - v[i]));
      for (std::size_t i = 0; i < set.size(); ++i) w[i] = (1.0 - theta) * w[i] + theta * v[i];
      std::size_t lowest = 0;
      for (std::size_t i = 1; i < set.size(); ++i)
        if (w[i] < w[lowest]) lowest = i;
      std::vector<int> keep_set;
      std::vector<double> keep_w;
      for (std::size_t i = 0; i < set.size(); ++i)
        if (i != lowest && w[i] > kWeight) keep_set.push_back(set[i]), keep_w.push_back(w[i]);
      set = std::move(keep_set);
      w = std::move(keep_w);
      double sum = 0.0;
      for (double t : w) sum += t;
      for (double& t : w) t /= sum;
    }
    x = Combine(points, set, w);
  }
  r.point = x;
  r.support = std::move(set);
  r.weights = std::move(w);
  return r;
}

}  // namespace dfsr
