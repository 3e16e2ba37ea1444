// Map preparation for every format: the crop box (and its refusals: empty, inverted, NaN), the
// isolated-voxel outlier filter, ground and ceiling slabs, as grid functions and through
// LoadMap's options on raw voxel files and Debian's geb079.bt, with what LoadMap reports.
#include "dfsr/datasets/map_preparation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dfsr/datasets/map_loader.hpp"
#include "dfsr/datasets/map_scenario.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "support/expect_error.hpp"
#include "support/real_maps.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr::datasets {
namespace {

using dfsr::testing::ThrowsErrorWith;

/// A 10 x 8 x 6 grid of 0.5 m voxels at (1, 2, 3): free, with an occupied 2 x 2 x 6 pillar at
/// i, j in {4, 5} and one lone occupied voxel at (1, 1, 2).
OccupancyGrid Room() {
  OccupancyGrid g(Index3(10, 8, 6), Vec3(1, 2, 3), 0.5);
  for (int k = 0; k < 6; ++k)
    for (int j = 4; j < 6; ++j)
      for (int i = 4; i < 6; ++i) g.set(i, j, k, Cell::kOccupied);
  g.set(1, 1, 2, Cell::kOccupied);
  return g;
}

TEST(CropBox, BadBoxesAreRefusedNamingTheFault) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(ThrowsErrorWith(
      [&] {
        CheckCropBox(Aabb{Vec3(0, 0, 0), Vec3(1, nan, 1)}, "m");
      },
      "m: crop box (0, 0, 0) to (1, nan, 1) is not finite"));
  EXPECT_TRUE(ThrowsErrorWith(
      [&] {
        CheckCropBox(Aabb{Vec3(0, 0, 0), Vec3(1, 1, -std::numeric_limits<double>::infinity())},
                     "m");
      },
      "not finite"));
  EXPECT_TRUE(ThrowsErrorWith(
      [&] {
        CheckCropBox(Aabb{Vec3(0, 2, 0), Vec3(1, 1, 1)}, "m");
      },
      "is inverted along y"));
  EXPECT_TRUE(ThrowsErrorWith(
      [&] {
        CheckCropBox(Aabb{Vec3(0, 0, 1), Vec3(1, 1, 1)}, "m");
      },
      "is empty (no thickness along z)"));
  EXPECT_TRUE(ThrowsErrorWith([&] { CheckCropBox(Aabb{}, "m"); }, "not finite"));
  EXPECT_NO_THROW(CheckCropBox(Aabb{Vec3(0, 0, 0), Vec3(1, 1, 1)}, "m"));
}

TEST(CropGrid, KeepsTheVoxelsThatOverlapTheBoxOnTheSameLattice) {
  const OccupancyGrid g = Room();
  std::size_t cut = 0;
  // x from 2.9 (inside voxel 3: [2.5, 3)) to 4 (a voxel face: voxel 6 only touches it).
  const OccupancyGrid c = CropGrid(g, Aabb{Vec3(2.9, 0, 3.2), Vec3(4, 100, 4.1)}, "m", &cut);
  EXPECT_EQ(c.dims(), Index3(3, 8, 3));
  EXPECT_TRUE(c.origin().isApprox(Vec3(2.5, 2, 3)));
  EXPECT_EQ(c.resolution(), 0.5);
  EXPECT_EQ(cut, g.size() - c.size());
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 3; ++i) EXPECT_EQ(c.at(i, j, k), g.at(i + 3, j, k));
  EXPECT_EQ(c.Count(Cell::kOccupied), 2U * 2 * 3);
  EXPECT_TRUE(ThrowsErrorWith(
      [&] {
        CropGrid(g, Aabb{Vec3(20, 0, 0), Vec3(21, 9, 9)}, "m");
      },
      "m: crop box (20, 0, 0) to (21, 9, 9) holds none of the map"));
  EXPECT_TRUE(ThrowsErrorWith(
      [&] {
        CropGrid(g, Aabb{Vec3(3, 0, 0), Vec3(2, 9, 9)}, "m");
      },
      "inverted along x"));
}

