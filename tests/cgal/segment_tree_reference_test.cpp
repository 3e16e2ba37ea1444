// dfsr's segment_tree stabbing index against CGAL's multi-level Segment_tree_3.
//
// CGAL's intervals and windows are half-open, [lo, hi): a closed box [lo, hi] is inserted as
// [lo, next(hi)), and a point query is the window [p, next(p)) (the degenerate window that
// holds only p), where next() is the next double up. Then half-open overlap on doubles is
// exactly closed containment / overlap.
#include <gtest/gtest.h>

#include <CGAL/Range_segment_tree_traits.h>
#include <CGAL/Segment_tree_k.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <list>
#include <vector>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/variants/segment_tree_stabbing.hpp"

namespace dfsr {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Traits = CGAL::Segment_tree_map_traits_3<K, int>;
using CgalTree = CGAL::Segment_tree_3<Traits>;
using Interval = Traits::Interval;
using Pure = Traits::Pure_interval;
using Point = K::Point_3;

double Next(double v) { return std::nextafter(v, std::numeric_limits<double>::infinity()); }
Point ToCgal(const Vec3& p) { return {p.x(), p.y(), p.z()}; }
Point NextUp(const Vec3& p) { return {Next(p.x()), Next(p.y()), Next(p.z())}; }

/// Closed box as CGAL's half-open interval.
Interval Closed(const Aabb& b, int id) { return {Pure(ToCgal(b.lo), NextUp(b.hi)), id}; }

std::vector<int> CgalWindow(const CgalTree& tree, const Interval& window) {
  std::list<Interval> found;
  // window_query is const in effect but not declared so.
  const_cast<CgalTree&>(tree).window_query(window, std::back_inserter(found));
  std::vector<int> ids;
  for (const Interval& i : found) ids.push_back(i.second);
  std::sort(ids.begin(), ids.end());
  return ids;
}

double Snap(Rng& rng, double extent) {
  return 0.5 * static_cast<double>(rng.Below(static_cast<std::uint64_t>(2 * extent)));
}

TEST(SegmentTreeReference, AgreesWithCgalSegmentTree3) {
  Rng rng(11);
  std::vector<Aabb> boxes;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 lo(Snap(rng, 30), Snap(rng, 30), Snap(rng, 6));
    Vec3 size(Snap(rng, 3), Snap(rng, 3), Snap(rng, 2));
    if (rng.Below(4) == 0) size[static_cast<int>(rng.Below(3))] = 0.0;  // Flat box.
    boxes.push_back(Aabb::FromCorners(lo, lo + size));
    if (rng.Below(10) == 0) boxes.push_back(boxes.back());  // Duplicate.
  }
  std::list<Interval> input;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    input.push_back(Closed(boxes[i], static_cast<int>(i)));
  const CgalTree cgal(input.begin(), input.end());
  variants::SegmentTreeStabbing ours(8);
  ours.Build(boxes);

  int on_boundary = 0;  // Queries whose answer half-open semantics would change.
  for (int q = 0; q < 1000; ++q) {
    // Half the points on box corners or faces, half on the grid.
    Vec3 p(Snap(rng, 31), Snap(rng, 31), Snap(rng, 7));
    if (q % 2 == 0) {
      const Aabb& b = boxes[rng.Below(boxes.size())];
      for (int a = 0; a < 3; ++a) p[a] = rng.Below(2) == 0 ? b.lo[a] : b.hi[a];
    }
    const std::vector<int> want = CgalWindow(cgal, {Pure(ToCgal(p), NextUp(p)), -1});
    std::vector<int> got;
    ours.QueryPoint(p, got);
    ASSERT_EQ(got, want) << "point " << p.transpose();
    for (int id : want)
      if ((boxes[id].hi.array() == p.array()).any()) {
        ++on_boundary;
        break;
      }

    const Aabb w = Aabb::FromCorners(p, p + Vec3(Snap(rng, 2), Snap(rng, 2), Snap(rng, 1)));
    got.clear();
    ours.QueryBox(w, got);
    ASSERT_EQ(got, CgalWindow(cgal, {Pure(ToCgal(w.lo), NextUp(w.hi)), -1}))
        << "box " << w.lo.transpose() << " / " << w.hi.transpose();
  }
  EXPECT_GT(on_boundary, 100);  // The test does exercise the closed upper faces.
}

}  // namespace
}  // namespace dfsr
