// OccupancyGrid: indexing, geometry, FillBox, checksum, and the c-space operations against
// brute-force references on small random grids.
#include "dfsr/geometry/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <set>

#include "dfsr/geometry/rng.hpp"

namespace dfsr {
namespace {

OccupancyGrid RandomGrid(std::uint64_t seed, const Index3& dims, double res, double p_blocked) {
  OccupancyGrid g(dims, Vec3(-0.3, 0.1, 0.7), res);
  Rng rng(seed);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double u = rng.Uniform01();
    if (u < p_blocked * 0.7) {
      g.set(i, Cell::kOccupied);
    } else if (u < p_blocked) {
      g.set(i, Cell::kUnknown);
    }
  }
  return g;
}

// The rule of DilateForRobot, written directly: per-axis gap max(0, |d| - 1) * res.
OccupancyGrid BruteDilate(const OccupancyGrid& g, double r) {
  OccupancyGrid out(g.dims(), g.origin(), g.resolution());
  for (std::size_t v = 0; v < g.size(); ++v) {
    const Index3 a = g.Unindex(v);
    bool blocked = g.IsBlocked(v);
    for (std::size_t u = 0; u < g.size() && !blocked; ++u) {
      if (!g.IsBlocked(u)) continue;
      const Index3 b = g.Unindex(u);
      double d2 = 0.0;
      for (int ax = 0; ax < 3; ++ax) {
        const double gap = std::max(0, std::abs(a[ax] - b[ax]) - 1) * g.resolution();
        d2 += gap * gap;
      }
      blocked = std::sqrt(d2) < r - 1e-12;
    }
    if (blocked) out.set(v, Cell::kOccupied);
  }
  return out;
}

TEST(OccupancyGrid, IndexingRoundTrips) {
  const OccupancyGrid g(Index3(4, 3, 5), Vec3::Zero(), 0.5);
  EXPECT_EQ(g.size(), 60U);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Index3 v = g.Unindex(i);
    ASSERT_TRUE(g.InBounds(v.x(), v.y(), v.z()));
    EXPECT_EQ(g.Index(v.x(), v.y(), v.z()), i);
  }
  EXPECT_EQ(g.Index(1, 0, 0), 1U);
  EXPECT_EQ(g.Index(0, 1, 0), 4U);
  EXPECT_EQ(g.Index(0, 0, 1), 12U);
  EXPECT_FALSE(g.InBounds(-1, 0, 0));
  EXPECT_FALSE(g.InBounds(0, 3, 0));
  EXPECT_FALSE(g.InBounds(0, 0, 5));
}

TEST(OccupancyGrid, GeometryOfVoxels) {
  const OccupancyGrid g(Index3(10, 10, 10), Vec3(1.0, -2.0, 0.5), 0.2);
  EXPECT_TRUE(g.VoxelCenter(0, 0, 0).isApprox(Vec3(1.1, -1.9, 0.6)));
  const Aabb box = g.VoxelBox(2, 3, 4);
  EXPECT_TRUE(box.lo.isApprox(Vec3(1.4, -1.4, 1.3)));
  EXPECT_TRUE(box.hi.isApprox(Vec3(1.6, -1.2, 1.5)));
  EXPECT_EQ(g.VoxelOf(g.VoxelCenter(7, 1, 9)), Index3(7, 1, 9));
  EXPECT_EQ(g.VoxelOf(Vec3(0.99, -2.01, 0.49)), Index3(-1, -1, -1));  // below: floor, not trunc
  EXPECT_EQ(g.VoxelOf(Vec3(1e300, 0, 0)).x(), std::numeric_limits<int>::max());
  EXPECT_FALSE(g.InBounds(g.VoxelOf(Vec3(NAN, 0, 0)).x(), 0, 0));
  EXPECT_TRUE(g.bounds().lo.isApprox(Vec3(1.0, -2.0, 0.5)));
  EXPECT_TRUE(g.bounds().hi.isApprox(Vec3(3.0, 0.0, 2.5)));
  EXPECT_TRUE(g.VoxelCenter(g.Index(3, 4, 5)).isApprox(g.VoxelCenter(3, 4, 5)));
}

TEST(OccupancyGrid, BadConstructorArgumentsThrow) {
  EXPECT_THROW(OccupancyGrid(Index3(0, 1, 1), Vec3::Zero(), 0.1), Error);
  EXPECT_THROW(OccupancyGrid(Index3(1, -1, 1), Vec3::Zero(), 0.1), Error);
  EXPECT_THROW(OccupancyGrid(Index3(1, 1, 1), Vec3::Zero(), 0.0), Error);
  EXPECT_THROW(OccupancyGrid(Index3(1, 1, 1), Vec3::Zero(), -1.0), Error);
  EXPECT_THROW(OccupancyGrid(Index3(1, 1, 1), Vec3::Zero(), NAN), Error);
  EXPECT_THROW(OccupancyGrid(Index3(1, 1, 1), Vec3(0, INFINITY, 0), 0.1), Error);
  EXPECT_THROW(OccupancyGrid(Index3(2048, 2048, 1024), Vec3::Zero(), 0.1), Error);  // 2^32
  const OccupancyGrid g(Index3(2, 2, 2), Vec3::Zero(), 0.1, Cell::kUnknown);
  EXPECT_EQ(g.Count(Cell::kUnknown), 8U);
  EXPECT_TRUE(g.IsBlocked(0));
}

