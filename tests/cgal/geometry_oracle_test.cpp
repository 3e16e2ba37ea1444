// Native kernel geometry and LP against CGAL's exact references: vertex sets, volumes, LP
// optima and statuses, Chebyshev radii, on random and hand-built degenerate inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "../random_polytopes.hpp"
#include "dfsr/geometry/lp.hpp"
#include "dfsr/geometry/obb.hpp"
#include "dfsr/geometry/polytope_geometry.hpp"
#include "dfsr/variants/cgal_reference.hpp"

namespace dfsr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kVertexTol = 1e-7;  // m
constexpr double kVolumeTol = 1e-7;  // relative
constexpr double kLpTol = 1e-7;      // relative to max(1, |value|)

double NearestDistance(const Vec3& v, const std::vector<Vec3>& set) {
  double best = kInf;
  for (const Vec3& w : set) best = std::min(best, (v - w).norm());
  return best;
}

// Native and CGAL vertex sets agree (each vertex of one within kVertexTol of the other), and
// so do the volumes.
void ExpectSameGeometry(const PolytopeGeometry& g, const Polytope& p, const Vec3& interior,
                        const std::string& what) {
  const std::vector<Vec3> ref = cgal::CgalVertices(p, interior);
  ASSERT_FALSE(g.empty()) << what;
  for (const Vec3& v : g.vertices) {
    ASSERT_LE(NearestDistance(v, ref), kVertexTol) << what << ": native vertex " << v.transpose();
  }
  for (const Vec3& v : ref) {
    ASSERT_LE(NearestDistance(v, g.vertices), kVertexTol)
        << what << ": CGAL vertex " << v.transpose();
  }
  const double vol = cgal::CgalVolume(p, interior);
  ASSERT_NEAR(g.volume, vol, kVolumeTol * vol) << what;
}

void ExpectSameGeometry(const Polytope& p, const Vec3& interior, const std::string& what) {
  ExpectSameGeometry(ComputeGeometry(p), p, interior, what);
}