TEST(RemoveIsolatedVoxels, DropsLoneVoxelsIntoWhatSurroundsThem) {
  OccupancyGrid g = Room();
  OccupancyGrid unchanged = g;
  EXPECT_EQ(RemoveIsolatedVoxels(unchanged, 0, Cell::kUnknown), 0U);
  EXPECT_EQ(unchanged.raw(), g.raw());
  // k = 1: only the lone voxel goes; its neighbours are observed free, so it becomes free.
  EXPECT_EQ(RemoveIsolatedVoxels(g, 1, Cell::kUnknown), 1U);
  EXPECT_EQ(g.at(1, 1, 2), Cell::kFree);
  EXPECT_EQ(g.Count(Cell::kOccupied), 2U * 2 * 6);
  // Next to unknown space (or the grid's edge) a dropped voxel becomes the unobserved cell.
  OccupancyGrid h = Room();
  h.set(0, 0, 1, Cell::kUnknown);
  h.set(8, 7, 5, Cell::kOccupied);  // on the grid's edge
  EXPECT_EQ(RemoveIsolatedVoxels(h, 1, Cell::kOccupied), 2U);
  EXPECT_EQ(h.at(1, 1, 2), Cell::kOccupied);  // unobserved = occupied here
  EXPECT_EQ(h.at(8, 7, 5), Cell::kOccupied);
  OccupancyGrid e = Room();
  e.set(1, 1, 2, Cell::kFree);
  e.set(8, 7, 5, Cell::kOccupied);
  EXPECT_EQ(RemoveIsolatedVoxels(e, 1, Cell::kUnknown), 1U);
  EXPECT_EQ(e.at(8, 7, 5), Cell::kUnknown);
  // A pillar voxel in its top or bottom layer has 2 x 2 x 2 - 1 = 7 occupied neighbours, one in
  // between 11: k = 8 drops both end layers (judged before the filter, so not layer by layer).
  OccupancyGrid p = Room();
  p.set(1, 1, 2, Cell::kFree);
  EXPECT_EQ(RemoveIsolatedVoxels(p, 8, Cell::kUnknown), 8U);
  EXPECT_EQ(p.Count(Cell::kOccupied), 2U * 2 * 6 - 8);
  EXPECT_TRUE(ThrowsErrorWith([&] { RemoveIsolatedVoxels(p, 27, Cell::kUnknown); }, "[0, 26]"));
  EXPECT_TRUE(ThrowsErrorWith([&] { RemoveIsolatedVoxels(p, -1, Cell::kUnknown); }, "[0, 26]"));
}

TEST(Slabs, GroundAndCeilingFillWholeLayersAtTheirHeights) {
  OccupancyGrid g = Room();  // z layers: [3, 3.5), [3.5, 4), ... [5.5, 6)
  const std::size_t layer = 10U * 8;
  // Below 3.7 m: layers 0 and 1 (the pillar's 4 voxels in each were occupied already).
  EXPECT_EQ(AddGroundSlab(g, 3.7, "m"), 2 * (layer - 4));
  EXPECT_EQ(g.at(0, 0, 1), Cell::kOccupied);
  EXPECT_EQ(g.at(0, 0, 2), Cell::kFree);
  // On a voxel face (5.0 m): layers whose top lies above it, 4 and 5.
  EXPECT_EQ(AddCeilingSlab(g, 5.0, "m"), 2 * (layer - 4));
  EXPECT_EQ(g.at(0, 0, 3), Cell::kFree);
  EXPECT_EQ(g.at(0, 0, 4), Cell::kOccupied);
  // At the grid's bottom / top: at least one layer.
  OccupancyGrid h = Room();
  EXPECT_EQ(AddGroundSlab(h, 3.0, "m"), layer - 4);
  EXPECT_EQ(AddCeilingSlab(h, 6.0, "m"), layer - 4);
  EXPECT_EQ(h.at(0, 0, 0), Cell::kOccupied);
  EXPECT_EQ(h.at(0, 0, 5), Cell::kOccupied);
  EXPECT_EQ(h.at(0, 0, 1), Cell::kFree);
  EXPECT_TRUE(ThrowsErrorWith([&] { AddGroundSlab(h, 2.9, "m"); },
                              "m: ground height 2.9 m lies outside the map (z 3 to 6 m)"));
  EXPECT_TRUE(ThrowsErrorWith([&] { AddCeilingSlab(h, std::nan(""), "m"); }, "finite"));
}