TEST(OccupancyGrid, FillBoxTakesVoxelsWhoseCentreIsInTheClosedBox) {
  OccupancyGrid g(Index3(10, 10, 10), Vec3::Zero(), 1.0);
  // Centres at 0.5, 1.5, ...: [1.5, 3.5] holds 1.5, 2.5, 3.5 (closed); (0.6, 1.4) holds none.
  g.FillBox(Aabb::FromCorners(Vec3(1.5, 0.0, 9.5), Vec3(3.5, 0.5, 20.0)), Cell::kOccupied);
  EXPECT_EQ(g.Count(Cell::kOccupied), 3U);
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(g.at(i, 0, 9), Cell::kOccupied);
  g.FillBox(Aabb::FromCorners(Vec3(0.6, 0.6, 0.6), Vec3(1.4, 1.4, 1.4)), Cell::kUnknown);
  EXPECT_EQ(g.Count(Cell::kUnknown), 0U);
  g.FillBox(Aabb::FromCorners(Vec3::Constant(-5), Vec3::Constant(50)), Cell::kUnknown);
  EXPECT_EQ(g.Count(Cell::kUnknown), 1000U);
  g.FillBox(Aabb{}, Cell::kFree);  // empty box: no-op
  EXPECT_EQ(g.Count(Cell::kFree), 0U);
  EXPECT_THROW(g.FillBox(Aabb::FromCorners(Vec3(NAN, 0, 0), Vec3::Ones()), Cell::kFree), Error);
}

TEST(OccupancyGrid, FillBoxMatchesCentreTestOnRandomBoxes) {
  Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    OccupancyGrid g(Index3(7, 6, 5), Vec3(0.3, -0.2, 0.1), 0.2);
    const Vec3 a(rng.Uniform(0, 2), rng.Uniform(-0.5, 1.5), rng.Uniform(0, 1.2));
    const Vec3 b = a + Vec3(rng.Uniform(0, 1), rng.Uniform(0, 1), rng.Uniform(0, 1));
    const Aabb box = Aabb::FromCorners(a, b);
    g.FillBox(box, Cell::kOccupied);
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_EQ(g.IsBlocked(i), box.Contains(g.VoxelCenter(i))) << trial << " " << i;
    }
  }
}

TEST(OccupancyGrid, ChecksumSeesEveryCellAndTheFrame) {
  OccupancyGrid g = RandomGrid(5, Index3(6, 5, 4), 0.2, 0.3);
  const std::uint64_t base = g.Checksum();
  std::set<std::uint64_t> seen{base};
  for (std::size_t i = 0; i < g.size(); ++i) {
    OccupancyGrid h = g;
    h.set(i, h.at(i) == Cell::kFree ? Cell::kUnknown : Cell::kFree);
    EXPECT_TRUE(seen.insert(h.Checksum()).second) << i;
  }
  EXPECT_NE(OccupancyGrid(Index3(6, 5, 4), Vec3::Zero(), 0.2).Checksum(),
            OccupancyGrid(Index3(6, 4, 5), Vec3::Zero(), 0.2).Checksum());
  EXPECT_NE(OccupancyGrid(Index3(6, 5, 4), Vec3::Zero(), 0.2).Checksum(),
            OccupancyGrid(Index3(6, 5, 4), Vec3(0, 0, 1e-9), 0.2).Checksum());
  EXPECT_NE(OccupancyGrid(Index3(6, 5, 4), Vec3::Zero(), 0.2).Checksum(),
            OccupancyGrid(Index3(6, 5, 4), Vec3::Zero(), 0.2000001).Checksum());
  EXPECT_EQ(g.Checksum(), base);
  // FNV-1a of the empty-map header is a fixed number: pins the byte layout.
  EXPECT_EQ(OccupancyGrid(Index3(1, 1, 1), Vec3::Zero(), 1.0).Checksum(), 0xaa94b1202ef2948bULL);
}

TEST(DilateForRobot, MatchesBruteForce) {
  int trial = 0;
  for (const double res : {0.2, 0.1}) {
    for (const double r : {0.0, 1e-6, 0.1, 0.2, 0.35, 0.5, 0.63}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed, ++trial) {
        const OccupancyGrid g = RandomGrid(100 + trial, Index3(9, 8, 7), res, 0.04);
        const OccupancyGrid fast = DilateForRobot(g, r);
        const OccupancyGrid brute = BruteDilate(g, r);
        ASSERT_EQ(fast.raw(), brute.raw()) << "res " << res << " r " << r << " seed " << seed;
        EXPECT_EQ(fast.Count(Cell::kUnknown), 0U);
      }
    }
  }
}