TEST(GeometryOracle, RandomPolytopes) {
  Rng rng(2024);
  for (int trial = 0; trial < 3000; ++trial) {
    const int extra = static_cast<int>(rng.Below(35));  // 4..40 rows in all.
    const auto rp = testing::MakeRandomPolytope(rng, extra);
    ExpectSameGeometry(rp.poly, rp.interior, "random polytope " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
}

// A decomposition's pieces, P ∩ {outside face k} of a box that meets P, clipped together from
// P's geometry (ClipEach, as the roadmap makes them): each against CGAL's polytope of P's rows
// and the cut; an empty piece has no vertex of P more than 1e-9 m beyond the cut's plane.
TEST(GeometryOracle, DecompositionPieces) {
  Rng rng(77);
  std::vector<PolytopeGeometry> pieces;
  for (int trial = 0; trial < 600; ++trial) {
    const auto rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    const Polytope p = RemoveRedundantRows(rp.poly);
    const PolytopeGeometry g = ComputeGeometry(p);
    const Vec3 c = g.centroid + 0.5 * g.radius * testing::RandomUnit(rng) * rng.Uniform(0, 1);
    const Obb box{c, testing::RandomRotation(rng),
                  Vec3(rng.Uniform(0.05, 2), rng.Uniform(0.05, 2), rng.Uniform(0.05, 2))};
    std::vector<Halfspace> cuts;
    for (const Halfspace& f : box.Faces()) cuts.push_back(f.Flipped());
    ClipEach(g, p.rows(), cuts, static_cast<int>(p.size()), pieces);
    ASSERT_EQ(pieces.size(), cuts.size());
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      const std::string what = "trial " + std::to_string(trial) + " face " + std::to_string(k);
      if (pieces[k].empty()) {
        for (const Vec3& v : g.vertices) ASSERT_GE(cuts[k].SignedDistance(v), -1e-9) << what;
        continue;
      }
      Polytope q = p;
      q.AddUnitRow(cuts[k]);
      ExpectSameGeometry(pieces[k], q, pieces[k].centroid, what);
      if (HasFatalFailure()) return;
    }
  }
}

TEST(GeometryOracle, DegeneratePolytopes) {
  // Square pyramid: 4 side faces meet at the apex.
  Polytope pyramid;
  pyramid.AddRow({0, 0, -1}, 0);
  for (int k = 0; k < 4; ++k) {
    const double a = M_PI / 2 * k;
    pyramid.AddRow({std::cos(a), std::sin(a), 1}, 1);
  }
  ExpectSameGeometry(pyramid, {0, 0, 0.3}, "square pyramid");

  // Cone of 16 rows through one apex, each twice, plus a base and its duplicate.
  Polytope cone;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16 + 0.1;
    const Vec3 n(std::cos(a), std::sin(a), 0.7);
    cone.AddRow(n, n.dot(Vec3(1, 2, 3)));
    cone.AddRow(2 * n, 2 * n.dot(Vec3(1, 2, 3)));
  }
  cone.AddRow({0, 0, -1}, -1);
  cone.AddRow({0, 0, -1}, -1);
  ExpectSameGeometry(cone, {1, 2, 2}, "cone");

  // A cube with each face duplicated and 3 extra rows through each corner (coplanar with none).
  Polytope cube = Polytope::FromAabb(Aabb::FromCorners({-1, -1, -1}, {1, 1, 1}));
  cube = Polytope::Intersection(cube, cube);
  for (int c = 0; c < 8; ++c) {
    const Vec3 s((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
    cube.AddRow(s, 3);  // Touches the corner s only.
  }
  ExpectSameGeometry(cube, {0.1, 0.2, 0.3}, "cube with touching rows");

  // Near-parallel faces: the top face split into two rows 1e-7 rad apart.
  Polytope nearpar = Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 1}));
  nearpar.AddRow({1e-7, 0, 1}, 1);
  nearpar.AddRow({-1e-7, 0, 1}, 1 - 1e-7);
  ExpectSameGeometry(nearpar, {0.5, 0.5, 0.5}, "near-parallel");

  // Thin slivers: thickness 1e-6, cut obliquely.
  Rng rng(5);
  for (int k = 0; k < 50; ++k) {
    const Vec3 n = testing::RandomUnit(rng);
    Polytope sliver;
    sliver.AddRow(n, 1e-6);
    sliver.AddRow(-n, 0);
    const Mat3 r = testing::RandomRotation(rng);
    for (int j = 0; j < 6; ++j) {
      const Vec3 m = r.col(j / 2) * (j % 2 == 0 ? 1.0 : -1.0);
      sliver.AddRow(m, rng.Uniform(0.5, 2));
    }
    ExpectSameGeometry(sliver, 0.5e-6 * n, "sliver " + std::to_string(k));
    if (HasFatalFailure()) return;
  }
}

