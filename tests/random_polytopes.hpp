// Random bounded test polytopes around a known interior point, shared by the unit tests and the
// CGAL oracle tests. Deterministic from the caller's Rng.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "dfsr/geometry/polytope.hpp"
#include "dfsr/geometry/rng.hpp"

namespace dfsr::testing {

inline Vec3 RandomUnit(Rng& rng) {
  for (;;) {
    const Vec3 v(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const double n = v.norm();
    if (n > 0.1 && n <= 1.0) return v / n;
  }
}

inline Mat3 RandomRotation(Rng& rng) {
  const Vec3 a = RandomUnit(rng);
  Vec3 b = RandomUnit(rng);
  b = (b - b.dot(a) * a).normalized();
  Mat3 r;
  r << a, b, a.cross(b);
  return r;
}

struct RandomPolytope {
  Polytope poly;
  Vec3 interior;  ///< Strictly inside (at least min_offset from every row).
};

/// `extra` random rows at distance [0.1, 3) m from a random interior point, made bounded by
/// either the 6 rows of a random box around the point or 4 randomly rotated simplex normals
/// (chosen at random), all in random order.
inline RandomPolytope MakeRandomPolytope(Rng& rng, int extra) {
  RandomPolytope out;
  const Vec3 c(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-5, 5));
  out.interior = c;
  std::vector<Halfspace> rows;
  if (rng.Below(2) == 0) {
    const Vec3 half(rng.Uniform(0.3, 3), rng.Uniform(0.3, 3), rng.Uniform(0.3, 3));
    const Vec3 shift(rng.Uniform(-0.2, 0.2) * half.x(), rng.Uniform(-0.2, 0.2) * half.y(),
                     rng.Uniform(-0.2, 0.2) * half.z());
    const Polytope box = Polytope::FromAabb(Aabb::Centered(c + shift, half));
    rows.assign(box.rows().begin(), box.rows().end());
  } else {
    const Mat3 r = RandomRotation(rng);
    const double s = 1.0 / std::sqrt(3.0);
    const Vec3 simplex[4] = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
    for (const Vec3& n0 : simplex) {
      const Vec3 n = r * n0;
      rows.push_back({n, n.dot(c) + rng.Uniform(0.5, 4)});
    }
  }
  for (int i = 0; i < extra; ++i) {
    const Vec3 n = RandomUnit(rng);
    rows.push_back({n, n.dot(c) + rng.Uniform(0.1, 3)});
  }
  for (std::size_t i = rows.size() - 1; i > 0; --i) {
    std::swap(rows[i], rows[static_cast<std::size_t>(rng.Below(i + 1))]);
  }
  for (const Halfspace& h : rows) out.poly.AddRow(h.n, h.d);
  return out;
}

/// The 2 m box around c cut by `planes` random planes (a normal drawn in the unit cube,
/// rejected below 0.1 and then not replaced) at distance [min_offset, 1.2) m from c: a bounded
/// solid with c inside, mostly oblique faces.
inline Polytope RandomTangentSolid(Rng& rng, const Vec3& c, int planes, double min_offset) {
  Polytope p = Polytope::FromAabb(Aabb::Centered(c, Vec3::Constant(1.0)));
  for (int i = 0; i < planes; ++i) {
    const Vec3 n(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    if (n.norm() < 0.1) continue;
    p.AddRow(n, n.dot(c) + n.norm() * rng.Uniform(min_offset, 1.2));
  }
  return p;
}

}  // namespace dfsr::testing
