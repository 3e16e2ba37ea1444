// Seidel LP, Chebyshev ball and support function on hand-made cases. Exact-solver comparisons
// on random programs are in tests/cgal/geometry_oracle_test.cpp.
#include "dfsr/geometry/lp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dfsr/geometry/obb.hpp"
#include "random_polytopes.hpp"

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

// The active-set method against Seidel's on random LPs in every dimension with a feasible
// start: the same optimal value (optima may differ where they are not unique).
TEST(LpFrom, AgreesWithSeidelOnRandomLps) {
  Rng rng(7);
  LpWorkspace ws, ws2;
  int compared = 0, gave_up = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int dim = 1 + static_cast<int>(rng.Below(4));
    const int m = static_cast<int>(rng.Below(40));
    LpVec centre = LpVec::Zero(), c = LpVec::Zero();
    for (int j = 0; j < dim; ++j) {
      centre[j] = rng.Uniform(-5, 5);
      c[j] = rng.Uniform(-1, 1);
    }
    if (trial % 7 == 0) c[static_cast<int>(rng.Below(static_cast<std::uint64_t>(dim)))] = 0.0;
    std::vector<LpRow> rows;
    for (int i = 0; i < m; ++i) {
      LpRow r;
      for (int j = 0; j < dim; ++j) r.a[j] = rng.Uniform(-1, 1);
      if (r.a.norm() < 1e-3) continue;
      r.a /= r.a.norm();
      // Some rows through a common point (degenerate vertices), the rest at random offsets.
      r.b = r.a.dot(centre) + (i % 3 == 0 ? 0.0 : rng.Uniform(0.0, 3.0));
      rows.push_back(r);
      if (i % 5 == 0) rows.push_back(r);  // Duplicates.
    }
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

// A door LP the oracles caught (rows of two pieces, the DoorBuilder's hint) and Seidel's radius.
struct PinnedDoorLp {
  double radius;
  Vec3 hint;
  std::vector<Halfspace> rows;
};

void ExpectSeidelRadii(const std::vector<PinnedDoorLp>& cases) {
  LpWorkspace ws;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Rng rng(1);
    const ChebyshevBall ball = ChebyshevOfHalfspaces(cases[i].rows, rng, ws, 1e3, cases[i].hint);
    EXPECT_NEAR(ball.radius, cases[i].radius, 1e-9) << "case " << i;
  }
}

