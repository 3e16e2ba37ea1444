// Polytope rows, Obb, and the clipping vertex enumeration (geometry of boxes, degenerate and
// random polytopes). Exact comparisons with CGAL are in tests/cgal/geometry_oracle_test.cpp.
#include "dfsr/geometry/polytope.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/polytope_geometry.hpp"
#include "random_polytopes.hpp"
#include "support/expect_error.hpp"

namespace dfsr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Every face loop is CCW seen from outside: its Newell normal points along its row's normal.
void ExpectFacesOriented(const PolytopeGeometry& g, const Polytope& p) {
  for (const PolytopeFace& f : g.faces) {
    const auto loop = g.Loop(f);
    ASSERT_GE(loop.size(), 3u);
    Vec3 nw = Vec3::Zero();
    for (std::size_t t = 0; t < loop.size(); ++t) {
      nw += g.vertices[static_cast<std::size_t>(loop[t])].cross(
          g.vertices[static_cast<std::size_t>(loop[(t + 1) % loop.size()])]);
    }
    ASSERT_GE(f.row, 0);
    EXPECT_GT(nw.normalized().dot(p.row(static_cast<std::size_t>(f.row)).n), 1.0 - 1e-6);
    for (int v : loop) {
      EXPECT_NEAR(p.row(static_cast<std::size_t>(f.row))
                      .SignedDistance(g.vertices[static_cast<std::size_t>(v)]),
                  0.0, 1e-9);
    }
  }
}

TEST(Polytope, AddRowNormalises) {
  Polytope p;
  p.AddRow({0, 3, 4}, 10);
  EXPECT_NEAR(p.row(0).n.norm(), 1.0, 1e-15);
  EXPECT_NEAR(p.row(0).n.y(), 0.6, 1e-15);
  EXPECT_NEAR(p.row(0).d, 2.0, 1e-15);
  EXPECT_TRUE(p.Contains({0, 0, 2.5}));
  EXPECT_FALSE(p.Contains({0, 0, 2.6}));
  EXPECT_NEAR(p.MaxViolation({0, 0, 3}), 0.4, 1e-15);
}

TEST(Polytope, BadRowsThrow) {
  Polytope p;
  EXPECT_THROW(p.AddRow({0, 0, 0}, 1), Error);
  EXPECT_THROW(p.AddRow({1e-13, 0, 0}, 1), Error);
  EXPECT_THROW(p.AddRow({kNaN, 0, 1}, 1), Error);
  EXPECT_THROW(p.AddRow({0, 0, 1}, kNaN), Error);
  EXPECT_THROW(p.AddRow({0, 0, 1}, kInf), Error);
  EXPECT_EQ(p.size(), 0u);
}

TEST(Polytope, FromAabbRowOrder) {
  const Polytope p = Polytope::FromAabb(Aabb::FromCorners({1, 2, 3}, {4, 5, 6}));
  ASSERT_EQ(p.size(), 6u);
  const double d[6] = {4, -1, 5, -2, 6, -3};
  for (int k = 0; k < 6; ++k) {
    const Vec3 n = (k % 2 == 0 ? 1.0 : -1.0) * Vec3::Unit(k / 2);
    EXPECT_EQ(p.row(static_cast<std::size_t>(k)).n, n);
    EXPECT_EQ(p.row(static_cast<std::size_t>(k)).d, d[k]);
  }
}

TEST(Polytope, SubsetIntersectionEquality) {
  const Polytope a = Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 1}));
  const Polytope b = Polytope::FromAabb(Aabb::FromCorners({0.5, 0, 0}, {2, 1, 1}));
  const Polytope ab = Polytope::Intersection(a, b);
  EXPECT_EQ(ab.size(), 12u);
  EXPECT_TRUE(ab.Contains({0.75, 0.5, 0.5}));
  EXPECT_FALSE(ab.Contains({0.25, 0.5, 0.5}));
  const int keep[] = {0, 1, 2, 3, 4, 5};
  EXPECT_EQ(ab.Subset(keep), a);
  EXPECT_FALSE(a == b);
  Polytope c = a;
  c.AddRow({1, 0, 0}, 1);
  EXPECT_FALSE(a == c);
}

