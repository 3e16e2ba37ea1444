// Seidel LP, Chebyshev ball and support function on hand-made cases. Exact-solver comparisons
// on random programs are in tests/cgal/geometry_oracle_test.cpp.
#include "dfsr/geometry/lp.hpp"

#include <gtest/gtest.h>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "random_polytopes.hpp"
#include "support/pinned_door_lps.hpp"

namespace dfsr {
namespace {

LpRow Row(double a0, double a1, double a2, double a3, double b) {
  LpRow r;
  r.a << a0, a1, a2, a3;
  r.b = b;
  return r;
}

LpVec Vec(double a0, double a1 = 0, double a2 = 0, double a3 = 0) { return LpVec(a0, a1, a2, a3); }

// Rows |x_j| <= h for j < dim.
std::vector<LpRow> BoxRows(int dim, double h) {
  std::vector<LpRow> rows;
  for (int j = 0; j < dim; ++j) {
    LpRow r;
    r.a[j] = 1.0;
    r.b = h;
    rows.push_back(r);
    r.a[j] = -1.0;
    rows.push_back(r);
  }
  return rows;
}

TEST(Lp, BoxCornerInEveryDimension) {
  Rng rng(1);
  LpWorkspace ws;
  for (int dim = 1; dim <= 4; ++dim) {
    const auto rows = BoxRows(dim, 2.0);
    const LpVec c(1.0, -2.0, 3.0, -4.0);
    for (int rep = 0; rep < 20; ++rep) {
      const LpResult r = SolveLp(dim, c, rows, rng, ws);
      ASSERT_EQ(r.status, LpStatus::kOptimal);
      double want = 0.0;
      for (int j = 0; j < dim; ++j) {
        EXPECT_NEAR(r.x[j], c[j] > 0 ? -2.0 : 2.0, 1e-12);
        want -= 2.0 * std::abs(c[j]);
      }
      EXPECT_NEAR(r.value, want, 1e-12);
    }
  }
}

TEST(Lp, OneDimensionalInterval) {
  Rng rng(2);
  LpWorkspace ws;
  const std::vector<LpRow> rows = {Row(2, 0, 0, 0, 3), Row(-1, 0, 0, 0, 1), Row(1, 0, 0, 0, 5)};
  LpResult r = SolveLp(1, Vec(-1), rows, rng, ws);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 1.5, 1e-15);
  r = SolveLp(1, Vec(1), rows, rng, ws);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], -1.0, 1e-15);
  // Zero objective: any feasible point (the one nearest the origin).
  r = SolveLp(1, Vec(0), rows, rng, ws);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 0.0, 1e-15);
}

TEST(Lp, Infeasible) {
  Rng rng(3);
  LpWorkspace ws;
  // x >= 1 and x <= -1.
  EXPECT_EQ(
      SolveLp(1, Vec(1), std::vector{Row(-1, 0, 0, 0, -1), Row(1, 0, 0, 0, -1)}, rng, ws).status,
      LpStatus::kInfeasible);
  // Triangle x >= 0, y >= 0, x + y <= -0.1 in 2-D; and the same lifted to 3-D and 4-D.
  const std::vector<LpRow> tri = {Row(-1, 0, 0, 0, 0), Row(0, -1, 0, 0, 0),
                                  Row(std::sqrt(0.5), std::sqrt(0.5), 0, 0, -0.1)};
  for (int dim = 2; dim <= 4; ++dim) {
    for (int rep = 0; rep < 20; ++rep) {
      EXPECT_EQ(SolveLp(dim, Vec(1, 1, 1, 1), tri, rng, ws).status, LpStatus::kInfeasible);
    }
  }
  // Touching within feasibility_tol is feasible: x >= 1, x <= 1 - 1e-12.
  EXPECT_EQ(
      SolveLp(1, Vec(1), std::vector{Row(-1, 0, 0, 0, -1), Row(1, 0, 0, 0, 1 - 1e-12)}, rng, ws)
          .status,
      LpStatus::kOptimal);
}

TEST(Lp, Unbounded) {
  Rng rng(4);
  LpWorkspace ws;
  // min -x s.t. y <= 1.
  LpResult r = SolveLp(2, Vec(-1, 0), std::vector{Row(0, 1, 0, 0, 1)}, rng, ws);
  EXPECT_EQ(r.status, LpStatus::kUnbounded);
  // No rows at all, non-zero objective.
  r = SolveLp(3, Vec(0, 0, 1), std::span<const LpRow>{}, rng, ws);
  EXPECT_EQ(r.status, LpStatus::kUnbounded);
  // min x + y s.t. x - y <= 0, x >= 0 (a cone along +y: bounded below at 0).
  r = SolveLp(2, Vec(1, 1), std::vector{Row(1, -1, 0, 0, 0), Row(-1, 0, 0, 0, 0)}, rng, ws);
  EXPECT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 0.0, 1e-12);
}

