// Bit-for-bit comparison of polytope geometry, for tests of code that must not change a
// result in the last bit (a faster clip or finish against the reference path).
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "dfsr/geometry/polytope_geometry.hpp"

namespace dfsr::testing {

inline bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
inline bool SameBits(const Vec3& a, const Vec3& b) {
  return SameBits(a.x(), b.x()) && SameBits(a.y(), b.y()) && SameBits(a.z(), b.z());
}

/// Vertices, faces (row, loop start, loop), box, volume, centroid and radius equal bit for bit.
inline void ExpectSameBits(const PolytopeGeometry& a, const PolytopeGeometry& b,
                           const std::string& what) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size()) << what;
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
    ASSERT_TRUE(SameBits(a.vertices[i], b.vertices[i])) << what << ": vertex " << i;
  ASSERT_EQ(a.faces.size(), b.faces.size()) << what;
  for (std::size_t f = 0; f < a.faces.size(); ++f) {
    EXPECT_EQ(a.faces[f].row, b.faces[f].row) << what;
    EXPECT_EQ(a.faces[f].first, b.faces[f].first) << what;
    const auto la = a.Loop(a.faces[f]);
    const auto lb = b.Loop(b.faces[f]);
    ASSERT_EQ(std::vector<int>(la.begin(), la.end()), std::vector<int>(lb.begin(), lb.end()))
        << what << ": face " << f;
  }
  EXPECT_TRUE(SameBits(a.aabb.lo, b.aabb.lo) && SameBits(a.aabb.hi, b.aabb.hi)) << what;
  EXPECT_TRUE(SameBits(a.volume, b.volume)) << what;
  EXPECT_TRUE(SameBits(a.centroid, b.centroid)) << what;
  EXPECT_TRUE(SameBits(a.radius, b.radius)) << what;
}

}  // namespace dfsr::testing