// Random LP rows in dimension dim around point p. kind 0: random normals (often bounded),
// kind 1: normals in a half-cone (unbounded for c along the cone), kind 2: also a far row
// that cuts the feasible set away (usually infeasible).
std::vector<LpRow> RandomLp(Rng& rng, int dim, int m, int kind, LpVec* c) {
  LpVec p = LpVec::Zero(), u = LpVec::Zero();
  for (int j = 0; j < dim; ++j) {
    p[j] = rng.Uniform(-3, 3);
    u[j] = rng.Uniform(-1, 1);
  }
  u.head(dim).normalize();
  auto unit = [&]() {
    for (;;) {
      LpVec a = LpVec::Zero();
      for (int j = 0; j < dim; ++j) a[j] = rng.Uniform(-1, 1);
      const double n = a.head(dim).norm();
      if (n > 0.1 && n <= 1.0) return LpVec(a / n);
    }
  };
  std::vector<LpRow> rows;
  for (int i = 0; i < m; ++i) {
    LpVec a = unit();
    if (kind == 1 && a.dot(u) < 0.2) a = (a + 1.2 * u).normalized();
    LpRow r;
    r.a = a;
    // A tenth of the rows pass through p: ties at a degenerate vertex. Their normals share the
    // half-space a·u > 0, so that they leave a cone with interior at p (not just the point p,
    // which rounding of b would make exactly infeasible or not, at random).
    const bool through = rng.Below(10) == 0 && a.dot(u) > 0.2;
    r.b = a.dot(p) + (through ? 0.0 : rng.Uniform(0.1, 2));
    rows.push_back(r);
  }
  if (kind == 2) {
    LpRow r;
    r.a = -u;
    r.b = -(u.dot(p) + 50.0);
    rows.push_back(r);
  }
  *c = unit();
  if (kind == 1) *c = (*c + 2.0 * u).normalized();
  return rows;
}

TEST(LpOracle, RandomPrograms) {
  Rng rng(77);
  LpWorkspace ws;
  int counts[3] = {0, 0, 0};
  for (int trial = 0; trial < 5000; ++trial) {
    const int dim = 2 + static_cast<int>(rng.Below(3));
    const int m = 5 + static_cast<int>(rng.Below(56));
    const int kind = static_cast<int>(rng.Below(3));
    LpVec c;
    const std::vector<LpRow> rows = RandomLp(rng, dim, m, kind, &c);
    const cgal::CgalLpResult ref = cgal::CgalLpMinimum(dim, c, rows, kInf);
    const LpResult got = SolveLp(dim, c, rows, rng, ws);
    ++counts[static_cast<int>(ref.status)];
    ASSERT_EQ(static_cast<int>(got.status), static_cast<int>(ref.status))
        << "trial " << trial << " dim " << dim << " m " << m << " kind " << kind;
    if (ref.status == LpStatus::kOptimal) {
      ASSERT_NEAR(got.value, ref.value, kLpTol * std::max(1.0, std::abs(ref.value)))
          << "trial " << trial;
      for (const LpRow& r : rows) {
        ASSERT_LE(r.a.head(dim).dot(got.x.head(dim)) - r.b, 1e-9) << "trial " << trial;
      }
    }
  }
  // The generator produced every status.
  EXPECT_GT(counts[0], 500);
  EXPECT_GT(counts[1], 500);
  EXPECT_GT(counts[2], 500);
}

TEST(LpOracle, ChebyshevRadius) {
  Rng rng(99);
  LpWorkspace ws;
  const double cap = 1e3;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto a = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(25)));
    const auto b = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(25)));
    // A single polytope, or the (possibly empty) intersection of two.
    const bool pair = trial % 2 == 1;
    const ChebyshevBall ball = pair ? ChebyshevOfIntersection(a.poly, b.poly, rng, ws, cap)
                                    : Chebyshev(a.poly, rng, ws, cap);
    std::vector<LpRow> rows;
    for (const Polytope* p : {&a.poly, &b.poly}) {
      if (p == &b.poly && !pair) break;
      for (const Halfspace& h : p->rows()) {
        LpRow r;
        r.a << h.n, 1.0;
        r.b = h.d;
        rows.push_back(r);
      }
    }
    LpRow top;
    top.a << 0, 0, 0, 1;
    top.b = cap;
    rows.push_back(top);
    const cgal::CgalLpResult ref = cgal::CgalLpMinimum(4, LpVec(0, 0, 0, -1), rows, kInf);
    ASSERT_EQ(ref.status, LpStatus::kOptimal);
    ASSERT_NEAR(ball.radius, -ref.value, kLpTol * std::max(1.0, std::abs(ref.value)))
        << "trial " << trial;
    ASSERT_FALSE(ball.unbounded);
  }
}

}  // namespace
}  // namespace dfsr