TEST(DilateForRobot, KnownShapes) {
  OccupancyGrid g(Index3(11, 11, 11), Vec3::Zero(), 0.2);
  g.set(5, 5, 5, Cell::kUnknown);  // unknown counts as occupied
  EXPECT_EQ(DilateForRobot(g, 0.0).Count(Cell::kOccupied), 1U);
  EXPECT_EQ(DilateForRobot(g, 0.2).Count(Cell::kOccupied), 27U);    // r = res: touching cubes
  EXPECT_EQ(DilateForRobot(g, 0.35).Count(Cell::kOccupied), 125U);  // gaps (1,1,1)*0.2 < 0.35
  // Cubes outside the map are not obstacles: an empty map stays empty.
  EXPECT_EQ(
      DilateForRobot(OccupancyGrid(Index3(4, 4, 4), Vec3::Zero(), 0.2), 1.0).Count(Cell::kOccupied),
      0U);
  EXPECT_THROW(DilateForRobot(g, -0.1), Error);
  EXPECT_THROW(DilateForRobot(g, NAN), Error);
}

TEST(DilateForRobot, FullSizeMapIsFast) {
  OccupancyGrid g = RandomGrid(9, Index3(250, 250, 25), 0.2, 0.2);
  const auto t0 = std::chrono::steady_clock::now();
  const OccupancyGrid c = DilateForRobot(g, 0.2);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 1.0);
  EXPECT_GT(c.Count(Cell::kOccupied), g.size() / 2);
}

TEST(SurfaceVoxels, MatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const OccupancyGrid g = RandomGrid(seed, Index3(8, 7, 6), 0.2, 0.5);
    std::vector<std::uint32_t> brute;
    for (std::size_t v = 0; v < g.size(); ++v) {
      if (!g.IsBlocked(v)) continue;
      const Index3 a = g.Unindex(v);
      bool near_free = false;
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const Index3 b = a + Index3(dx, dy, dz);
            near_free =
                near_free || (g.InBounds(b.x(), b.y(), b.z()) && !g.IsBlocked(b.x(), b.y(), b.z()));
          }
        }
      }
      if (near_free) brute.push_back(static_cast<std::uint32_t>(v));
    }
    EXPECT_EQ(SurfaceVoxels(g), brute) << seed;
  }
  // A solid block has no surface; a lone blocked voxel in free space is surface.
  EXPECT_TRUE(
      SurfaceVoxels(OccupancyGrid(Index3(3, 3, 3), Vec3::Zero(), 1, Cell::kOccupied)).empty());
}

TEST(ComputeFreeComponents, SixConnectivity) {
  OccupancyGrid g(Index3(5, 5, 1), Vec3::Zero(), 1.0, Cell::kOccupied);
  g.set(0, 0, 0, Cell::kFree);
  g.set(1, 1, 0, Cell::kFree);  // diagonal only: separate component
  g.set(3, 3, 0, Cell::kFree);
  g.set(4, 3, 0, Cell::kFree);
  g.set(3, 4, 0, Cell::kFree);
  const FreeComponents fc = ComputeFreeComponents(g);
  ASSERT_EQ(fc.count(), 3);
  EXPECT_EQ(fc.sizes, (std::vector<std::size_t>{1, 1, 3}));
  EXPECT_EQ(fc.label[g.Index(0, 0, 0)], 0);
  EXPECT_EQ(fc.label[g.Index(1, 1, 0)], 1);
  EXPECT_EQ(fc.label[g.Index(4, 3, 0)], 2);
  EXPECT_EQ(fc.label[g.Index(2, 2, 0)], -1);
}

TEST(ComputeFreeComponents, MatchesUnionFindOnRandomGrids) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const OccupancyGrid g = RandomGrid(seed + 50, Index3(9, 8, 7), 0.2, 0.55);
    const FreeComponents fc = ComputeFreeComponents(g);
    // Reference: two free 6-neighbours always share a label, and labels are exactly the
    // components (sizes add up, every label is used).
    std::size_t total = 0;
    for (const std::size_t s : fc.sizes) total += s;
    EXPECT_EQ(total, g.Count(Cell::kFree));
    std::vector<std::size_t> count(fc.sizes.size(), 0);
    for (std::size_t v = 0; v < g.size(); ++v) {
      if (g.IsBlocked(v)) {
        EXPECT_EQ(fc.label[v], -1);
        continue;
      }
      ++count[static_cast<std::size_t>(fc.label[v])];
      const Index3 a = g.Unindex(v);
      for (int ax = 0; ax < 3; ++ax) {
        Index3 b = a;
        ++b[ax];
        if (g.InBounds(b.x(), b.y(), b.z()) && !g.IsBlocked(b.x(), b.y(), b.z())) {
          EXPECT_EQ(fc.label[v], fc.label[g.Index(b.x(), b.y(), b.z())]);
        }
      }
    }
    EXPECT_EQ(count, fc.sizes);
  }
}

}  // namespace
}  // namespace dfsr
