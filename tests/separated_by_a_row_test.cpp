// SeparatedByARow with an inner point (the other solid's centroid, which settles rows that hold
// it deep inside without the vertex scan) answers exactly as without it, on random pairs of
// polytopes near, touching and apart, and for margins from 0 to wider than the pieces.
#include <gtest/gtest.h>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/roadmap/piece.hpp"
#include "random_polytopes.hpp"

namespace dfsr {
namespace {

// A random bounded polytope around c: 10 random tangent planes inside a 2 m box.
Piece RandomSolid(Rng& rng, const Vec3& c) {
  return Piece::FromPolytope(testing::RandomTangentSolid(rng, c, 10, 0.3));
}

TEST(SeparatedByARow, InnerPointGivesTheSameAnswers) {
  Rng rng(20261223);
  int separated = 0, not_separated = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Piece a = RandomSolid(rng, Vec3::Zero());
    const Vec3 offset(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    const Piece b = RandomSolid(rng, offset);
    ASSERT_FALSE(a.empty());
    ASSERT_FALSE(b.empty());
    for (const double margin : {0.0, 1e-3, 0.05, 0.5, 3.0}) {
      const bool want = SeparatedByARow(a.poly.rows(), b.geometry.vertices, margin);
      const bool got =
          SeparatedByARow(a.poly.rows(), b.geometry.vertices, margin, &b.geometry.centroid);
      ASSERT_EQ(got, want) << "trial " << trial << " margin " << margin;
      (want ? separated : not_separated) += 1;
    }
  }
  // Both answers occur often: the comparison tests something.
  EXPECT_GT(separated, 1000);
  EXPECT_GT(not_separated, 1000);
}

}  // namespace
}  // namespace dfsr