TEST(Lp, ObjectiveParallelToAFaceIsOptimal) {
  Rng rng(5);
  LpWorkspace ws;
  // min -y s.t. y <= 1 (and |x| <= 1): a whole edge is optimal, bounded optimum value.
  auto rows = BoxRows(2, 1.0);
  for (int rep = 0; rep < 20; ++rep) {
    LpResult r = SolveLp(2, Vec(0, -1), rows, rng, ws);
    ASSERT_EQ(r.status, LpStatus::kOptimal);
    EXPECT_NEAR(r.value, -1.0, 1e-12);
    EXPECT_LE(std::abs(r.x[0]), 1.0 + 1e-12);
  }
  // min x + y s.t. x + y >= 1 only: an unbounded optimal face, but a bounded value.
  const double s = std::sqrt(0.5);
  LpResult r = SolveLp(2, Vec(1, 1), std::vector{Row(-s, -s, 0, 0, -s)}, rng, ws);
  EXPECT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 1.0, 1e-12);
}

TEST(Lp, DegenerateTiesAndDuplicates) {
  Rng rng(6);
  LpWorkspace ws;
  // Pyramid apex at the origin: many rows through one point, each duplicated; min z.
  std::vector<LpRow> rows;
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * M_PI * k / 8.0;
    const Vec3 n = Vec3(std::cos(a), std::sin(a), -1.0).normalized();
    rows.push_back(Row(n.x(), n.y(), n.z(), 0, 0));
    rows.push_back(Row(n.x(), n.y(), n.z(), 0, 0));
  }
  rows.push_back(Row(0, 0, 1, 0, 1));
  for (int rep = 0; rep < 50; ++rep) {
    LpResult r = SolveLp(3, Vec(0.1, -0.2, 1), rows, rng, ws);
    ASSERT_EQ(r.status, LpStatus::kOptimal);
    EXPECT_NEAR(r.value, 0.0, 1e-12);
    EXPECT_NEAR(r.x.head<3>().norm(), 0.0, 1e-9);
  }
}

TEST(Lp, FourDimensionalSimplex) {
  Rng rng(7);
  LpWorkspace ws;
  // min -(x0 + 2 x1 + 3 x2 + 4 x3) s.t. x >= 0, sum x <= 1: the vertex e3, value -4.
  std::vector<LpRow> rows;
  for (int j = 0; j < 4; ++j) {
    LpRow r;
    r.a[j] = -1.0;
    rows.push_back(r);
  }
  rows.push_back(Row(0.5, 0.5, 0.5, 0.5, 0.5));
  for (int rep = 0; rep < 20; ++rep) {
    LpResult r = SolveLp(4, Vec(-1, -2, -3, -4), rows, rng, ws);
    ASSERT_EQ(r.status, LpStatus::kOptimal);
    EXPECT_NEAR(r.value, -4.0, 1e-12);
    EXPECT_NEAR(r.x[3], 1.0, 1e-12);
  }
}

TEST(Lp, WarmWorkspaceDoesNotReallocate) {
  Rng rng(8);
  LpWorkspace ws;
  const auto rows = BoxRows(4, 1.0);
  SolveLp(4, Vec(1, 1, 1, 1), rows, rng, ws);
  const LpRow* scratch = ws.scratch.data();
  const int* order = ws.order.data();
  for (int rep = 0; rep < 10; ++rep) SolveLp(4, Vec(-1, 1, -1, 1), rows, rng, ws);
  EXPECT_EQ(ws.scratch.data(), scratch);
  EXPECT_EQ(ws.order.data(), order);
}

TEST(Lp, RejectsBadDimension) {
  Rng rng(9);
  LpWorkspace ws;
  EXPECT_THROW(SolveLp(5, Vec(1), std::span<const LpRow>{}, rng, ws), Error);
  EXPECT_THROW(SolveLp(0, Vec(1), std::span<const LpRow>{}, rng, ws), Error);
}

TEST(Chebyshev, BoxCentreAndRadius) {
  Rng rng(10);
  LpWorkspace ws;
  const Polytope box = Polytope::FromAabb(Aabb::FromCorners({-1, 0, 2}, {3, 1, 5}));
  const ChebyshevBall b = Chebyshev(box, rng, ws);
  EXPECT_NEAR(b.radius, 0.5, 1e-12);
  EXPECT_FALSE(b.unbounded);
  EXPECT_NEAR(b.center.y(), 0.5, 1e-12);
  EXPECT_TRUE(box.Contains(b.center));
  EXPECT_LE(box.MaxViolation(b.center), -0.5 + 1e-12);
  // A cube: the centre is unique.
  const ChebyshevBall c =
      Chebyshev(Polytope::FromAabb(Aabb::Centered({1, 2, 3}, {2, 2, 2})), rng, ws);
  EXPECT_NEAR(c.radius, 2.0, 1e-12);
  EXPECT_NEAR((c.center - Vec3(1, 2, 3)).norm(), 0.0, 1e-12);
}

