// The exact safety oracle. All CGAL includes of it live in this one translation unit. Nothing
// here calls the roadmap's LPs or clipper: the decision is an exact LP on the rows.
#include "dfsr/variants/exact_safety.hpp"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "dfsr/variants/oracle_lp.hpp"

namespace dfsr::oracle {
namespace {

using Exact = CGAL::Gmpzf;
using ExactQuotient = CGAL::Quotient<Exact>;

// Largest double l with l*l <= a·a, computed exactly: a rational lower bound on ‖a‖ within an
// ulp or two of it. Unit axis normals give exactly 1.
double NormLowerBound(const Vec3& a) {
  const Exact n2 =
      Exact(a.x()) * Exact(a.x()) + Exact(a.y()) * Exact(a.y()) + Exact(a.z()) * Exact(a.z());
  double l = std::sqrt(a.squaredNorm());
  while (l > 0.0 && Exact(l) * Exact(l) > n2) l = std::nextafter(l, 0.0);
  return l;
}

// max t s.t. a_i·x + t·l_i <= b_i over both row sets, t <= cap, x free; returns -max t, the
// optimum of min -t, exactly. Always feasible (t can be as negative as needed).
ExactQuotient NegatedChebyshevRadius(std::span<const Halfspace> leaf,
                                     std::span<const Halfspace> solid, double cap = 1.0) {
  using Program = CGAL::Quadratic_program<double>;
  Program lp(CGAL::SMALLER, false, 0.0, false, 0.0);
  int i = 0;
  auto add = [&](const Halfspace& h) {
    for (int k = 0; k < 3; ++k) lp.set_a(k, i, h.n[k]);
    lp.set_a(3, i, NormLowerBound(h.n));
    lp.set_b(i, h.d);
    ++i;
  };
  for (const Halfspace& h : leaf) add(h);
  for (const Halfspace& h : solid) add(h);
  lp.set_a(3, i, 1.0);  // t <= cap: bounded even if the rows are not.
  lp.set_b(i, cap);
  lp.set_c(3, -1.0);
  const CGAL::Quadratic_program_solution<Exact> s = CGAL::solve_linear_program(lp, Exact());
  if (s.is_infeasible() || s.is_unbounded())  // Cannot happen; a sound oracle says unsafe.
    return ExactQuotient(Exact(-1.0));
  return s.objective_value();
}

// The double slab test: true if some leaf row has every solid corner so close to or beyond it
// that leaf ∩ solid lies in a slab of width <= 2·radius (no ball of radius > radius). The
// corners' exact minimum of a·p - b is >= the computed one minus `err`, a bound on the rounding
// of the dot product and of the corners (coordinates up to ~1e4 m).
bool ThinSlab(std::span<const Halfspace> leaf, std::span<const Vec3> corners, double radius) {
  double pmax = 0.0;
  for (const Vec3& p : corners) pmax = std::max(pmax, p.cwiseAbs().maxCoeff());
  for (const Halfspace& h : leaf) {
    double vmin = std::numeric_limits<double>::infinity();
    for (const Vec3& p : corners) vmin = std::min(vmin, h.n.dot(p) - h.d);
    const double err = 1e-12 * (1.0 + h.n.lpNorm<1>() * pmax + std::abs(h.d));
    const double norm_lo = h.n.norm() * (1.0 - 1e-12);
    if (vmin - err >= -2.0 * radius * norm_lo) return true;
  }
  return false;
}

// The blocked voxel's cube [lo, hi] as rows and corners, exactly as the doubles say.
struct Cube {
  std::array<Halfspace, 6> rows;
  std::array<Vec3, 8> corners;
};
Cube VoxelCube(const OccupancyGrid& grid, int i, int j, int k) {
  const double r = grid.resolution();
  const Vec3 lo = grid.origin() + r * Vec3(i, j, k);
  const Vec3 hi = grid.origin() + r * Vec3(i + 1, j + 1, k + 1);
  Cube c;
  for (int a = 0; a < 3; ++a) {
    c.rows[static_cast<std::size_t>(2 * a)] = {Vec3::Unit(a), hi[a]};
    c.rows[static_cast<std::size_t>(2 * a + 1)] = {-Vec3::Unit(a), -lo[a]};
  }
  for (int b = 0; b < 8; ++b)
    for (int a = 0; a < 3; ++a)
      c.corners[static_cast<std::size_t>(b)][a] = ((b >> a) & 1) != 0 ? hi[a] : lo[a];
  return c;
}

}  // namespace

namespace {

// max s·x_k over the rows by CGAL's exact LP, exactly; nullopt if empty or unbounded.
std::optional<ExactQuotient> ExactMax(std::span<const Halfspace> rows, int k, double s) {
  using Program = CGAL::Quadratic_program<double>;
  Program lp(CGAL::SMALLER, false, 0.0, false, 0.0);
  int i = 0;
  for (const Halfspace& h : rows) {
    for (int a = 0; a < 3; ++a) lp.set_a(a, i, h.n[a]);
    lp.set_b(i, h.d);
    ++i;
  }
  lp.set_c(k, -s);  // min -s x_k = -max s x_k.
  const CGAL::Quadratic_program_solution<Exact> sol = CGAL::solve_linear_program(lp, Exact());
  if (!sol.is_optimal()) return std::nullopt;
  return -sol.objective_value();
}

// The same side rounded outwards (a bound on x_k: max for s = 1, min for s = -1).
std::optional<double> ExactSide(std::span<const Halfspace> rows, int k, double s) {
  const std::optional<ExactQuotient> m = ExactMax(rows, k, s);
  if (!m) return std::nullopt;
  const double v = CGAL::to_double(*m);
  return s * (v + 1e-15 * (1.0 + std::abs(v)));  // to_double is within an ulp.
}

// RowBounds with every side outside `limit` re-solved exactly (the map-bounds test).
Aabb RowBoundsWithin(std::span<const Halfspace> rows, const Aabb& limit) {
  Aabb box = RowBounds(rows);
  for (int k = 0; k < 3; ++k) {
    if (box.hi[k] > limit.hi[k])
      if (auto v = ExactSide(rows, k, 1.0)) box.hi[k] = *v;
    if (box.lo[k] < limit.lo[k])
      if (auto v = ExactSide(rows, k, -1.0)) box.lo[k] = *v;
  }
  return box;
}

}  // namespace

Aabb RowBounds(std::span<const Halfspace> rows) {
  Aabb box = BoundsOfRows(rows);
  for (int k = 0; k < 3; ++k)
    for (double s : {1.0, -1.0}) {
      double& side = (s > 0.0 ? box.hi : box.lo)[k];
      if (std::abs(side) < 1e4) continue;             // Certified by the double LP's dual.
      if (auto v = ExactSide(rows, k, s)) side = *v;  // Else the ±1e4 m side is sound.
    }
  return box;
}

ExactSafetyStats& ExactSafetyStats::operator+=(const ExactSafetyStats& o) {
  pairs += o.pairs;
  rejected += o.rejected;
  lps += o.lps;
  unsafe += o.unsafe;
  return *this;
}

bool HoldsBall(std::span<const Halfspace> leaf, std::span<const Halfspace> solid,
               std::span<const Vec3> solid_corners, double radius, ExactSafetyStats* stats) {
  ExactSafetyStats local;
  ExactSafetyStats& st = stats != nullptr ? *stats : local;
  ++st.pairs;
  if (ThinSlab(leaf, solid_corners, radius)) {
    ++st.rejected;
    return false;
  }
  ++st.lps;
  // Unsafe iff max t > radius, i.e. -max t < -radius (radius is an exact double).
  const bool unsafe = NegatedChebyshevRadius(leaf, solid) < ExactQuotient(Exact(-radius));
  if (unsafe) ++st.unsafe;
  return unsafe;
}

double ExactDepth(std::span<const Halfspace> leaf, std::span<const Halfspace> solid) {
  return std::max(0.0, -CGAL::to_double(NegatedChebyshevRadius(leaf, solid)));
}

double ExactChebyshevRadius(std::span<const Halfspace> a, std::span<const Halfspace> b,
                            double cap) {
  return -CGAL::to_double(NegatedChebyshevRadius(a, b, cap));
}

std::size_t ExactStaticViolations(const Piece& piece, const CspaceMap& map, ExactSafetyStats* stats,
                                  std::vector<SafetyViolation>* found, std::size_t leaf) {
  // The bounds from the rows (not the cached geometry's box): a wrong cache cannot hide a voxel.
  if (piece.poly.empty_rows()) return 0;
  std::size_t violations = 0;
  const OccupancyGrid& grid = map.grid;
  const Aabb bounds = grid.bounds().Padded(1e-9);
  // The certified box may be a few 1e-10 m wide of the exact one: sides beyond the map are
  // decided exactly.
  const Aabb box = RowBoundsWithin(piece.poly.rows(), bounds);
  if (!bounds.Contains(box.lo) || !bounds.Contains(box.hi)) {
    ++violations;
    if (found != nullptr) found->push_back({leaf, -1, -1, true, 0.0});
  }
  // Candidate voxels: the AABB's index range grown by one voxel (the slab test drops extras).
  Index3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    const double r = grid.resolution();
    lo[a] = std::max(0, static_cast<int>(std::floor((box.lo[a] - grid.origin()[a]) / r)) - 1);
    hi[a] = std::min(grid.dims()[a] - 1,
                     static_cast<int>(std::floor((box.hi[a] - grid.origin()[a]) / r)) + 1);
  }
  const std::span<const Halfspace> rows = piece.poly.rows();
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        if (!grid.IsBlocked(i, j, k)) continue;
        const Cube cube = VoxelCube(grid, i, j, k);
        if (!HoldsBall(rows, cube.rows, cube.corners, kSafetyBallRadius, stats)) continue;
        ++violations;
        if (found != nullptr)
          found->push_back({leaf, static_cast<long>(grid.Index(i, j, k)), -1, false,
                            ExactDepth(rows, cube.rows)});
      }
  return violations;
}

