// Node::centroid_depth, the centroid's ball radius a node keeps so that the piece-radius test
// and the meet certificates do not recompute it: after events that make, revive (former leaves
// kept unchanged) and recycle nodes, every node that holds a piece holds that piece's own value,
// bit for bit; and HullBallsProveMeet given the value says what it says computing it.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "dfsr/geometry/obb.hpp"
#include "random_polytopes.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr {
namespace {

// Written out, not CentroidDepth: the value the nodes must hold.
double DepthOf(const Piece& p) { return -p.poly.MaxViolation(p.geometry.centroid); }

TEST(CentroidDepth, EveryNodeKeepsItsPiecesOwnValue) {
  auto s = testing::BuildSmallRoadmap(5);
  DynamicRoadmap& rm = *s.roadmap;
  const int a = rm.AddObstacle();
  const int b = rm.AddObstacle();
  Rng rng(41);
  std::size_t unchanged = 0, checked = 0;
  for (int event = 0; event < 16; ++event) {
    // `a` moves along its own x axis (yaw 0): its other faces' planes stay bit-identical, so
    // restored nodes keep former leaves; `b` jumps.
    rm.Restore(std::vector<int>{a, b});
    rm.Place(a, Obb::FromYaw(Vec3(2.0 + 0.1 * event, 3.0, 1.5), 0.0, Vec3(0.4, 0.3, 0.5)));
    unchanged += rm.last_counters().pieces_unchanged;
    rm.Place(b, Obb::FromYaw(Vec3(rng.Uniform(1, 7), rng.Uniform(1, 7), rng.Uniform(0.5, 2.5)),
                             rng.Uniform(-3, 3), Vec3(0.3, 0.25, 0.5)));
    rm.UpdateGraph();
    const Hierarchy& h = rm.hierarchy();
    for (std::size_t id = 0; id < h.capacity(); ++id) {
      const Node& n = h[static_cast<NodeId>(id)];
      if (!n.alive || n.piece.empty()) continue;
      ASSERT_TRUE(n.centroid_depth.has_value()) << "node " << id << " event " << event;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(*n.centroid_depth),
                std::bit_cast<std::uint64_t>(DepthOf(n.piece)))
          << "node " << id << " event " << event;
      ++checked;
    }
  }
  EXPECT_GT(unchanged, 0u);  // Former leaves were revived, with the value of their first life.
  EXPECT_GT(checked, 1000u);
}

TEST(CentroidDepth, HullBallsGivenTheValueSayWhatTheySayComputingIt) {
  Rng rng(43);
  int proven = 0;
  for (int t = 0; t < 3000; ++t) {
    const Piece p = Piece::FromPolytope(testing::RandomTangentSolid(rng, Vec3::Zero(), 10, 0.5));
    if (p.empty()) continue;
    const Obb box = Obb::FromYaw(
        p.geometry.centroid + Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)),
        rng.Uniform(-3, 3), Vec3(rng.Uniform(0.05, 1), rng.Uniform(0.05, 1), rng.Uniform(0.05, 1)));
    const auto faces = box.Faces();
    const auto corners = box.Corners();
    const double tol = rng.Uniform(1e-7, 0.3);
    const bool computed =
        HullBallsProveMeet(p, faces, corners, box.center, box.half.minCoeff(), tol);
    EXPECT_EQ(
        HullBallsProveMeet(p, faces, corners, box.center, box.half.minCoeff(), tol, DepthOf(p)),
        computed);
    proven += computed ? 1 : 0;
  }
  EXPECT_GT(proven, 100);
}

}  // namespace
}  // namespace dfsr