TEST(Chebyshev, SimplexInradius) {
  Rng rng(11);
  LpWorkspace ws;
  Polytope p;
  p.AddRow({-1, 0, 0}, 0);
  p.AddRow({0, -1, 0}, 0);
  p.AddRow({0, 0, -1}, 0);
  p.AddRow({1, 1, 1}, 1);
  const double r = 1.0 / (3.0 + std::sqrt(3.0));
  const ChebyshevBall b = Chebyshev(p, rng, ws);
  EXPECT_NEAR(b.radius, r, 1e-12);
  EXPECT_NEAR((b.center - Vec3::Constant(r)).norm(), 0.0, 1e-10);
}

TEST(Chebyshev, EmptyIntersectionIsNegative) {
  Rng rng(12);
  LpWorkspace ws;
  const Polytope a = Polytope::FromAabb(Aabb::FromCorners({0, 0, 0}, {1, 1, 1}));
  const Polytope b = Polytope::FromAabb(Aabb::FromCorners({2, 0, 0}, {3, 1, 1}));
  const ChebyshevBall ab = ChebyshevOfIntersection(a, b, rng, ws);
  EXPECT_NEAR(ab.radius, -0.5, 1e-12);
  // Touching boxes: radius 0.
  const Polytope t = Polytope::FromAabb(Aabb::FromCorners({1, 0, 0}, {2, 1, 1}));
  EXPECT_NEAR(ChebyshevOfIntersection(a, t, rng, ws).radius, 0.0, 1e-12);
}

TEST(Chebyshev, CapAndUnboundedPolytopes) {
  Rng rng(13);
  LpWorkspace ws;
  Polytope half;
  half.AddRow({0, 0, 1}, 0);
  const ChebyshevBall b = Chebyshev(half, rng, ws, 5.0);
  EXPECT_NEAR(b.radius, 5.0, 1e-12);
  EXPECT_TRUE(half.Contains(b.center));
}

TEST(Chebyshev, OfAnObb) {
  Rng rng(14);
  LpWorkspace ws;
  const Obb box = Obb::FromYaw({1, -2, 0.5}, 0.7, {0.4, 1.0, 2.0});
  const ChebyshevBall b = Chebyshev(box.AsPolytope(), rng, ws);
  EXPECT_NEAR(b.radius, 0.4, 1e-12);
}

TEST(MaximizeOver, SupportOfABox) {
  Rng rng(15);
  LpWorkspace ws;
  const Polytope box = Polytope::FromAabb(Aabb::FromCorners({-1, -2, -3}, {1, 2, 3}));
  const LpResult r = MaximizeOver(box, {1, 1, 1}, rng, ws);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.value, 6.0, 1e-12);
  EXPECT_NEAR((r.x.head<3>() - Vec3(1, 2, 3)).norm(), 0.0, 1e-12);
  Polytope empty = box;
  empty.AddRow({1, 0, 0}, -5);
  EXPECT_EQ(MaximizeOver(empty, {1, 0, 0}, rng, ws).status, LpStatus::kInfeasible);
  Polytope open;
  open.AddRow({1, 0, 0}, 1);
  EXPECT_EQ(MaximizeOver(open, {0, 1, 0}, rng, ws).status, LpStatus::kUnbounded);
}

