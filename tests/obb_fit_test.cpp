// The paper's obstacle model: a cloud of a box's surface and the OBB fitted to it by PCA (it
// must contain the true box, whatever the rotation), and the paper's door, the volume centroid
// of the intersection (inside both leaves).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>

#include "dfsr/geometry/obb_fit.hpp"
#include "dfsr/variants/door_points.hpp"
#include "support/expect_error.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

Mat3 RandomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1),
                       rng.Uniform(-1, 1));
  if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
  return q.normalized().toRotationMatrix();
}

TEST(SurfaceCloud, PointsLieOnTheFacesAndIncludeTheCorners) {
  Rng rng(3);
  Obb box;
  box.center = Vec3(1, -2, 0.5);
  box.rotation = RandomRotation(rng);
  box.half = Vec3(0.4, 0.25, 0.9);
  const std::vector<Vec3> cloud = SurfaceCloud(box, 0.1);
  for (const Vec3& p : cloud) {
    const Vec3 u = (box.rotation.transpose() * (p - box.center)).cwiseQuotient(box.half);
    EXPECT_NEAR(u.cwiseAbs().maxCoeff(), 1.0, 1e-12);  // On the surface.
  }
  for (const Vec3& c : box.Corners()) {
    double nearest = 1e9;
    for (const Vec3& p : cloud) nearest = std::min(nearest, (p - c).norm());
    EXPECT_LT(nearest, 1e-12);
  }
  // Spacing at most 0.1 on every face: a point of the surface is near a sample.
  for (int i = 0; i < 200; ++i) {
    Vec3 u(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const int a = i % 3;
    u[a] = i % 2 ? 1.0 : -1.0;
    const Vec3 p = box.center + box.rotation * u.cwiseProduct(box.half);
    double nearest = 1e9;
    for (const Vec3& q : cloud) nearest = std::min(nearest, (p - q).norm());
    EXPECT_LE(nearest, 0.1 * std::sqrt(0.5) + 1e-12);
  }
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { SurfaceCloud(box, 0.0); }, "spacing"));
}

TEST(FitObbPca, ContainsTheTrueBoxForRandomRotations) {
  Rng rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    Obb box;
    box.center = Vec3(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(0, 3));
    box.rotation = RandomRotation(rng);
    box.half = Vec3(rng.Uniform(0.05, 1.0), rng.Uniform(0.05, 1.0), rng.Uniform(0.05, 1.0));
    const double spacing = rng.Uniform(0.05, 0.3);
    const Obb fit = FitObbPca(SurfaceCloud(box, spacing));
    ASSERT_NO_THROW(fit.Validate());
    EXPECT_GT(fit.rotation.determinant(), 0.0);
    // Brute check on the corners: the fit is convex, so it contains the box they span.
    for (const Vec3& c : box.Corners()) ASSERT_TRUE(fit.Contains(c, 1e-9)) << "trial " << trial;
    // And it is a box around the box, not an arbitrary large one: its volume is at most that
    // of the box's bounding sphere's cube.
    const double r = box.half.norm();
    EXPECT_LE(fit.half.prod(), r * r * r + 1e-9) << "trial " << trial;
  }
}

TEST(FitObbPca, RecoversAnElongatedBox) {
  // Distinct spreads along the axes: PCA finds the box's own axes and extents.
  Rng rng(4);
  Obb box;
  box.center = Vec3(2, 3, 1);
  box.rotation = RandomRotation(rng);
  box.half = Vec3(1.2, 0.5, 0.2);
  const Obb fit = FitObbPca(SurfaceCloud(box, 0.05));
  EXPECT_LT((fit.center - box.center).norm(), 1e-9);
  Vec3 sorted = fit.half;
  std::sort(sorted.data(), sorted.data() + 3);
  EXPECT_NEAR(sorted[0], 0.2, 1e-9);
  EXPECT_NEAR(sorted[1], 0.5, 1e-9);
  EXPECT_NEAR(sorted[2], 1.2, 1e-9);
}

TEST(FitObbPca, BadCloudsAreErrors) {
  EXPECT_TRUE(testing::ThrowsErrorWith([] { FitObbPca({}); }, "empty"));
  const std::vector<Vec3> bad = {Vec3(0, 0, 0), Vec3(1, std::nan(""), 0)};
  EXPECT_TRUE(testing::ThrowsErrorWith([&] { FitObbPca(bad); }, "not finite"));
  const std::vector<Vec3> one = {Vec3(1, 2, 3)};
  const Obb b = FitObbPca(one);  // A single point: a tiny valid box around it.
  EXPECT_NO_THROW(b.Validate());
  EXPECT_TRUE(b.Contains(Vec3(1, 2, 3), 1e-12));
}

TEST(CentroidDoor, IsTheVolumeCentroidOfTheIntersection) {
  // Boxes [0,1]^3 and [0.5,2]x[0.2,1]x[-1,1]: the intersection is [0.5,1]x[0.2,1]x[0,1].
  const Piece a =
      Piece::FromPolytope(Polytope::FromAabb(Aabb::FromCorners(Vec3(0, 0, 0), Vec3(1, 1, 1))));
  const Piece b =
      Piece::FromPolytope(Polytope::FromAabb(Aabb::FromCorners(Vec3(0.5, 0.2, -1), Vec3(2, 1, 1))));
  const variants::CentroidDoor door;
  ChebyshevBall ball;
  ball.center = Vec3(0.75, 0.6, 0.5);
  ball.radius = 0.25;
  const Vec3 d = door.Compute(a, b, ball);
  EXPECT_LT((d - Vec3(0.75, 0.6, 0.5)).norm(), 1e-12);
}

TEST(CentroidDoor, EveryDoorLiesInsideBothLeaves) {
  RoadmapOptions ro;
  ro.doors.point = std::make_shared<variants::CentroidDoor>();
  const datasets::Scenario sc = testing::ReducedCluster();
  auto s = testing::BuildClusterRoadmap(sc, ro);
  const DynamicRoadmap& rm = *s.roadmap;
  std::size_t doors = 0, off_centre = 0;
  for (NodeId id : rm.hierarchy().Leaves()) {
    for (const GraphEdge& e : rm.graph().Neighbors(id)) {
      ++doors;
      EXPECT_LE(rm.hierarchy()[id].piece.poly.MaxViolation(e.door), 1e-9);
      EXPECT_LE(rm.hierarchy()[e.other].piece.poly.MaxViolation(e.door), 1e-9);
      // Not the largest ball's centre in general (the test would otherwise pass vacuously).
      Rng rng(1);
      LpWorkspace ws;
      const ChebyshevBall ball = ChebyshevOfIntersection(
          rm.hierarchy()[id].piece.poly, rm.hierarchy()[e.other].piece.poly, rng, ws);
      if ((ball.center - e.door).norm() > 1e-6) ++off_centre;
    }
  }
  EXPECT_GT(doors, 50U);
  EXPECT_GT(off_centre, doors / 2);
}

}  // namespace
}  // namespace dfsr
