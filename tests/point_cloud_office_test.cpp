// A real scan end to end: office1.pcd (a Kinect scan from PCL's test data, binary_compressed,
// camera frame) to a grid, a c-space and an exactly safe static roadmap.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "dfsr/datasets/point_cloud_map.hpp"
#include "dfsr/roadmap/safety.hpp"
#include "support/real_maps.hpp"
#include "support/roadmap_fixture.hpp"

namespace dfsr::datasets {
namespace {

using testing::kOffice1;

TEST(Office1, CameraFrameScanGivesAnExactlySafeRoadmap) {
  DFSR_SKIP_WITHOUT(kOffice1);
  PointCloudMapOptions o;
  o.up_axis = UpAxis::kMinusY;  // camera frame: y down, z forward
  o.resolution = 0.1;
  o.unobserved = Unobserved::kFree;
  o.add_ground = true;
  o.add_ceiling = true;
  // Keep what lies within 5 m of the camera (the world y axis is the camera's depth axis).
  o.crop = Aabb{Vec3(-10, 0, -10), Vec3(10, 5.0, 10)};
  PointCloudMapInfo info;
  const OccupancyGrid grid = LoadPointCloudMap(kOffice1.string(), o, &info);
  EXPECT_EQ(info.points_read, 307200U);  // 640 x 480
  EXPECT_EQ(info.points_read - info.non_finite_skipped, 254456U);
  EXPECT_GT(info.cropped_out, 0U);
  EXPECT_LT(info.cropped_out, 254456U / 2);
  EXPECT_GT(info.outliers_removed, 0U);
  // Upright: the scan's depth (camera z, 1.8-5.4 m) is now the map's y extent.
  EXPECT_GT(info.bounds.Size().y(), 2.9);
  EXPECT_LT(info.bounds.Size().y(), 3.4);
  EXPECT_NEAR(info.shift.y(), 1.8, 0.11);
  EXPECT_GT(info.voxels_occupied, 5000U);
  EXPECT_EQ(info.voxels_occupied + info.voxels_free, grid.size());
  RecordProperty("voxels", std::to_string(grid.size()));
  RecordProperty("occupied", std::to_string(info.voxels_occupied));
  RecordProperty("outliers", std::to_string(info.outliers_removed));

  const CspaceMap cspace = CspaceMap::Build(grid, 0.15);
  variants::RegisterBuiltinVariants();
  PolyhedronizationOptions po;
  po.seed = 3;
  po.target_coverage = 0.85;
  po.box_half = Vec3(1.0, 1.0, 1.0);
  po.max_samples = 3000;
  const auto generator = variants::SeedGenerators().Create("rils");
  const PolyhedronizationResult poly = Polyhedronize(cspace, *generator, po);
  ASSERT_GT(poly.polytopes.size(), 5U);
  EXPECT_GT(poly.coverage, 0.8);
  for (std::size_t p = 0; p < poly.polytopes.size(); ++p) {
    EXPECT_EQ(StaticViolations(poly.polytopes[p], cspace), 0U) << "polytope " << p;
  }
  std::cout << "office1: " << info.points_read << " points, " << info.non_finite_skipped
            << " non-finite, " << info.cropped_out << " cropped out, " << info.outliers_removed
            << " outlier voxels, grid " << grid.dims().transpose() << " shift "
            << info.shift.transpose() << " (" << info.voxels_occupied << " occupied, "
            << info.voxels_free << " free), c-space free " << cspace.grid.Count(Cell::kFree) << ", "
            << poly.polytopes.size() << " polytopes, coverage " << poly.coverage << ", "
            << poly.seconds << " s\n";
}

}  // namespace
}  // namespace dfsr::datasets