// Regression: the door LP of two leaves from an oracle test. With a variable box of 1e6 and a
// tolerance of 1e-10, 43 of 20000 random orders reported it infeasible (the box's rounding in
// projected rows exceeded the tolerance). Every order must find the same radius.
TEST(Lp, DoorLpIsFeasibleInEveryOrder) {
  const double a_rows[][4] = {
      {0, -0.8574929257125441, 0.51449575542752657, -2.1608821727956111},
      {-1, -0, -0, -0.40000000000000013},
      {0, 0, 1, 3},
      {0.30151134457776307, -0.30151134457776507, -0.90453403373329055, -2.1105794120443528},
      {0.3162277660168375, 0, -0.94868329805051388, -0.69570108523704455},
      {0.57735026918962407, -0.57735026918962795, -0.5773502691896254, -2.5403411844343662},
      {0.70710678118654668, 0, -0.70710678118654835, 0.28284271247461618},
      {0.70710678118654524, -0.7071067811865499, 0, -1.9798989873223489},
      {1, 0, 0, 2},
      {-0.56225353023174907, -0.72289739601224923, 0.4016096644512494, -2.682752558534347},
      {-0.4146154399324441, 0.90999672360378625, 0, 3.8247911465567888}};
  const double b_rows[][4] = {
      {-1, -0, -0, -0},
      {0, 1, 0, 4.4000000000000004},
      {0, 0, 1, 3},
      {0, -0.70710678118654746, -0.70710678118654746, -3.2526911934581189},
      {0, -0.85749292571254432, -0.51449575542752624, -3.2927728347361698},
      {0.94345635304972653, -0.10482848367219193, -0.31448545101657532, -0.10482848367219169},
      {0.94868329805051388, 0, -0.31622776601683777, 0.18973665961010316},
      {0, -0.98058067569092011, -0.19611613513818418, -2.8632955730174876},
      {0.98787833990721308, -0.10976425998969044, -0.10976425998969044, 0.39515133596288476},
      {0.9938837346736189, 0, -0.11043152607484663, 0.70676176687901759},
      {0, -1, 0, -2.4000000000000004},
      {0.9938837346736189, -0.11043152607484663, 0, 0.68467546166404825},
      {1, 0, 0, 1},
      {-0, -0, -1, -1.8223041560349125}};
  Polytope a, b;
  for (const auto& r : a_rows) a.AddRow(Vec3(r[0], r[1], r[2]), r[3]);
  for (const auto& r : b_rows) b.AddRow(Vec3(r[0], r[1], r[2]), r[3]);
  LpWorkspace ws;
  int bad = 0;
  for (std::uint64_t seed = 0; seed < 20000; ++seed) {
    Rng rng(seed);
    const ChebyshevBall ball = ChebyshevOfIntersection(a, b, rng, ws);
    if (std::abs(ball.radius - 0.0870139) > 1e-6) ++bad;
  }
  EXPECT_EQ(bad, 0);
}

