// Pooled capacities (dfsr/geometry/pooled_capacity.hpp): the rule against a plain reference,
// and a piece's arrays written into a recycled piece's storage without reallocating when the
// new piece is larger than the old one but within the pooled capacity.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "dfsr/geometry/pooled_capacity.hpp"
#include "dfsr/roadmap/piece.hpp"

namespace dfsr {
namespace {

TEST(PooledCapacity, SmallestPowerOfTwoAtLeastEight) {
  for (std::size_t n = 0; n <= 5000; ++n) {
    std::size_t want = 8;
    while (want < n) want *= 2;
    ASSERT_EQ(PooledCapacity(n), want) << n;
  }
}

TEST(PooledCapacity, ReservePooledOnlyGrows) {
  std::vector<int> v;
  ReservePooled(v, 9);
  EXPECT_EQ(v.capacity(), 16u);
  const int* before = v.data();
  ReservePooled(v, 16);  // Fits: no reallocation.
  EXPECT_EQ(v.data(), before);
  ReservePooled(v, 17);
  EXPECT_EQ(v.capacity(), 32u);
}

// A triangular prism (6 vertices, 5 faces, 18 loop entries) given back, then a box piece
// (8, 6, 24; 6 rows) clipped, or copied by a cut that misses it: the box is written into the
// prism's arrays. With arrays sized exactly to the prism every one would reallocate.
TEST(PooledCapacity, LargerPieceReusesRecycledStorage) {
  std::thread([] {  // A thread of its own: its pools start empty.
    const Piece box = Piece::FromPolytope(Polytope::FromAabb({Vec3::Zero(), Vec3(2, 2, 2)}));
    Polytope prism_rows = Polytope::FromAabb({Vec3::Zero(), Vec3(2, 2, 2)});
    prism_rows.AddRow(Vec3(1, 1, 0), 2);  // Through the diagonal of the x-y square.
    const Halfspace halves[] = {{Vec3::UnitX(), 1.0}, {Vec3::UnitX(), 5.0}};  // Cuts; misses.
    for (const Halfspace& cut : halves) {
      Piece prism = Piece::FromPolytope(prism_rows);
      ASSERT_EQ(prism.geometry.vertices.size(), 6u);
      ASSERT_EQ(prism.poly.size(), 5u);
      const void* vertices = prism.geometry.vertices.data();
      const void* faces = prism.geometry.faces.data();
      const void* loops = prism.geometry.loops.data();
      const void* rows = prism.poly.rows().data();
      RecyclePieceStorage(std::move(prism));
      std::vector<Piece> out;
      box.ClippedEach({&cut, 1}, out);
      ASSERT_EQ(out.size(), 1u);
      const Piece& q = out[0];
      ASSERT_EQ(q.geometry.vertices.size(), 8u);
      ASSERT_EQ(q.geometry.faces.size(), 6u);
      ASSERT_EQ(q.poly.size(), 6u);
      EXPECT_EQ(static_cast<const void*>(q.geometry.vertices.data()), vertices);
      EXPECT_EQ(static_cast<const void*>(q.geometry.faces.data()), faces);
      EXPECT_EQ(static_cast<const void*>(q.geometry.loops.data()), loops);
      EXPECT_EQ(static_cast<const void*>(q.poly.rows().data()), rows);
    }
  })
      .join();
}

}  // namespace
}  // namespace dfsr
