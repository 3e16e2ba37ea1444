// Every stabbing index against a brute-force scan on hard inputs: boxes on a coarse grid (so
// faces are shared and queries land exactly on faces and corners), zero-thickness boxes,
// duplicates, degenerate query boxes, large coordinates, and the empty index.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr::variants {
namespace {

/// Registered names plus non-default parameters that change the structure.
std::vector<std::string> Specs() {
  RegisterBuiltinVariants();
  std::vector<std::string> specs = StabbingIndexes().names();
  specs.push_back("segment_tree(leaf=1)");
  specs.push_back("segment_tree(leaf=64)");
  specs.push_back("rtree(max_elements=4)");
  specs.push_back("embree_bvh(quality=low)");
  return specs;
}

/// A coordinate on a grid of `step`, so that equal coordinates are frequent.
double Snap(Rng& rng, double lo, double hi, double step) {
  return lo + step * static_cast<double>(rng.Below(static_cast<std::uint64_t>((hi - lo) / step)));
}

Vec3 GridPoint(Rng& rng, const Vec3& origin, double extent, double step) {
  return origin + Vec3(Snap(rng, 0, extent, step), Snap(rng, 0, extent, step),
                       Snap(rng, 0, extent / 5, step));
}

std::vector<Aabb> HardBoxes(Rng& rng, int n, const Vec3& origin, double extent,
                            double step = 0.25) {
  std::vector<Aabb> boxes;
  while (static_cast<int>(boxes.size()) < n) {
    const Vec3 lo = GridPoint(rng, origin, extent, step);
    Vec3 size(Snap(rng, 0, 3, step), Snap(rng, 0, 3, step), Snap(rng, 0, 2, step));
    if (rng.Below(4) == 0) size[static_cast<int>(rng.Below(3))] = 0.0;  // Flat box.
    boxes.push_back(Aabb::FromCorners(lo, lo + size));
    if (rng.Below(10) == 0) boxes.push_back(boxes.back());  // Duplicate.
    if (rng.Below(10) == 0) {                               // Shares a face.
      Aabb b = boxes.back();
      const int axis = static_cast<int>(rng.Below(3));
      b.lo[axis] = b.hi[axis];
      b.hi[axis] += step;
      boxes.push_back(b);
    }
  }
  boxes.resize(n);
  return boxes;
}

/// Points exactly on corners, faces and inside boxes, plus grid points and random ones.
Vec3 HardPoint(Rng& rng, const std::vector<Aabb>& boxes, const Vec3& origin, double extent) {
  switch (rng.Below(4)) {
    case 0:
      return GridPoint(rng, origin, extent, 0.25);
    case 1:
      return origin + Vec3(rng.Uniform(-1, extent + 1), rng.Uniform(-1, extent + 1),
                           rng.Uniform(-1, extent / 5 + 1));
    default: {
      const Aabb& b = boxes[rng.Below(boxes.size())];
      Vec3 p;
      for (int a = 0; a < 3; ++a) {
        const std::uint64_t k = rng.Below(3);
        p[a] = k == 0 ? b.lo[a] : k == 1 ? b.hi[a] : rng.Uniform(b.lo[a], b.hi[a]);
      }
      return p;
    }
  }
}

Aabb HardQueryBox(Rng& rng, const std::vector<Aabb>& boxes, const Vec3& origin, double extent) {
  const Vec3 p = HardPoint(rng, boxes, origin, extent);
  Vec3 size(Snap(rng, 0, 2, 0.25), Snap(rng, 0, 2, 0.25), Snap(rng, 0, 1, 0.25));
  if (rng.Below(3) == 0) size[static_cast<int>(rng.Below(3))] = 0.0;
  if (rng.Below(10) == 0) size.setZero();  // A point as a box.
  return Aabb::FromCorners(p, p + size);
}

void ExpectAgreesWithScan(const std::vector<Aabb>& boxes, const Vec3& origin, double extent,
                          int queries, std::uint64_t seed) {
  for (const std::string& spec : Specs()) {
    const auto index = StabbingIndexes().Create(spec);
    index->Build(boxes);
    Rng rng(seed);
    std::vector<int> got, want;
    for (int q = 0; q < queries; ++q) {
      const Vec3 p = HardPoint(rng, boxes, origin, extent);
      got.clear();
      want.clear();
      index->QueryPoint(p, got);
      for (std::size_t i = 0; i < boxes.size(); ++i)
        if (boxes[i].Contains(p)) want.push_back(static_cast<int>(i));
      ASSERT_EQ(got, want) << spec << " point " << p.transpose();
      const Aabb b = HardQueryBox(rng, boxes, origin, extent);
      got.clear();
      want.clear();
      index->QueryBox(b, got);
      for (std::size_t i = 0; i < boxes.size(); ++i)
        if (boxes[i].Overlaps(b)) want.push_back(static_cast<int>(i));
      ASSERT_EQ(got, want) << spec << " box " << b.lo.transpose() << " / " << b.hi.transpose();
    }
  }
}

TEST(StabbingIndexTest, HardBoxesAt1e3) {
  Rng rng(1);
  const Vec3 origin(0, 0, 0);
  ExpectAgreesWithScan(HardBoxes(rng, 1000, origin, 30), origin, 30, 1000, 2);
}

TEST(StabbingIndexTest, HardBoxesAt1e4) {
  Rng rng(3);
  const Vec3 origin(0, 0, 0);
  ExpectAgreesWithScan(HardBoxes(rng, 10000, origin, 60), origin, 60, 300, 4);
}

// Far from the origin, on a grid of 0.1 m (not a float), rounding to float moves faces and
// the query sphere: with the padding removed, 14 % of such box queries missed a box.
TEST(StabbingIndexTest, LargeCoordinates) {
  Rng rng(5);
  const Vec3 origin(1e5, -2e5, 3e4);
  ExpectAgreesWithScan(HardBoxes(rng, 2000, origin, 40, 0.1), origin, 40, 500, 6);
}

TEST(StabbingIndexTest, AllBoxesEqualAndPointBoxes) {
  std::vector<Aabb> boxes(50, Aabb::FromCorners(Vec3(1, 1, 1), Vec3(2, 2, 2)));
  for (int i = 0; i < 50; ++i) boxes.push_back(Aabb::FromCorners(Vec3(1, 1, 1), Vec3(1, 1, 1)));
  ExpectAgreesWithScan(boxes, Vec3(0, 0, 0), 5, 300, 7);
}

TEST(StabbingIndexTest, EmptyIndexAnswersNothing) {
  for (const std::string& spec : Specs()) {
    const auto index = StabbingIndexes().Create(spec);
    index->Build({});
    std::vector<int> out;
    index->QueryPoint(Vec3(0, 0, 0), out);
    index->QueryBox(Aabb::FromCorners(Vec3(-1, -1, -1), Vec3(1, 1, 1)), out);
    EXPECT_TRUE(out.empty()) << spec;
    EXPECT_EQ(index->size(), 0u) << spec;
  }
}

TEST(StabbingIndexTest, RebuildReplacesTheBoxes) {
  for (const std::string& spec : Specs()) {
    const auto index = StabbingIndexes().Create(spec);
    const std::vector<Aabb> first{Aabb::FromCorners(Vec3(0, 0, 0), Vec3(1, 1, 1))};
    const std::vector<Aabb> second{Aabb::FromCorners(Vec3(5, 5, 5), Vec3(6, 6, 6)),
                                   Aabb::FromCorners(Vec3(0, 0, 0), Vec3(1, 1, 1))};
    index->Build(first);
    index->Build(second);
    std::vector<int> out;
    index->QueryPoint(Vec3(1, 1, 1), out);
    EXPECT_EQ(out, std::vector<int>{1}) << spec;
  }
}

TEST(StabbingIndexTest, SpecsAreCanonical) {
  RegisterBuiltinVariants();
  for (const auto& e : StabbingIndexes().entries())
    EXPECT_EQ(StabbingIndexes().Create(e.name)->spec(), StabbingIndexes().Canonical(e.name));
  EXPECT_EQ(StabbingIndexes().Create("segment_tree(leaf=3)")->spec(), "segment_tree(leaf=3)");
  EXPECT_THROW(StabbingIndexes().Create("embree_bvh(quality=best)"), Error);
  EXPECT_THROW(StabbingIndexes().Create("rtree(max_elements=2)"), Error);
}

}  // namespace
}  // namespace dfsr::variants