// Regression: the door LP of leaves 2676 (a root) and 2879 of cluster_paper under `faithful`
// after event 1175 (`dfsr run --scenario cluster_paper --config faithful`; rows bit for bit).
// CGAL's exact LP gives the largest ball radius 0.18444998387362324 m; Seidel's method alone
// (faithful's door LP, active_set_lp off) ended at -0.609 m in 60 of 20000 random orders, so
// the pair lost its edge: cancellation noise in a projected objective (~1e-12) was taken for a
// direction and drove the subproblem to the variable box (kZeroObjective, lp.cpp).
TEST(Lp, SeidelDoorLpWithNoiseInTheProjectedObjective) {
  const double a_rows[][4] = {
      {-0x1.02701e6a4296fp-7, 0x1.fffbec631ec2ep-1, 0x1.5910f89e1f69cp-52, 0x1.2a616264d12d2p+5},
      {-0x1.c42a694bebbep-50, 0x1p+0, 0x1.2ba3d62a66e49p-52, 0x1.2ccccccccccc5p+5},
      {-0x1.84aa6cd52594fp-1, -0x1.4d4a855cf1fa1p-1, -0x1.e5c4f41ab465fp-41, -0x1.a4545fab6b38cp+5},
      {-0x1.4b5b51861d99cp-1, -0x1.8650f1e4727acp-1, -0x1.51456a1a0d999p-35, -0x1.a28d17147ae8dp+5},
      {-0x1.4b5b51861d99cp-1, -0x1.8650f1e4727acp-1, 0x1.b717772ba76c6p-54, -0x1.a28d171477387p+5},
      {0x1.fbe2ed34301f4p-1, 0x1.031636c1eb656p-3, -0x1.1e517645a0a79p-33, 0x1.5f17f827d0b83p+5},
      {0x1.fbe2ed34301f4p-1, 0x1.031636c1eb656p-3, -0x1.29186d2873a8ap-53, 0x1.5f17f827dd3fp+5},
      {0x1p+0, -0x1.4bec72943a649p-49, -0x1.537fe24cbbfa9p-33, 0x1.3cccccccbdf1ap+5},
      {0x1p+0, -0x1.4be744d605952p-49, -0x1.3d84abccf59d5p-53, 0x1.3ccccccccccc1p+5},
      {0x1.a47460924a69ap-2, -0x1.d2d97ab9e6605p-1, -0x1.9e054cf26aeacp-52, -0x1.07720f72b71fbp+4},
      {-0x1.80cefe6830b54p-1, -0x1.49fbc5c466315p-1, 0x1.1fd014b3bf546p-3, -0x1.9be2cf3a18cd8p+5},
      {0x0p+0, 0x0p+0, 0x1p+0, 0x1.4p+2},
      {-0x0p+0, -0x0p+0, -0x1p+0, -0x1.3333333333334p-1}};
  const double b_rows[][4] = {
      {-0x1.eb09cadf5a2f8p-6, -0x1.ffad3dc79a888p-1, -0x1.38a80170d2682p-6, -0x1.33534fb7c7271p+5},
      {-0x1.b4517845237bcp-50, -0x1.ffde78507d778p-1, -0x1.7291abaa30b4cp-6, -0x1.29d97d1bcf39p+5},
      {-0x1.1531d4323386bp-5, -0x1.ffb4f147dded3p-1, -0x1.c68bb8bc13343p-54, -0x1.344fc76cbe515p+5},
      {-0x1.40c661c8ac351p-50, -0x1p+0, 0x1.19666259baaecp-52, -0x1.29999999999ap+5},
      {0x1.d6628a2a25831p-1, -0x1.588fe284b661ep-3, -0x1.6dd9feeda21b7p-2, 0x1.f3a82c9de628p+4},
      {-0x1.48f669f5278c2p-1, 0x1.884e1881340f6p-1, -0x1.3bfc499397787p-7, 0x1.7ecb7ed47e167p+2},
      {-0x1.497b5cd070f21p-1, 0x1.87e66ce09b1f6p-1, -0x1.a8c655766a906p-53, 0x1.7b1cf62aecfa3p+2},
      {-0x1p+0, -0x0p+0, -0x0p+0, -0x1.38p+5},
      {0x0p+0, 0x1p+0, 0x0p+0, 0x1.4b33333333334p+5},
      {0x0p+0, 0x0p+0, 0x1p+0, 0x1.ccccccccccccdp+1},
      {-0x0p+0, -0x0p+0, -0x1p+0, -0x0p+0},
      {0x1.fd4cff2245b61p-1, 0x1.a409510eb3d35p-4, 0x1.1e5e87e5ee01bp-53, 0x1.698e6172ab9ccp+5}};
  std::vector<Halfspace> rows;
  auto add = [&rows](const double r[4]) {
    Halfspace h;
    h.n = Vec3(r[0], r[1], r[2]);
    h.d = r[3];
    rows.push_back(h);
  };
  for (const auto& r : a_rows) add(r);
  for (const auto& r : b_rows) add(r);
  LpWorkspace ws;
  int bad = 0;
  for (std::uint64_t seed = 0; seed < 20000; ++seed) {
    Rng rng(seed);
    const ChebyshevBall ball =
        ChebyshevOfHalfspaces(rows, rng, ws, 1e3, Vec3::Zero(), LpMethod::kSeidel);
    if (!(std::abs(ball.radius - 0.18444998387362324) <= 1e-9)) ++bad;
  }
  EXPECT_EQ(bad, 0);
}

// A random LP in 1-4 variables with a strictly feasible point `centre` (up to max_rows - 1
// unit rows at offsets 0-3 from it): with `degenerate`, every third row passes through the
// centre and every fifth is duplicated; with `zero_a_cost`, one cost component is 0.
struct LpAroundAPoint {
  int dim = 0;
  LpVec centre = LpVec::Zero(), c = LpVec::Zero();
  std::vector<LpRow> rows;
};
LpAroundAPoint DrawLpAroundAPoint(Rng& rng, int max_rows, bool degenerate, bool zero_a_cost) {
  LpAroundAPoint lp;
  lp.dim = 1 + static_cast<int>(rng.Below(4));
  const int m = static_cast<int>(rng.Below(static_cast<std::uint64_t>(max_rows)));
  for (int j = 0; j < lp.dim; ++j) {
    lp.centre[j] = rng.Uniform(-5, 5);
    lp.c[j] = rng.Uniform(-1, 1);
  }
  if (zero_a_cost) lp.c[static_cast<int>(rng.Below(static_cast<std::uint64_t>(lp.dim)))] = 0.0;
  for (int i = 0; i < m; ++i) {
    LpRow r;
    for (int j = 0; j < lp.dim; ++j) r.a[j] = rng.Uniform(-1, 1);
    if (r.a.norm() < 1e-3) continue;
    r.a /= r.a.norm();
    r.b = r.a.dot(lp.centre) + (degenerate && i % 3 == 0 ? 0.0 : rng.Uniform(0.0, 3.0));
    lp.rows.push_back(r);
    if (degenerate && i % 5 == 0) lp.rows.push_back(r);
  }
  return lp;
}