TEST(Obb, FacesCornersContains) {
  const Obb b = Obb::FromYaw({1, 2, 3}, 0.5, {1, 2, 0.5});
  b.Validate();
  const auto faces = b.Faces();
  for (int axis = 0; axis < 3; ++axis) {
    const Halfspace& pos = faces[static_cast<std::size_t>(2 * axis)];
    const Halfspace& neg = faces[static_cast<std::size_t>(2 * axis + 1)];
    EXPECT_NEAR((pos.n - b.rotation.col(axis)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((neg.n + b.rotation.col(axis)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(pos.SignedDistance(b.center), -b.half[axis], 1e-12);
    EXPECT_NEAR(neg.SignedDistance(b.center), -b.half[axis], 1e-12);
  }
  const Polytope p = b.AsPolytope();
  const Aabb bounds = b.Bounds();
  for (const Vec3& c : b.Corners()) {
    EXPECT_TRUE(b.Contains(c, 1e-12));
    EXPECT_TRUE(p.Contains(c, 1e-12));
    EXPECT_TRUE(bounds.Contains(c, 1e-12));
    EXPECT_NEAR(p.MaxViolation(c), 0.0, 1e-12);
  }
  EXPECT_TRUE(b.Contains(b.center));
  EXPECT_FALSE(b.Contains(b.center + 1.01 * b.rotation.col(0)));
  EXPECT_TRUE(b.Contains(b.center + 0.99 * b.rotation.col(0)));
  // Geometry of the OBB: volume of the box.
  const PolytopeGeometry g = ComputeGeometry(p);
  EXPECT_EQ(g.vertices.size(), 8u);
  EXPECT_NEAR(g.volume, 8.0 * 1 * 2 * 0.5, 1e-9);
  EXPECT_NEAR((g.centroid - b.center).norm(), 0.0, 1e-9);
}

TEST(Obb, InflatedAndValidate) {
  const Obb b = Obb::FromYaw({0, 0, 0}, 0.0, {1, 1, 1});
  const Obb inf = b.Inflated(0.25);
  EXPECT_EQ(inf.half, Vec3::Constant(1.25));
  EXPECT_THROW(b.Inflated(-0.1), Error);
  EXPECT_THROW(b.Inflated(kNaN), Error);
  EXPECT_THROW(b.Inflated(kInf), Error);

  Obb bad = b;
  bad.center.x() = kNaN;
  EXPECT_THROW(bad.Validate(), Error);
  bad = b;
  bad.rotation(0, 1) = 0.01;
  EXPECT_THROW(bad.Validate(), Error);
  bad = b;
  bad.half.z() = 0.0;
  EXPECT_THROW(bad.Validate(), Error);
  bad = b;
  bad.half.y() = kInf;
  EXPECT_THROW(bad.Validate(), Error);
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { bad.Validate(); }, "half"));
}

TEST(Geometry, BoxGeometryAndComputeAgree) {
  const Aabb box = Aabb::FromCorners({-1, 0, 2}, {3, 1, 5});
  const Polytope p = Polytope::FromAabb(box);
  for (const PolytopeGeometry& g : {ComputeGeometry(p), BoxGeometry(box)}) {
    ASSERT_EQ(g.vertices.size(), 8u);
    ASSERT_EQ(g.faces.size(), 6u);
    EXPECT_NEAR(g.volume, 4 * 1 * 3, 1e-9);
    EXPECT_NEAR((g.centroid - box.Center()).norm(), 0.0, 1e-12);
    EXPECT_NEAR((g.aabb.lo - box.lo).norm(), 0.0, 1e-12);
    EXPECT_NEAR((g.aabb.hi - box.hi).norm(), 0.0, 1e-12);
    ExpectFacesOriented(g, p);
  }
  const PolytopeGeometry b = BoxGeometry(box);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(b.faces[static_cast<std::size_t>(k)].row, k);
  EXPECT_TRUE(BoxGeometry(Aabb{}).empty());
}

TEST(Geometry, DuplicateAndCoplanarRows) {
  Polytope p = Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 1}));
  p.AddRow({1, 0, 0}, 1);          // Duplicate of row 0.
  p.AddRow({2, 0, 0}, 2);          // Same plane, scaled.
  p.AddRow({1, 1, 0}, 2);          // Touches the edge x = y = 1 only.
  p.AddRow({1, 1, 1}, 3);          // Touches the corner (1,1,1) only.
  p.AddRow({0, 0, 1}, 1 + 1e-12);  // Coplanar within plane_tol.
  const PolytopeGeometry g = ComputeGeometry(p);
  EXPECT_EQ(g.vertices.size(), 8u);
  EXPECT_EQ(g.faces.size(), 6u);
  EXPECT_NEAR(g.volume, 1.0, 1e-12);
  ExpectFacesOriented(g, p);
  const Polytope r = RemoveRedundantRows(p);
  EXPECT_EQ(r, Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 1})));
}

TEST(Geometry, SquarePyramidApex) {
  // Four side faces meet at the apex (0,0,1); the apex is one vertex.
  Polytope p;
  p.AddRow({0, 0, -1}, 0);
  for (int k = 0; k < 4; ++k) {
    const double a = M_PI / 2 * k;
    p.AddRow({std::cos(a), std::sin(a), 1}, 1);
  }
  const PolytopeGeometry g = ComputeGeometry(p);
  EXPECT_EQ(g.vertices.size(), 5u);
  EXPECT_EQ(g.faces.size(), 5u);
  EXPECT_NEAR(g.volume, 4.0 / 3.0, 1e-12);  // Base square of area 4, height 1.
  EXPECT_NEAR(g.centroid.z(), 0.25, 1e-12);
  ExpectFacesOriented(g, p);
}

TEST(Geometry, ThinSliver) {
  Polytope p = Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 1e-6}));
  p.AddRow({1, 1, 0}, 1.5);
  const PolytopeGeometry g = ComputeGeometry(p);
  EXPECT_EQ(g.vertices.size(), 10u);
  EXPECT_NEAR(g.volume, 0.875e-6, 1e-15);
  ExpectFacesOriented(g, p);
}