class LoadMapPreparation : public dfsr::testing::ScratchDir {};

TEST_F(LoadMapPreparation, RawVoxelFileCroppedFilteredWithGroundAndCeiling) {
  const std::string path = Path("room.voxels");
  WriteVoxelFile(path, Room());
  MapLoadOptions o;
  MapLoadInfo info;
  LoadMap(path, o, &info);
  EXPECT_EQ(info.outliers_removed, 0U) << "raw voxels: filter off by default";
  EXPECT_EQ(info.min_occupied_neighbours, 0);
  EXPECT_EQ(DescribePreparation(o, info), "");
  o.crop = Aabb{Vec3(0, 0, 0), Vec3(4, 6, 100)};  // x up to voxel 6, y to voxel 8 (all)
  o.min_occupied_neighbours = 1;
  o.ground_z = 3.2;
  o.ceiling_z = 5.9;
  const OccupancyGrid g = LoadMap(path, o, &info);
  EXPECT_EQ(g.dims(), Index3(6, 8, 6));
  EXPECT_EQ(info.cropped, 10U * 8 * 6 - 6U * 8 * 6);
  EXPECT_EQ(info.cropped_unit, "voxels");
  EXPECT_EQ(info.outliers_removed, 1U);
  EXPECT_EQ(info.ground_voxels, 6U * 8 - 4);
  EXPECT_EQ(info.ceiling_voxels, 6U * 8 - 4);
  EXPECT_EQ(g.at(1, 1, 2), Cell::kFree);
  EXPECT_EQ(g.Count(Cell::kOccupied), 2U * 2 * 6 + 2 * (6U * 8 - 4));
  const std::string said = DescribePreparation(o, info);
  EXPECT_NE(said.find("crop to (0, 0, 0) - (4, 6, 100) m: 192 voxels cut"), std::string::npos)
      << said;
  EXPECT_NE(said.find("1 voxels dropped"), std::string::npos) << said;
  EXPECT_NE(said.find("ground below 3.2 m: 44 voxels"), std::string::npos) << said;
}

TEST_F(LoadMapPreparation, BadOptionsAreRefusedNamingTheMap) {
  const std::string path = Path("room.voxels");
  WriteVoxelFile(path, Room());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto refused = [&](MapLoadOptions o, const std::string& part) {
    return ThrowsErrorWith([&] { LoadMap(path, o); }, part);
  };
  MapLoadOptions o;
  o.crop = Aabb{Vec3(0, 0, 0), Vec3(4, 6, nan)};
  EXPECT_TRUE(refused(o, "map '" + path + "': crop box (0, 0, 0) to (4, 6, nan) is not finite"));
  o.crop = Aabb{Vec3(5, 0, 0), Vec3(4, 6, 9)};
  EXPECT_TRUE(refused(o, "inverted along x"));
  o.crop = Aabb{Vec3(0, 0, 4), Vec3(4, 6, 4)};
  EXPECT_TRUE(refused(o, "empty (no thickness along z)"));
  o.crop = Aabb{Vec3(50, 50, 50), Vec3(60, 60, 60)};
  EXPECT_TRUE(refused(o, "holds none of the map"));
  o = {};
  o.min_occupied_neighbours = 27;
  EXPECT_TRUE(refused(o, "[0, 26], got 27"));
  o = {};
  o.ground_z = nan;
  EXPECT_TRUE(refused(o, "ground height must be finite"));
  o = {};
  o.ground_z = 4;
  o.ceiling_z = 4;
  EXPECT_TRUE(refused(o, "the ground (4 m) must lie below the ceiling (4 m)"));
  o = {};
  o.ceiling_z = 7;
  EXPECT_TRUE(refused(o, "ceiling height 7 m lies outside the map (z 3 to 6 m"));
  o = {};
  o.ground_z = 4.9;   // layers 0-3
  o.ceiling_z = 5.1;  // layers 4-5: nothing free is left
  EXPECT_TRUE(refused(o, "no free voxel (nothing to build a roadmap in) after the ground"));
}