// The active-set method alone on a pinned door LP (the Chebyshev LP as ChebyshevOfHalfspaces
// stages it, from the same start): its status, which is kGaveUp where Seidel's method answers.
LpStatus ActiveSetStatus(const PinnedDoorLp& p, int max_pivots = 0) {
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
// oracle caught it when doors began to be reused). Each must give Seidel's radius.
TEST(LpFrom, DoorLpsWithADependentWorkingSet) {
  const std::vector<PinnedDoorLp> cases = {
      {0.0599491922569098,
       {0.6489584294771501, -0.020000000000000073, 0.43000000000000005},
       {{{-0.7645980210167086, -0.0059001942736093575, 0.64448045274070687}, -0.072830389307343646},
        {{-0.76481283661040367, -8.0502484301669534e-18, 0.64425253197480581},
         -0.073165202957295894},
        {{2.6574469762912632e-16, -0.0033201444736247923, 0.99999448830514781},
         0.58006320610645845},
        {{1.3293152871510532e-16, 4.6214476779860834e-17, 1}, 0.58000000000000018},
        {{-0.10622286444367446, 0.0021151307192775535, -0.99434009739697271}, -0.34219124855174271},
        {{-0.10652747446227467, -5.5962371765450275e-17, -0.99430975917200437},
         -0.34232321724552617},
        {{-6.6148484533334012e-17, 0.0026411252406551376, -0.99999651222264929},
         -0.2800518459271551},
        {{1.6542964868953576e-16, -2.2901666990457606e-16, -1}, -0.27999999999999997},
        {{2.4020104713361516e-17, 0.43100076631304307, 0.90235156088831014}, 0.85550950021317096},
        {{1.2877120256523057e-15, 1, -1.176941098714473e-16}, 0.98000000000000087},
        {{0.24433647709865478, -0.38072715898566939, -0.89182202056784809}, 0.22048486831865893},
        {{0.25098694402091754, -0.96799047202492694, 1.0954245295214158e-15}, 1.1630411422800682},
        {{-2.373070216094921e-16, -0.42771543662402756, -0.90391343903800747},
         0.092782638522065031},
        {{1.0510154068481772e-15, -1, -4.1351425843206969e-16}, 1.0200000000000007},
        {{-0.99913323204813687, -4.2611980111616908e-17, 0.041626729598225186},
         -0.57533643606191232},
        {{0.99913323184128366, -2.7655498922065009e-09, 0.041626734563160073}, 0.72353676839084236},
        {{0.99913323184128389, 4.4779045451499322e-17, 0.041626734563154466}, 0.72353676833552827},
        {{0.97898415805632977, 9.855891359870304e-17, -0.20393630935843468}, 0.62818674401906904},
        {{-4.9162776478872269e-15, -1.6176210210326937e-18, -1}, -0.28000000000000347},
        {{-4.4699967395479498e-15, 1.3179831156963216e-18, 1}, 0.77999999999999692},
        {{0.99864666444377104, -0.05200807240544561, 3.5601101646646897e-18}, 0.75210089896419419},
        {{-4.7593876266574211e-15, -0.78086955109787481, -0.62469412048474049},
         0.49663376428715372},
        {{-2.4954487646969916e-15, -1, -9.810894939291811e-16}, 1.019999999999998},
        {{2.4955871486911974e-15, 1, 9.8079260890929688e-16}, 0.98000000000000209}}},
      {0.245435576785712,
       {8.5135699244302216, 0.51269491250126087, 1.5300000000000014},
       {{{0.027034716056380304, -0.8980775270198641, 0.43900555758399717}, 0.65378650942963112},
        {{0.062682062019551732, -0.99803354607997874, -1.2627898725954022e-16},
         0.23503146028121474},
        {{-0.41763079370184353, -2.750059700887533e-16, 0.90861681700922092}, -1.8269910845672281},
        {{7.7346553261690841e-17, 0.9999903327324009, -0.0043970946933322647}, 0.77436417832380722},
        {{3.0223749390614261e-17, 1, 1.4496074649175176e-16}, 0.77999999999999958},
        {{-0.66705539205964581, 0.63397004665907641, 0.39130433662718439}, -4.2870826528780448},
        {{-0.86895001058812227, 1.4338146408815598e-15, 0.49489986774993422}, -6.169658293660083},
        {{-0.20990213470563313, -0.97771069549882594, -0.0047843236951850701}, -1.8517567775141637},
        {{-0.99975220672579779, -0.018937060945443916, -0.011700977294492322}, -8.1118677758319091},
        {{-0.99993151657464185, 2.1528907919206073e-16, -0.01170308338587508}, -8.1155955393271064},
        {{-0.99982329677468673, -0.018798277224167142, -5.428447401938249e-16},
         -8.0963129106080647},
        {{-1, -8.4574830629367582e-17, -6.0326738786202702e-16}, -8.1000000000000014},
        {{0.30997121540502987, 0.95074594167371573, -3.3597802815213e-06}, 3.345334735454903},
        {{0.30996928108412852, 0.95074657232313398, 2.2205938087801356e-15}, 3.3453242875187263},
        {{2.0204083652295995e-15, 1, 3.670479882979815e-16}, 0.78000000000001646},
        {{0.30997435860748401, -0.95074491689720786, 1.3233816215174273e-15}, 3.4784699358482984},
        {{-3.4256108008373008e-15, -0.99794341392854202, 0.064101034286870723}, 1.0193875749874852},
        {{-2.0206466779244013e-15, -1, -3.6708533715310026e-16}, 0.91999999999998217},
        {{-5.4209339834422486e-15, 2.8056790559574053e-16, 1}, 2.0799999999999543},
        {{0.62310934629798431, -0.022580913864938875, -0.78180870095255584}, 4.3924748215380998},
        {{0.62326822588366748, -1.2641491166672048e-16, -0.78200813205735009}, 4.3908843148008678},
        {{-4.9144513235778153e-15, -0.028364059819771237, -0.99959765911617682},
         -0.97620201875552148},
        {{-2.7313495944686542e-15, -2.7066135919409664e-16, -1}, -0.98000000000002263},
        {{0.99840446048035414, 8.3356225144116865e-17, 0.056467099207707004}, 8.9976045547064096}}},
      {0.0498004503790631,
       {-0.57499999999999973, 0.71301297483166848, 0.33019951689292121},
       {{{-0.023315388084143011, 0.99972015698275496, -0.0040000501073959313}, 0.82988707094556846},
        {{-0.020783875896760971, 0.99978399192160916, -2.0807384338591973e-17},
         0.82763442826140454},
        {{1.1234336174465435e-16, 0.99999184550822506, 0.0040384300234462779}, 0.78354745791704716},
        {{1.01571520240726e-16, 1, 2.2080765269723043e-18}, 0.77999999999999892},
        {{-0.063356493347966628, -0.9976861436633101, 0.024664012100267141}, -0.50220026179766919},
        {{6.1775112647721977e-18, -0.99779651308083106, 0.06634846255743139}, -0.60684528933293913},
        {{-2.9635083760846711e-17, -0.99316438956359443, -0.11672401339387188},
         -0.70803450865352813},
        {{-2.3287739872884208e-16, -4.7739866739412634e-15, -1}, -0.2800000000000033},
        {{-0.99886276908134297, -5.2335273254903624e-15, 0.047677757320909959}, 2.6485351775180699},
        {{0.42086856166244185, -3.0274781637308813e-15, 0.90712163120729705}, 0.37454232236318091},
        {{1, 0, 0}, 0.050000000000000711},
        {{1.7956389802268467e-17, 9.725665208829379e-17, -1}, -0.28000000000000003},
        {{-0.00056886712697680041, 0.00035471796289213142, 0.99999977528265416},
         0.37985763190634686},
        {{-0.00050315335140965983, -9.6648361076334085e-17, 0.99999987341834451},
         0.37984900589354798},
        {{0.057917798203523017, -0.0025288828229119496, 0.99831815239578015}, 0.44261527702614761},
        {{0.057451041958576067, -1.2528754306058666e-16, 0.99834832487357528}, 0.44256850960639221},
        {{-0.64771610868029073, 0.76188177728310436, 1.6663746489071482e-15}, 0.72381100801687936},
        {{-0.11858372096708517, 0.99294405739779745, 1.4152872801059201e-14}, 1.0368044656994995},
        {{-1, -2.1192038640464422e-15, 2.2496421437555786e-15}, 1.2000000000000008}}},
  };
  ExpectSeidelRadii(cases);
  // Cases 0 and 2 end on a dependent working set: the method gives up, Seidel's answers.
  EXPECT_EQ(ActiveSetStatus(cases[0]), LpStatus::kGaveUp);
  EXPECT_EQ(ActiveSetStatus(cases[1]), LpStatus::kOptimal);
  EXPECT_EQ(ActiveSetStatus(cases[2]), LpStatus::kGaveUp);
  EXPECT_EQ(ActiveSetStatus(cases[1], 1), LpStatus::kGaveUp) << "the pivot limit";
}

// Door LPs of two IRIS roots of the real scan: a thin wedge of nearly parallel rows makes the
// projected gradient rounding noise (|p| ~ 2e-10), and stepping along it lowered the radius by
// 1.6e-7 and 1.3e-7 (radii from Seidel's method).
TEST(LpFrom, DoorLpsOnAThinWedge) {
  // The rows of the root both doors share (the thin wedge).
  const std::vector<Halfspace> wedge = {
      {{5.611034390003165e-10, -0.08721095358137819, 0.9961898662280331}, 0.3541330925442803},
      {{-2.838403854352244e-17, -0.08721095419387706, 0.9961898661744122}, 0.35413308197199056},
      {{-5.157194231026867e-10, -0.002289204469642185, -0.9999973797680153}, -0.2806402531273534},
      {{7.919838105767262e-17, 1.0689207262390016e-16, -1.0}, -0.2799999999999986},
      {{5.5278067343525346e-17, 0.21474363773825703, 0.9766704510995202}, 0.5601091726274849},
      {{-1.4296517033218106e-16, 1.0, -2.3421490066873225e-16}, 0.8799999999999979},
      {{0.0455585840252976, -0.010006374595716482, 0.9989115515845535}, 1.2778439309566505},
      {{0.04758604529498162, 3.537378513183389e-17, 0.998867142463493}, 1.3217732109767635},
      {{1.0, 7.350192624969507e-16, 3.26728516996957e-15}, 19.8},
      {{-0.40348785790668085, -0.9149849990693171, -9.400238236099053e-16}, -7.19618695573432},
      {{-1.0, -0.0, -0.0}, -15.850000000000001}};
  auto rows = [&](std::vector<Halfspace> before, const std::vector<Halfspace>& after) {
    before.insert(before.end(), wedge.begin(), wedge.end());
    before.insert(before.end(), after.begin(), after.end());
    return before;
  };
  const std::vector<PinnedDoorLp> cases = {
      {0.0097459838538651,
       {18.825000000000003, -0.6144142761818114, 0.3487842377050901},
       rows(
           {{{-0.02951881908469246, 0.8427647605481359, 0.5374720436432839}, -0.6186386314564373},
            {{-0.029624546335482466, 0.9828734686546478, 0.18188493854411938}, -1.0006405546349024},
            {{0.007334377091615747, -0.9984505906605943, -0.055159993855947324},
             1.0222372900324224},
            {{0.003212951664947031, -0.9999948384574786, 1.8336567337375856e-16},
             0.9842542846798207},
            {{-0.08622891315435154, 0.9152585028498222, 0.39353074530120447}, -1.9419700969418057},
            {{-0.09867659938298023, 0.6608781029025309, 0.7439778638092418}, -1.700530595339774},
            {{-2.9498650513218205e-16, 0.32943673100898263, -0.9441776529139605},
             -0.4686205160414842},
            {{0.00788981759715972, 1.8046201327531166e-16, -0.999968874904756},
             -0.12298391478985343},
            {{-2.2883249083418575e-16, 5.491979780020458e-16, -1.0}, -0.280000000000005},
            {{-0.08866957932466552, -1.6280266992452723e-16, 0.9960610953663369},
             -0.7065125614301329},
            {{1.0, 0.0, 0.0}, 22.85},
            {{-1.0, -0.0, -0.0}, -17.85}},
           {})},
      {0.0684577670271965,
       {18.373050838334592, 0.6299999999999994, 0.34878423770509004},
       rows(
           {},
           {{{-0.846365329922368, 0.49362253524761873, -0.20000630240348605}, -15.000828295970981},
            {{-0.006875312570105247, -0.216105837086413, -0.9763457365371367}, -0.5245364117734439},
            {{1.2492797074064393e-14, -0.2128864766892949, -0.9770769406975166},
             -0.3970556998748671},
            {{-1.4672690533046097e-14, -6.113621055435873e-15, -1.0}, -0.2800000000002727},
            {{0.18734213136781305, -0.9822947245173237, 1.0535849977150054e-15},
             3.0925574349879588},
            {{2.253249911837625e-15, -0.998832395642552, 0.04830988941159627}, -0.3467055855442429},
            {{9.75885878616129e-15, -1.0, -2.081667829812562e-15}, -0.3799999999998219},
            {{-0.17784402618696515, 0.9840586884681269, -9.815804635477727e-16},
             -2.2723837619040026},
            {{8.476551234073627e-15, 1.0, -1.8651743383423306e-15}, 0.980000000000153},
            {{-0.7574512009802598, -0.5786828829203021, 0.3023140736859766}, -13.855211545090846},
            {{0.7187920463299711, 0.6952251391691563, 4.808502924935334e-16}, 13.909450979573323},
            {{0.9878483575223904, 0.14121701003454298, 0.06491054318998693}, 18.61828248381492},
            {{0.9945898743093781, -1.6070216031516438e-15, 0.10387965114138271},
             18.700632707703924},
            {{-0.03783888490021742, 0.05649293349627369, 0.9976857056480731}, 1.3251121080058834},
            {{-0.06879656316952354, 1.3395951268960536e-15, 0.9976307096797199},
             0.7025723865296609}})}};
  ExpectSeidelRadii(cases);
  // Stationary on the wedge: the active-set method itself answers.
  for (const PinnedDoorLp& c : cases) EXPECT_EQ(ActiveSetStatus(c), LpStatus::kOptimal);
}

}  // namespace
}  // namespace dfsr
