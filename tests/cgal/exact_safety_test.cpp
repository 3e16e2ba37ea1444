// The exact safety oracle: planted violations 1e-6 m deep into a voxel cube's corner, edge and
// face and into a rotated inflated box are caught, the same leaves 0.5e-7 m deep are not, the
// old volume rule misses the corner, and random leaves agree with a sampled lower bound.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/roadmap/safety.hpp"
#include "dfsr/variants/exact_safety.hpp"

namespace dfsr {
namespace {

using oracle::ExactDepth;
using oracle::ExactSafetyStats;
using oracle::ExactStaticViolations;
using oracle::HoldsBall;
using oracle::InflatedBox;
using oracle::InflateFromPose;
using oracle::kSafetyBallRadius;

// One blocked voxel (10, 10, 10) in a 20^3 grid at 0.2 m with an awkward origin.
CspaceMap OneBlockedVoxel() {
  CspaceMap map;
  map.grid = OccupancyGrid(Index3(20, 20, 20), Vec3(0.3, -1.1, 0.7), 0.2);
  map.grid.set(10, 10, 10, Cell::kOccupied);
  return map;
}

// The blocked voxel as an axis box (rows and corners), through the public box path.
InflatedBox VoxelBox(const CspaceMap& map) {
  const Vec3 c = map.grid.VoxelCenter(10, 10, 10);
  Obb cube;
  cube.center = c;
  cube.half = Vec3::Constant(0.5 * map.grid.resolution());
  return InflateFromPose(cube, 0.0);
}

// A leaf on the near side of the plane through `p` with normal `m` (pointing into the solid),
// pushed `depth` into the solid: {m̂·x <= m̂·p + depth}, bounded by p ± 0.5.
Polytope PushedLeaf(const Vec3& p, const Vec3& m, double depth) {
  Polytope leaf =
      Polytope::FromAabb(Aabb::FromCorners(p - Vec3::Constant(0.5), p + Vec3::Constant(0.5)));
  const Vec3 n = m.normalized();
  leaf.AddUnitRow({n, n.dot(p) + depth});
  return leaf;
}

struct Planted {
  const char* name;
  Vec3 direction;  ///< Into the cube from its lowest corner.
};
const Planted kCubeCases[] = {
    {"corner", Vec3(1, 1, 1)}, {"edge", Vec3(1, 1, 0)}, {"face", Vec3(1, 0, 0)}};

TEST(ExactSafety, CatchesLeavesPushed1umIntoACubesCornerEdgeAndFace) {
  const CspaceMap map = OneBlockedVoxel();
  const InflatedBox cube = VoxelBox(map);
  const Vec3 corner = cube.lo;  // The cube's lowest corner; the cube lies in +x, +y, +z of it.
  for (const Planted& c : kCubeCases) {
    SCOPED_TRACE(c.name);
    // A point on the corner, edge or face, then the leaf pushed along the direction into it.
    const Vec3 p = corner + 0.1 * (Vec3::Ones() - c.direction);
    const Polytope deep = PushedLeaf(p, c.direction, 1e-6);
    const Polytope shallow = PushedLeaf(p, c.direction, 0.5e-7);
    EXPECT_TRUE(HoldsBall(deep.rows(), cube.rows, cube.corners));
    EXPECT_FALSE(HoldsBall(shallow.rows(), cube.rows, cube.corners));
    std::vector<oracle::SafetyViolation> found;
    EXPECT_EQ(ExactStaticViolations(Piece::FromPolytope(deep), map, nullptr, &found, 7), 1U);
    ASSERT_EQ(found.size(), 1U);
    EXPECT_EQ(found[0].leaf, 7U);
    EXPECT_EQ(found[0].voxel, static_cast<long>(map.grid.Index(10, 10, 10)));
    EXPECT_GT(found[0].depth, kSafetyBallRadius);
    EXPECT_EQ(ExactStaticViolations(Piece::FromPolytope(shallow), map), 0U);
  }
}

TEST(ExactSafety, PlantedDepthsAreTheExpectedInradii) {
  // Corner: a right tetrahedron of legs δ√3, inradius δ√3/(3+√3); edge: a prism on a right
  // isosceles triangle of legs δ√2, inradius δ(√2-1); face: a slab of width δ, radius δ/2.
  const CspaceMap map = OneBlockedVoxel();
  const InflatedBox cube = VoxelBox(map);
  const double d = 1e-6;
  const double expected[] = {d * std::sqrt(3.0) / (3.0 + std::sqrt(3.0)),
                             d * (std::sqrt(2.0) - 1.0), 0.5 * d};
  for (int i = 0; i < 3; ++i) {
    const Planted& c = kCubeCases[i];
    const Vec3 p = cube.lo + 0.1 * (Vec3::Ones() - c.direction);
    EXPECT_NEAR(ExactDepth(PushedLeaf(p, c.direction, d).rows(), cube.rows), expected[i], 1e-12)
        << c.name;
  }
}

TEST(ExactSafety, TheVolumeRuleMissesTheCorner) {
  // The old oracle (a clipped volume above 1e-9 m^3) passes a cube corner pushed 1 µm, and even
  // 1 mm, into a leaf (0.87·δ^3 ≈ 8.7e-10 m^3); the depth rule catches both.
  const CspaceMap map = OneBlockedVoxel();
  const InflatedBox cube = VoxelBox(map);
  const Polytope cube_poly = Polytope::FromAabb(Aabb::FromCorners(cube.lo, cube.hi));
  for (double depth : {1e-6, 1e-3}) {
    SCOPED_TRACE(depth);
    const Polytope leaf = PushedLeaf(cube.lo, Vec3(1, 1, 1), depth);
    EXPECT_FALSE(InteriorsMeet(Piece::FromPolytope(leaf), cube_poly));
    EXPECT_EQ(StaticViolations(Piece::FromPolytope(leaf), map), 0U);
    EXPECT_TRUE(HoldsBall(leaf.rows(), cube.rows, cube.corners));
  }
}

TEST(ExactSafety, CatchesALeafPushedIntoARotatedInflatedBox) {
  Obb pose;
  pose.center = Vec3(1.3, -0.7, 2.1);
  pose.half = Vec3(0.4, 0.25, 0.6);
  pose.rotation = (Eigen::AngleAxisd(0.3718, Vec3::UnitZ()) *
                   Eigen::AngleAxisd(0.21, Vec3::UnitY()) * Eigen::AngleAxisd(-0.44, Vec3::UnitX()))
                      .toRotationMatrix();
  const double radius = 0.2;
  const InflatedBox box = InflateFromPose(pose, radius);
  const Vec3 h = pose.half + Vec3::Constant(radius);
  // Corner (+,+,+), the middle of edge (+x,+y) and the centre of face +x, pushed along the
  // box-frame directions into the box.
  const Vec3 local_points[] = {h, Vec3(h.x(), h.y(), 0.0), Vec3(h.x(), 0.0, 0.0)};
  const Vec3 local_dirs[] = {Vec3(1, 1, 1), Vec3(1, 1, 0), Vec3(1, 0, 0)};
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const Vec3 p = pose.center + pose.rotation * local_points[i];
    const Vec3 into = -(pose.rotation * local_dirs[i]);  // From outside towards the box.
    EXPECT_TRUE(HoldsBall(PushedLeaf(p, into, 1e-6).rows(), box.rows, box.corners));
    EXPECT_FALSE(HoldsBall(PushedLeaf(p, into, 0.5e-7).rows(), box.rows, box.corners));
  }
  // The box the oracle builds is the pose's box grown by the radius on every face.
  for (const Vec3& q : box.corners)
    EXPECT_TRUE((pose.rotation.transpose() * (q - pose.center)).cwiseAbs().isApprox(h, 1e-12));
  EXPECT_NEAR(box.rows[0].d - box.rows[0].n.dot(pose.center), h.x(), 1e-15);
}

TEST(ExactSafety, RandomLeavesAgreeWithASampledLowerBound) {
  // Leaves of random unit rows around a random point on a cube's surface, at scales from
  // 0.3 µm to 0.1 m. Any sampled point with a margin > 1e-7 m inside both must make the oracle
  // say unsafe, and the exact depth bounds every sampled margin; a slab-test rejection must
  // mean an exact depth <= 1e-7 m.
  Rng rng(20261215);
  const CspaceMap map = OneBlockedVoxel();
  const InflatedBox cube = VoxelBox(map);
  int sampled_unsafe = 0, oracle_safe = 0, rejected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double scale = std::pow(10.0, rng.Uniform(-6.5, -1.0));
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = rng.Uniform(cube.lo[a], cube.hi[a]);
    const int axis = static_cast<int>(rng.Below(3));
    const bool high = rng.Below(2) != 0;
    p[axis] = high ? cube.hi[axis] : cube.lo[axis];
    // Often off the surface, outwards: leaves that only touch or miss the cube.
    if (rng.Below(2) != 0) p[axis] += (high ? 1 : -1) * scale * rng.Uniform(1.5, 2.5);
    Polytope leaf = Polytope::FromAabb(
        Aabb::FromCorners(p - Vec3::Constant(2 * scale), p + Vec3::Constant(2 * scale)));
    for (int r = 0; r < 6; ++r) {
      Vec3 n(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
      n.normalize();
      leaf.AddUnitRow({n, n.dot(p) + scale * rng.Uniform(-0.2, 1.0)});
    }
    auto margin = [&](const Vec3& x) {
      double m = std::numeric_limits<double>::infinity();
      for (const Halfspace& h : leaf.rows()) m = std::min(m, h.d - h.n.dot(x));
      for (const Halfspace& h : cube.rows) m = std::min(m, h.d - h.n.dot(x));
      return m;
    };
    double best = -std::numeric_limits<double>::infinity();
    for (int s = 0; s < 3000; ++s) {
      Vec3 x;
      for (int a = 0; a < 3; ++a) x[a] = p[a] + scale * rng.Uniform(-2.0, 2.0);
      best = std::max(best, margin(x));
    }
    ExactSafetyStats stats;
    const bool unsafe = HoldsBall(leaf.rows(), cube.rows, cube.corners, kSafetyBallRadius, &stats);
    const double depth = ExactDepth(leaf.rows(), cube.rows);
    EXPECT_GE(depth, best - 1e-14) << "trial " << trial;
    if (best > kSafetyBallRadius + 1e-14) {
      ++sampled_unsafe;
      EXPECT_TRUE(unsafe) << "trial " << trial << ": sampled margin " << best;
    }
    if (!unsafe) ++oracle_safe;
    if (stats.rejected > 0) {
      ++rejected;
      EXPECT_LE(depth, kSafetyBallRadius * (1 + 1e-12)) << "trial " << trial;
    }
    EXPECT_EQ(unsafe, depth > kSafetyBallRadius) << "trial " << trial << ": depth " << depth;
  }
  // The test is only meaningful if it sees both outcomes and both decision paths.
  EXPECT_GT(sampled_unsafe, 40);
  EXPECT_GT(oracle_safe, 40);
  EXPECT_GT(rejected, 10);
}

}  // namespace
}  // namespace dfsr
