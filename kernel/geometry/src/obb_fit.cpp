#include "dfsr/geometry/obb_fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dfsr {

std::vector<Vec3> SurfaceCloud(const Obb& box, double spacing) {
  box.Validate();
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw Error("SurfaceCloud: spacing must be finite and > 0");
  int n[3];
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(1, static_cast<int>(std::ceil(2.0 * box.half[a] / spacing)));
  std::vector<Vec3> out;
  // Face (axis a, side s): a grid over the other two axes, edges included. Edge and corner
  // points appear on two or three faces; a few duplicates do no harm.
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (const double side : {-1.0, 1.0})
      for (int i = 0; i <= n[b]; ++i)
        for (int j = 0; j <= n[c]; ++j) {
          Vec3 u;
          u[a] = side;
          u[b] = -1.0 + 2.0 * i / n[b];
          u[c] = -1.0 + 2.0 * j / n[c];
          out.push_back(box.center + box.rotation * u.cwiseProduct(box.half));
        }
  }
  return out;
}

Obb FitObbPca(std::span<const Vec3> points, double min_half) {
  if (points.empty()) throw Error("FitObbPca: the point cloud is empty");
  if (!(min_half > 0.0) || !std::isfinite(min_half))
    throw Error("FitObbPca: min_half must be finite and > 0");
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) {
    if (!p.allFinite()) throw Error("FitObbPca: a point is not finite (NaN or inf)");
    mean += p;
  }
  mean /= static_cast<double>(points.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : points) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  Mat3 axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // Right-handed.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (const Vec3& p : points) {
    const Vec3 u = axes.transpose() * (p - mean);
    lo = lo.cwiseMin(u);
    hi = hi.cwiseMax(u);
  }
  Obb box;
  box.rotation = axes;
  box.center = mean + axes * (0.5 * (lo + hi));
  box.half = (0.5 * (hi - lo)).cwiseMax(Vec3::Constant(min_half));
  return box;
}

}  // namespace dfsr