// The active-set method against Seidel's on random LPs in every dimension with a feasible
// start: the same optimal value (optima may differ where they are not unique).
TEST(LpFrom, AgreesWithSeidelOnRandomLps) {
  Rng rng(7);
  LpWorkspace ws, ws2;
  int compared = 0, gave_up = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const auto [dim, centre, c, rows] = DrawLpAroundAPoint(rng, 40, true, trial % 7 == 0);
    Rng order(static_cast<std::uint64_t>(trial));
    const LpResult seidel = SolveLp(dim, c, rows, order, ws);
    const LpResult from = SolveLpFrom(dim, c, rows, centre, ws2);
    ASSERT_NE(from.status, LpStatus::kInfeasible) << "trial " << trial << ": the start is feasible";
    if (from.status == LpStatus::kGaveUp) {  // Its callers then use Seidel's method.
      ++gave_up;
      continue;
    }
    ASSERT_EQ(seidel.status == LpStatus::kUnbounded, from.status == LpStatus::kUnbounded)
        << "trial " << trial;
    EXPECT_NEAR(seidel.value, from.value, 1e-7 * (1.0 + std::abs(seidel.value)))
        << "trial " << trial;
    for (const LpRow& r : rows) ASSERT_LE(r.a.dot(from.x) - r.b, 1e-8) << "trial " << trial;
    ++compared;
  }
  EXPECT_EQ(compared + gave_up, 4000);
  EXPECT_LT(gave_up, 40) << "the active-set method should rarely need the fallback";
}

// The active-set method tests the variable box's rows (+-x_j <= bound) without dot products
// (their a·p and a·x are +-p_j and +-x_j exactly). The same box given also as ordinary rows
// (before the method's own box rows, so they win every tie) goes through the dot products: the
// end point must be the same bit for bit, on random LPs whose optimum is often on the box.
TEST(LpFrom, BoxRowsWithoutDotProductsAsOrdinaryRows) {
  Rng rng(11);
  LpWorkspace ws, ws2;
  LpOptions options;
  options.bound = 8.0;  // Small: the optimum lies on the box in many trials.
  int on_box = 0, compared = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const auto [dim, centre, c, rows] = DrawLpAroundAPoint(rng, 12, false, false);
    std::vector<LpRow> with_box = rows;
    for (const LpRow& r : BoxRows(dim, options.bound)) with_box.push_back(r);
    const LpResult plain = SolveLpFrom(dim, c, rows, centre, ws, options);
    const LpResult boxed = SolveLpFrom(dim, c, with_box, centre, ws2, options);
    ASSERT_EQ(plain.status, boxed.status) << "trial " << trial;
    if (plain.status == LpStatus::kGaveUp) continue;
    ASSERT_EQ(std::memcmp(plain.x.data(), boxed.x.data(), sizeof(double) * kLpMaxDim), 0)
        << "trial " << trial << ": " << plain.x.transpose() << " vs " << boxed.x.transpose();
    on_box += plain.status == LpStatus::kUnbounded;
    ++compared;
  }
  EXPECT_GT(compared, 3900);
  EXPECT_GT(on_box, 1000) << "the box should bind in many trials";
}

TEST(LpFrom, RejectsAnInfeasibleStart) {
  LpWorkspace ws;
  const std::vector<LpRow> rows = {Row(1, 0, 0, 0, 1)};
  EXPECT_THROW(SolveLpFrom(1, Vec(1), rows, Vec(2), ws), Error);
  EXPECT_THROW(SolveLpFrom(5, Vec(1), rows, Vec(0), ws), Error);
}

// Chebyshev balls through the active-set path against Seidel's on random polytopes and on
// highly degenerate ones (a cube: the ball touches six faces; duplicated rows).
TEST(LpFrom, ChebyshevMatchesSeidel) {
  Rng rng(11);
  LpWorkspace ws;
  for (int trial = 0; trial < 2000; ++trial) {
    testing::RandomPolytope rp = testing::MakeRandomPolytope(rng, static_cast<int>(rng.Below(30)));
    if (trial % 5 == 0) {
      rp.poly = Polytope::FromAabb(Aabb::Centered(rp.interior, Vec3::Constant(1.0)));
      rp.poly.AddUnitRow(rp.poly.row(0));
    }
    // Seidel's answer: the same staged rows, solved by SolveLp directly.
    std::vector<LpRow> rows;
    for (const Halfspace& h : rp.poly.rows())
      rows.push_back(Row(h.n.x(), h.n.y(), h.n.z(), 1, h.d));
    rows.push_back(Row(0, 0, 0, 1, 1e3));
    Rng order(static_cast<std::uint64_t>(trial));
    const LpResult seidel = SolveLp(4, Vec(0, 0, 0, -1), rows, order, ws);
    const Vec3 hint(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-20, 20));
    const ChebyshevBall ball = ChebyshevOfHalfspaces(rp.poly.rows(), order, ws, 1e3, hint);
    ASSERT_NEAR(ball.radius, seidel.x[3], 1e-9) << "trial " << trial;
    for (const Halfspace& h : rp.poly.rows())
      ASSERT_LE(h.SignedDistance(ball.center) + ball.radius, 1e-9) << "trial " << trial;
  }
}

