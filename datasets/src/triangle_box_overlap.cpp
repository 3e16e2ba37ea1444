// Separating-axis test, in the box's centred frame (Akenine-Möller 2001).
#include "dfsr/datasets/triangle_box_overlap.hpp"

#include <Eigen/Geometry>  // cross
#include <algorithm>
#include <array>

namespace dfsr::datasets {
namespace {

/// Does `axis` separate the triangle (vertices relative to the box centre) from the box of
/// half-sizes `half`? Closed sets: equality is contact, not separation.
bool Separates(const Vec3& axis, const std::array<Vec3, 3>& v, const Vec3& half) {
  const double p0 = axis.dot(v[0]);
  const double p1 = axis.dot(v[1]);
  const double p2 = axis.dot(v[2]);
  const double r = half.dot(axis.cwiseAbs());
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

}  // namespace

bool TriangleOverlapsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  const Vec3 centre = (box.lo + box.hi) / 2;
  const Vec3 half = (box.hi - box.lo) / 2;
  const std::array<Vec3, 3> v = {a - centre, b - centre, c - centre};
  // The box's own normals: the triangle's AABB against the box.
  for (int i = 0; i < 3; ++i) {
    if (Separates(Vec3::Unit(i), v, half)) return false;
  }
  const std::array<Vec3, 3> edges = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  // The triangle's plane (skipped when degenerate: the edge axes then do the work).
  const Vec3 normal = edges[0].cross(edges[1]);
  if (normal.squaredNorm() > 0.0 && Separates(normal, v, half)) return false;
  for (const Vec3& e : edges) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 axis = Vec3::Unit(i).cross(e);
      if (axis.squaredNorm() > 0.0 && Separates(axis, v, half)) return false;
    }
  }
  return true;
}

}  // namespace dfsr::datasets