InflatedBox InflateFromPose(const Obb& pose, double robot_radius) {
  InflatedBox b;
  const Vec3 half = pose.half + Vec3::Constant(robot_radius);
  for (int a = 0; a < 3; ++a) {
    const Vec3 n = pose.rotation.col(a);
    b.rows[static_cast<std::size_t>(2 * a)] = {n, n.dot(pose.center) + half[a]};
    b.rows[static_cast<std::size_t>(2 * a + 1)] = {-n, -n.dot(pose.center) + half[a]};
  }
  b.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  b.hi = -b.lo;
  // The rows' vertices, R^T (x - c) = +-half: c + R^-T (+-half). c + R (+-half) is that only
  // for an exactly orthonormal R; for one the roadmap accepts (1e-6 off) it lies up to
  // 1e-6 * half inside the rows, and the slab test below would reject a real violation there.
  const Mat3 vertex_frame = pose.rotation.transpose().inverse();
  for (int c = 0; c < 8; ++c) {
    Vec3 local;
    for (int a = 0; a < 3; ++a) local[a] = ((c >> a) & 1) != 0 ? half[a] : -half[a];
    const Vec3 p = pose.center + vertex_frame * local;
    b.corners[static_cast<std::size_t>(c)] = p;
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

std::size_t ExactDynamicViolations(const DynamicRoadmap& roadmap,
                                   std::span<const std::optional<Obb>> poses, double robot_radius,
                                   ExactSafetyStats* stats, std::vector<SafetyViolation>* found) {
  std::size_t violations = 0;
  const Hierarchy& h = roadmap.hierarchy();
  const std::vector<NodeId> leaves = h.Leaves();
  // Candidates from each leaf's bounds computed from its rows by the oracles' own LP (not the
  // cached geometry's box, which a bug could shrink), once per check.
  std::vector<Aabb> leaf_bounds;
  leaf_bounds.reserve(leaves.size());
  bool any = false;
  for (const auto& p : poses) any = any || p.has_value();
  if (any)
    for (NodeId id : leaves) leaf_bounds.push_back(RowBounds(h[id].piece.poly.rows()));
  for (std::size_t o = 0; o < poses.size(); ++o) {
    if (!poses[o]) continue;
    const InflatedBox box = InflateFromPose(*poses[o], robot_radius);
    // Padded well beyond the corners' and the bounds' rounding: a leaf outside cannot meet it.
    const Aabb bounds = Aabb::FromCorners(box.lo, box.hi).Padded(1e-6);
    for (std::size_t l = 0; l < leaves.size(); ++l) {
      const NodeId id = leaves[l];
      const Piece& piece = h[id].piece;
      if (!leaf_bounds[l].Overlaps(bounds)) continue;
      if (!HoldsBall(piece.poly.rows(), box.rows, box.corners, kSafetyBallRadius, stats)) continue;
      ++violations;
      if (found != nullptr)
        found->push_back({static_cast<std::size_t>(id), -1, static_cast<int>(o), false,
                          ExactDepth(piece.poly.rows(), box.rows)});
    }
  }
  return violations;
}

bool IsKnownPointQueryMiss(const Hierarchy& h, NodeId leaf, const Obb& pose, double robot_radius,
                           const PointQueryModel& query, const Obb* asked) {
  if (!(query.spacing > 0.0)) throw Error("IsKnownPointQueryMiss: spacing must be positive");
  const NodeId root = h[leaf].root;
  const std::span<const Halfspace> rows = h[root].piece.poly.rows();
  const InflatedBox box = InflateFromPose(pose, robot_radius);
  if (!HoldsBall(rows, box.rows, box.corners)) return false;  // The exact query misses it too.
  // A sample is in the root's box when it is in the exact box of the root's rows (each side an
  // exact LP, solved when a sample first needs it, compared exactly with the sample's double)
  // or in the box the index holds (the root's cached bounds, which may stick out of the exact
  // box by the vertices' rounding): so the model finds at least every root the query finds,
  // and a cached box shrunk by a bug cannot make a found root a miss. Deciding the exact box
  // by the padded outer bounds alone called a sample 1 ulp above a root's top found
  // (docs/MEASUREMENTS.md, 2026-12-23, session 18).
  const Aabb outer = RowBounds(rows).Padded(1e-9);  // Outside it: outside the exact box.
  const Aabb& cached = h[root].piece.geometry.aabb;
  std::array<std::optional<ExactQuotient>, 6> side;  // max s·x_k, index 2k (s = 1) or 2k + 1.
  std::array<bool, 6> solved{};
  auto in_exact_box = [&](const Vec3& p) {
    if (!outer.Contains(p)) return false;
    for (int k = 0; k < 3; ++k)
      for (int t = 0; t < 2; ++t) {
        const double s = t == 0 ? 1.0 : -1.0;
        const auto i = static_cast<std::size_t>(2 * k + t);
        if (!solved[i]) {
          side[i] = ExactMax(rows, k, s);
          solved[i] = true;
        }
        // An LP that fails (cannot happen for a root) leaves the sample found: not a miss.
        if (side[i] && ExactQuotient(Exact(s * p[k])) > *side[i]) return false;
      }
    return true;
  };
  const Obb& sampled = asked ? *asked : pose;
  const Vec3 half = sampled.half + Vec3::Constant(robot_radius);
  int n[3];
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(1, static_cast<int>(std::ceil(2.0 * half[a] / query.spacing)));
  for (int i = 0; i <= n[0]; ++i)
    for (int j = 0; j <= n[1]; ++j)
      for (int k = 0; k <= n[2]; ++k) {
        const bool on_face = i == 0 || i == n[0] || j == 0 || j == n[1] || k == 0 || k == n[2];
        if (query.surface && !on_face) continue;
        const Vec3 u(-1.0 + 2.0 * i / n[0], -1.0 + 2.0 * j / n[1], -1.0 + 2.0 * k / n[2]);
        const Vec3 p = sampled.center + sampled.rotation * u.cwiseProduct(half);
        if (cached.Contains(p) || in_exact_box(p))
          return false;  // The points found the root: the violation is not explained.
      }
  return true;
}

}  // namespace dfsr::oracle