// A warm start (the door builder's warm_door_lps): from the optimal rows of the same LP it
// ends there at once; from the optimal rows of a shifted copy (a cut plane moved) and from
// wrong or infeasible guesses it still reaches the cold start's radius.
TEST(LpFrom, ChebyshevWarmStartReachesTheOptimum) {
  Rng rng(23);
  LpWorkspace ws;
  int same_rows = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    testing::RandomPolytope rp =
        testing::MakeRandomPolytope(rng, 4 + static_cast<int>(rng.Below(26)));
    std::vector<Halfspace> rows(rp.poly.rows().begin(), rp.poly.rows().end());
    Rng order(static_cast<std::uint64_t>(trial));
    LpBasis cold_basis;
    const ChebyshevBall cold =
        ChebyshevOfHalfspaces(rows, nullptr, cold_basis, order, ws, 1e3, rp.interior);
    ASSERT_GT(cold_basis.count, 0) << "trial " << trial;
    LpBasis again;
    const ChebyshevBall warm =
        ChebyshevOfHalfspaces(rows, &cold_basis, again, order, ws, 1e3, rp.interior);
    ASSERT_NEAR(warm.radius, cold.radius, 1e-12) << "trial " << trial;
    ASSERT_EQ(again.count, cold_basis.count) << "trial " << trial;
    ASSERT_EQ(again.rows, cold_basis.rows) << "trial " << trial;
    // Move one row a little (a cut plane of a box that moved), then guess the old rows.
    std::vector<Halfspace> moved = rows;
    moved[rng.Below(moved.size())].d += rng.Uniform(-0.05, 0.05);
    LpBasis b1, b2;
    const ChebyshevBall cold_moved =
        ChebyshevOfHalfspaces(moved, nullptr, b1, order, ws, 1e3, rp.interior);
    const ChebyshevBall warm_moved =
        ChebyshevOfHalfspaces(moved, &cold_basis, b2, order, ws, 1e3, rp.interior);
    ASSERT_NEAR(warm_moved.radius, cold_moved.radius, 1e-9) << "trial " << trial;
    for (const Halfspace& h : moved)
      ASSERT_LE(h.SignedDistance(warm_moved.center) + warm_moved.radius, 1e-9) << "trial " << trial;
    same_rows += b2.rows == cold_basis.rows ? 1 : 0;
    // A wrong guess: the first rows, whatever their vertex.
    LpBasis wrong;
    wrong.count = std::min<int>(4, static_cast<int>(rows.size()));
    for (int u = 0; u < wrong.count; ++u) wrong.rows[static_cast<std::size_t>(u)] = u;
    wrong.point = LpVec(rp.interior.x(), rp.interior.y(), rp.interior.z(), 0.0);
    LpBasis b3;
    const ChebyshevBall guessed =
        ChebyshevOfHalfspaces(rows, &wrong, b3, order, ws, 1e3, rp.interior);
    ASSERT_NEAR(guessed.radius, cold.radius, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(same_rows, 1000) << "a small move should mostly keep the optimal rows";
}

// The kernel's Chebyshev LP reaches the exact radius (pinned from CGAL) to its accuracy.
void ExpectExactRadii(const std::vector<testing::PinnedDoorLp>& cases) {
  LpWorkspace ws;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Rng rng(1);
    const ChebyshevBall ball = ChebyshevOfHalfspaces(cases[i].rows, rng, ws, 1e3, cases[i].hint);
    EXPECT_NEAR(ball.radius, cases[i].radius, 1e-9) << "case " << i;
  }
}

// The active-set method alone on a pinned door LP (the Chebyshev LP as ChebyshevOfHalfspaces
// stages it, from the same start): its status, which is kGaveUp where Seidel's method answers.
LpStatus ActiveSetStatus(const testing::PinnedDoorLp& p, int max_pivots = 0) {
  constexpr double kCap = 1e3;
  std::vector<LpRow> rows;
  for (const Halfspace& h : p.rows) {
    LpRow r;
    r.a << h.n.x(), h.n.y(), h.n.z(), 1.0;
    r.b = h.d;
    rows.push_back(r);
  }
  rows.push_back(Row(0, 0, 0, 1, kCap));
  LpVec start(p.hint.x(), p.hint.y(), p.hint.z(), kCap);
  for (const LpRow& r : rows) start[3] = std::min(start[3], r.b - r.a.head<3>().dot(p.hint));
  LpWorkspace ws;
  return SolveLpFrom(4, Vec(0, 0, 0, -1), rows, start, ws, {}, max_pivots).status;
}