TEST(Geometry, DegenerateIsEmpty) {
  // The single point (0,0,0).
  Polytope point;
  for (int k = 0; k < 3; ++k) {
    point.AddRow(Vec3::Unit(k), 0);
    point.AddRow(-Vec3::Unit(k), 0);
  }
  EXPECT_TRUE(ComputeGeometry(point).empty());
  // A flat square (z = 0) and a segment.
  Polytope flat = Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 0}));
  EXPECT_TRUE(ComputeGeometry(flat).empty());
  // Thinner than plane_tol.
  Polytope thin = Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 1e-11}));
  EXPECT_TRUE(ComputeGeometry(thin).empty());
  // Truly empty.
  Polytope empty = Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 1}));
  empty.AddRow({1, 0, 0}, -1);
  const PolytopeGeometry g = ComputeGeometry(empty);
  EXPECT_TRUE(g.empty());
  EXPECT_TRUE(g.aabb.IsEmpty());
  EXPECT_EQ(g.volume, 0.0);
  EXPECT_EQ(RemoveRedundantRows(empty), empty);
}

TEST(Geometry, UnboundedThrows) {
  Polytope p;
  p.AddRow({1, 0, 0}, 1);
  p.AddRow({0, 1, 0}, 1);
  p.AddRow({0, 0, 1}, 1);
  EXPECT_THROW(ComputeGeometry(p), Error);
  EXPECT_THROW(ComputeGeometry(Polytope{}), Error);
  // A slab is unbounded too.
  Polytope slab;
  slab.AddRow({0, 0, 1}, 1);
  slab.AddRow({0, 0, -1}, 1);
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { ComputeGeometry(slab); }, "unbounded"));
}

TEST(Geometry, ClipStep) {
  const PolytopeGeometry box = BoxGeometry(Aabb::FromCorners({0, 0, 0}, {1, 1, 1}));
  const PolytopeGeometry g = Clip(box, {Vec3(1, 1, 1).normalized(), std::sqrt(3.0) / 2}, 6);
  EXPECT_EQ(g.faces.size(), 7u);
  EXPECT_EQ(g.vertices.size(), 10u);  // 4 box corners and a hexagonal cut.
  EXPECT_NEAR(g.volume, 0.5, 1e-12);
  EXPECT_EQ(g.faces.back().row, 6);
  EXPECT_EQ(Clip(box, {Vec3::UnitX(), 2.0}, 6).vertices.size(), 8u);  // Not cut.
  EXPECT_TRUE(Clip(box, {Vec3::UnitX(), -1.0}, 6).empty());           // All cut.
}

TEST(Geometry, RandomPolytopesProperties) {
  Rng rng(42);
  for (int trial = 0; trial < 300; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    const Polytope& p = rp.poly;
    const PolytopeGeometry g = ComputeGeometry(p);
    ASSERT_FALSE(g.empty());
    ASSERT_GE(g.vertices.size(), 4u);
    for (const Vec3& v : g.vertices) {
      EXPECT_LE(p.MaxViolation(v), 1e-9);
      int tight = 0;
      for (const Halfspace& h : p.rows()) tight += std::abs(h.SignedDistance(v)) <= 1e-9 ? 1 : 0;
      EXPECT_GE(tight, 3);
    }
    EXPECT_TRUE(p.Contains(g.centroid));
    ExpectFacesOriented(g, p);

    // The irredundant rows give the same geometry.
    const Polytope r = RemoveRedundantRows(p);
    EXPECT_LE(r.size(), p.size());
    const PolytopeGeometry gr = ComputeGeometry(r);
    ASSERT_EQ(gr.vertices.size(), g.vertices.size());
    EXPECT_NEAR(gr.volume, g.volume, 1e-9 * g.volume);
    for (const Vec3& v : gr.vertices) {
      double best = kInf;
      for (const Vec3& w : g.vertices) best = std::min(best, (v - w).norm());
      EXPECT_LE(best, 1e-9);
    }

    // Volume and centroid against a loose Monte-Carlo estimate on a few of them.
    if (trial % 30 == 0) {
      const int n = 20000;
      int in = 0;
      Vec3 sum = Vec3::Zero();
      for (int s = 0; s < n; ++s) {
        const Vec3 x(rng.Uniform(g.aabb.lo.x(), g.aabb.hi.x()),
                     rng.Uniform(g.aabb.lo.y(), g.aabb.hi.y()),
                     rng.Uniform(g.aabb.lo.z(), g.aabb.hi.z()));
        if (p.Contains(x)) {
          ++in;
          sum += x;
        }
      }
      const Vec3 size = g.aabb.Size();
      const double mc = size.prod() * in / n;
      EXPECT_NEAR(mc, g.volume, 0.05 * size.prod() + 0.05 * g.volume);
      EXPECT_NEAR((sum / in - g.centroid).norm(), 0.0, 0.05 * size.norm());
    }
  }
}

}  // namespace
}  // namespace dfsr