TEST_F(LoadMapPreparation, MapScenarioRecordsThePreparation) {
  OccupancyGrid g(Index3(60, 60, 14), Vec3::Zero(), 0.2);
  g.FillBox(Aabb{Vec3(0, 0, 0), Vec3(12, 12, 0.2)}, Cell::kOccupied);  // a floor
  const std::string path = Path("hall.voxels");
  WriteVoxelFile(path, g);
  MapScenarioSpec spec;
  spec.path = path;
  spec.obstacles.count = 1;
  const Scenario plain = MakeMapScenario(spec, 1);
  EXPECT_EQ(plain.parameters.count("map_crop"), 0U) << "only when given";
  EXPECT_EQ(plain.parameters.count("map_ground"), 0U);
  spec.load.crop = Aabb{Vec3(0, 0, 0), Vec3(10, 10, 2.8)};
  spec.load.ground_z = 0.3;  // the floor's layer and the next
  spec.load.min_occupied_neighbours = 2;
  const Scenario sc = MakeMapScenario(spec, 1);
  EXPECT_EQ(sc.parameters.at("map_crop"), "0,0,0,10,10,2.8");
  EXPECT_EQ(sc.parameters.at("map_ground"), "0.3");
  EXPECT_EQ(sc.parameters.at("map_outlier_neighbours"), "2");
  EXPECT_EQ(sc.map.dims(), Index3(50, 50, 14));
  EXPECT_NE(sc.description.find("ground below 0.3 m: 2500 voxels"), std::string::npos)
      << sc.description;
}

TEST(Geb079Preparation, TreeCropEqualsTheCropOfTheWholeGrid) {
  DFSR_SKIP_WITHOUT(dfsr::testing::kGeb079);
  // Two ways to the same voxels: the tree cropped before voxelising (LoadOctomap's box), and
  // the whole tree's grid cropped afterwards (CropGrid).
  const Aabb box{Vec3(0.3, -1.5, 0.1), Vec3(4.1, 1.7, 2.4)};
  MapLoadOptions o;
  const OccupancyGrid whole = LoadMap(dfsr::testing::kGeb079, o);
  o.crop = box;
  MapLoadInfo info;
  const OccupancyGrid cropped = LoadMap(dfsr::testing::kGeb079, o, &info);
  const OccupancyGrid reference = CropGrid(whole, box, "geb079");
  ASSERT_EQ(cropped.dims(), reference.dims());
  EXPECT_TRUE(cropped.origin().isApprox(reference.origin(), 1e-9));
  EXPECT_EQ(cropped.raw(), reference.raw());
  EXPECT_EQ(info.cropped, whole.size() - cropped.size());
  // A box reaching beyond the scan keeps only its known space: the grid never grows into it.
  o.crop = Aabb{Vec3(-100, -100, -100), Vec3(100, 100, 100)};
  EXPECT_EQ(LoadMap(dfsr::testing::kGeb079, o).dims(), whole.dims());
  // The filter on a tree: off by default; asked for, it drops the tree's speckle.
  o.crop.reset();
  o.min_occupied_neighbours = 1;
  LoadMap(dfsr::testing::kGeb079, o, &info);
  EXPECT_GT(info.outliers_removed, 0U);
  EXPECT_LT(info.outliers_removed, whole.Count(Cell::kOccupied) / 20);
}

}  // namespace
}  // namespace dfsr::datasets