// Regression: door LPs of the real scan with IRIS roots where the active-set method stopped
// at a rank-deficient working set and reported a smaller ball than the optimum (the graph
// oracle caught it when doors began to be reused). Each must reach CGAL's exact radius.
TEST(LpFrom, DoorLpsWithADependentWorkingSet) {
  const std::vector<testing::PinnedDoorLp> cases = testing::DependentWorkingSetDoorLps();
  ExpectExactRadii(cases);
  // Cases 0 and 2 end on a dependent working set: the method gives up, Seidel's answers.
  EXPECT_EQ(ActiveSetStatus(cases[0]), LpStatus::kGaveUp);
  EXPECT_EQ(ActiveSetStatus(cases[1]), LpStatus::kOptimal);
  EXPECT_EQ(ActiveSetStatus(cases[2]), LpStatus::kGaveUp);
  EXPECT_EQ(ActiveSetStatus(cases[1], 1), LpStatus::kGaveUp) << "the pivot limit";
}

// Door LPs of two IRIS roots of the real scan: a thin wedge of nearly parallel rows makes the
// projected gradient rounding noise (|p| ~ 2e-10), and stepping along it lowered the radius by
// 1.6e-7 and 1.3e-7 (the pinned radii are CGAL's exact ones).
TEST(LpFrom, DoorLpsOnAThinWedge) {
  const std::vector<testing::PinnedDoorLp> cases = testing::ThinWedgeDoorLps();
  ExpectExactRadii(cases);
  // Stationary on the wedge: the active-set method itself answers.
  for (const testing::PinnedDoorLp& c : cases) EXPECT_EQ(ActiveSetStatus(c), LpStatus::kOptimal);
}

// Regression: a door LP of two cluster_paper roots where long steps left x off two working
// rows by rounding (3.7e-7 m); stationary with multipliers >= 0 it was accepted 2.1e-7 short
// of the optimum. The duality gap on the working rows now refuses it: the method gives up
// and Seidel's answers, to the exact radius.
TEST(LpFrom, DoorLpsWithADriftedWorkingSet) {
  const std::vector<testing::PinnedDoorLp> cases = testing::DriftedWorkingSetDoorLps();
  ExpectExactRadii(cases);
  for (const testing::PinnedDoorLp& c : cases) EXPECT_EQ(ActiveSetStatus(c), LpStatus::kGaveUp);
}

}  // namespace
}  // namespace dfsr

namespace dfsr {
namespace {

// SolveLinear4 repeats Eigen's partialPivLu().solve() step for step: the same bits on random
// systems, on the door LPs' kind (unit normals and a 1 column, identity rows as padding) and on
// small-integer ones (ties between pivot candidates, exact zeros).
TEST(SolveLinear4, BitForBitEigensPartialPivLu) {
  Rng rng(20261224);
  auto same_bits = [](const LpVec& x, const LpVec& y) {
    return std::memcmp(x.data(), y.data(), sizeof(double) * kLpMaxDim) == 0;
  };
  int compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix4d a = Eigen::Matrix4d::Identity();
    LpVec b;
    const int kind = trial % 4;
    const int rows = kind == 2 ? 1 + static_cast<int>(rng.Below(4)) : 4;
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < 4; ++j)
        a(i, j) = kind == 3 ? static_cast<double>(static_cast<int>(rng.Below(5)) - 2)
                            : rng.Uniform(-1.0, 1.0);
    if (kind == 1 || kind == 2)
      for (int i = 0; i < rows; ++i) {  // Chebyshev rows: (unit normal, 1).
        Vec3 n(a(i, 0), a(i, 1), a(i, 2));
        if (n.norm() < 1e-3) n = Vec3::UnitX();
        n.normalize();
        a.row(i) << n.x(), n.y(), n.z(), 1.0;
      }
    for (int i = 0; i < 4; ++i) b[i] = rng.Uniform(-10.0, 10.0);
    const LpVec eigen = a.partialPivLu().solve(b);
    const LpVec ours = SolveLinear4(a, b);
    if (!eigen.allFinite()) {  // Singular: both non-finite, the bits of NaNs aside.
      EXPECT_FALSE(ours.allFinite()) << a;
      continue;
    }
    ++compared;
    ASSERT_TRUE(same_bits(eigen, ours))
        << "trial " << trial << "\n"
        << a << "\nEigen " << eigen.transpose() << "\nours  " << ours.transpose();
  }
  EXPECT_GT(compared, 15000);
}

}  // namespace
}  // namespace dfsr
