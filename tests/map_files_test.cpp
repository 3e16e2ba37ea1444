// Map files in: OctoMap full-data trees (.ot, written here with liboctomap), the raw voxel
// format, and LoadMap's choice by extension. Bad input is an error naming the file and the
// problem, never a crash or an empty map.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dfsr/datasets/map_loader.hpp"
#include "dfsr/datasets/octomap_loader.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "support/expect_error.hpp"
#include "support/scratch_dir.hpp"
#include "support/text.hpp"

namespace dfsr::datasets {
namespace {

using dfsr::testing::ErrorMessage;

class MapFiles : public dfsr::testing::ScratchDir {
 protected:
  /// A 0.1 m tree: free box x in [0, 1), y, z in [0, 0.4), an occupied column at x in [1, 1.2);
  /// the rest unknown.
  static void FillTree(octomap::OcTree& tree) {
    for (double x = 0.05; x < 1.2; x += 0.1)
      for (double y = 0.05; y < 0.4; y += 0.1)
        for (double z = 0.05; z < 0.4; z += 0.1) tree.updateNode(x, y, z, x > 1.0);
  }
};

void ExpectError(const std::string& path, const std::string& problem,
                 const std::function<void()>& f) {
  const std::string msg = ErrorMessage(f);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(problem), std::string::npos) << msg;
}

TEST_F(MapFiles, FullDataTreeKeepsFreeOccupiedUnknownApart) {
  octomap::OcTree tree(0.1);
  FillTree(tree);
  tree.updateNode(0.05, 0.95, 0.05, false);  // A free leaf apart: unknown space in between.
  const std::string ot = Path("room.ot");
  const std::string bt = Path("room.bt");
  ASSERT_TRUE(tree.write(ot));
  ASSERT_TRUE(tree.writeBinary(bt));
  const OccupancyGrid a = LoadOctomap(ot);
  const OccupancyGrid b = LoadOctomap(bt);
  EXPECT_EQ(a.Checksum(), b.Checksum());  // The same tree in either format.
  EXPECT_EQ(a.resolution(), 0.1);
  EXPECT_EQ(a.Count(Cell::kOccupied), 2U * 4 * 4);
  EXPECT_EQ(a.Count(Cell::kFree), 10U * 4 * 4 + 1);
  EXPECT_GT(a.Count(Cell::kUnknown), 0U);
  EXPECT_EQ(a.Count(Cell::kFree) + a.Count(Cell::kOccupied) + a.Count(Cell::kUnknown), a.size());
  EXPECT_EQ(LoadMap(ot).Checksum(), a.Checksum());
  MapLoadOptions merged;
  merged.unknown_as = Cell::kOccupied;
  EXPECT_EQ(LoadMap(ot, merged).Count(Cell::kUnknown), 0U);
}

TEST_F(MapFiles, BadFullDataTreesAreRefusedNamingTheFile) {
  octomap::OcTree tree(0.1);
  FillTree(tree);
  const std::string full = [&] {
    std::ostringstream s;
    tree.write(s);
    return s.str();
  }();
  const std::size_t data = full.find("data\n") + 5;
  ASSERT_LT(data, full.size());
  for (const std::size_t cut : {data + 1, data + (full.size() - data) / 2, full.size() - 1}) {
    const std::string p = Write("cut.ot", full.substr(0, cut));
    ExpectError(p, "truncated", [&] { LoadOctomap(p); });
  }
  std::string garbage = full;
  for (std::size_t i = data; i < garbage.size(); ++i) garbage[i] = '\xff';  // NaN values.
  const std::string g = Write("garbage.ot", garbage);
  ExpectError(g, "corrupt", [&] { LoadOctomap(g); });
  std::string lying = full;
  lying.replace(lying.find("size "), 5, "size 9");  // "size 9N": not the node count.
  const std::string l = Write("lying.ot", lying);
  ExpectError(l, "nodes", [&] { LoadOctomap(l); });
  const std::string t = Write("trailing.ot", full + "xyz");
  ExpectError(t, "trailing", [&] { LoadOctomap(t); });
  const std::string e = Write("empty.ot", "");
  ExpectError(e, "not an OctoMap", [&] { LoadMap(e); });
}

// Found by fuzz/octomap_fuzzer.cpp (fuzz/regressions/octomap/): a header whose 'data' line is
// the file's last (no newline after it) gave the tree data an offset of -1, read as SIZE_MAX.
TEST_F(MapFiles, ADataLineWithoutANewlineIsRefused) {
  const std::string header =
      "# Octomap OcTree binary file\n# comment\nid OcTree\nsize 1\nres 0.25\ndata";
  const std::string bare = Write("bare.bt", header);
  ExpectError(bare, "'data' line", [&] { LoadOctomap(bare); });
  // The fuzzer's input: a vertical tab, not a newline, ends the word, and binary data follows.
  const std::string tab = Write("tab.bt", header + std::string("\x0b\x00\xc0\x03\x00\x03", 6));
  ExpectError(tab, "'data' line", [&] { LoadOctomap(tab); });
  // With the newline the header is accepted and the data checked: a root with one leaf is 2
  // nodes, not the header's 1.
  const std::string ok = Write("ok.bt", header + "\n" + std::string("\x01\x00", 2));
  ExpectError(ok, "nodes", [&] { LoadOctomap(ok); });
}

// Three leaves at corners of liboctomap's key space: a 100-byte file whose dense grid would be
// 65536 x 32767 voxels (2 GB of cells, 16 GB of free-volume sums while loading).
TEST_F(MapFiles, TreesSpanningTheKeySpaceAreRefusedBeforeAllocating) {
  octomap::OcTree tree(1.0);
  tree.updateNode(-32767.5, -32767.5, 0.5, true);
  tree.updateNode(32767.5, -32767.5, 0.5, true);
  tree.updateNode(-32767.5, 32765.5, 0.5, false);
  const std::string bt = Path("corners.bt");
  ASSERT_TRUE(tree.writeBinary(bt));
  EXPECT_LT(std::filesystem::file_size(bt), 1000U);
  ExpectError(bt, "more than max_voxels", [&] { LoadMap(bt); });
  octomap::OcTree room(0.1);
  FillTree(room);
  const std::string room_bt = Path("room.bt");
  ASSERT_TRUE(room.writeBinary(room_bt));
  EXPECT_EQ(LoadMap(room_bt).size(), 12U * 4 * 4);  // Within the default limit, not within 100.
  MapLoadOptions small;
  small.max_voxels = 100;
  ExpectError(room_bt, "more than max_voxels (100)", [&] { LoadMap(room_bt, small); });
}

TEST_F(MapFiles, VoxelFileRoundTrips) {
  OccupancyGrid g(Index3(5, 3, 2), Vec3(-1.25, 0.5, 1e-3), 0.05);
  g.set(0, 1, 1, Cell::kOccupied);
  g.set(4, 2, 0, Cell::kUnknown);
  const std::string p = Path("map.voxels");
  WriteVoxelFile(p, g);
  const OccupancyGrid r = ReadVoxelFile(p);
  EXPECT_EQ(r.dims(), g.dims());
  EXPECT_EQ(r.origin(), g.origin());
  EXPECT_EQ(r.resolution(), g.resolution());
  EXPECT_EQ(r.raw(), g.raw());
  EXPECT_EQ(r.Checksum(), g.Checksum());
  EXPECT_EQ(LoadMap(p).Checksum(), g.Checksum());
  EXPECT_EQ(dfsr::testing::ReadFile(p).substr(0, 14), "dfsr-voxels 1\n");
}

TEST_F(MapFiles, BadVoxelFilesAreRefusedNamingTheProblem) {
  const std::string head = "dfsr-voxels 1\ndims 2 2 1\nresolution 0.1\norigin 0 0 0\ndata\n";
  const std::string cells("\x00\x01\x02\x00", 4);
  ASSERT_NO_THROW(ReadVoxelFile(Write("ok.voxels", head + cells)));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "empty"},
      {"dfsr-voxels 2\n", "version 2"},
      {"hello\n", "expected header line 'dfsr-voxels"},
      {"dfsr-voxels 1\ndims 2 2\n", "malformed 'dims'"},
      {"dfsr-voxels 1\ndims 2 2 1\n", "header ends before 'resolution'"},
      {"dfsr-voxels 1\ndims 0 2 1\nresolution 0.1\norigin 0 0 0\ndata\n", "at least 1"},
      {"dfsr-voxels 1\ndims 2 2 1\nresolution -1\norigin 0 0 0\ndata\n" + cells, "resolution"},
      {"dfsr-voxels 1\ndims 2 2 1\nresolution 0.1\norigin nan 0 0\ndata\n" + cells, "origin"},
      {head + cells.substr(0, 3), "data truncated"},
      {"dfsr-voxels 1\ndims 100000 100000 100000\nresolution 0.1\norigin 0 0 0\ndata\n" + cells,
       "too large"},
      {"dfsr-voxels 1\ndims 200 2 1\nresolution 0.1\norigin 0 0 0\ndata\n" + cells,
       "data truncated"},  // A lying header: more voxels than the data holds.
      {head + cells + "\x01", "1 bytes after"},
      {head + std::string("\x00\x07\x00\x00", 4), "voxel 1 has value 7"},
      // No newline after 'data' (58 bytes, 59 voxels): tellg() is -1 there, and the old
      // reader took 58 - (size_t)-1 = 59 bytes as the data and read from offset SIZE_MAX.
      {"dfsr-voxels 1\ndims 1 1 59\nresolution 0.1\norigin 0 0 0\ndata", "'data' line"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string p = Write("bad" + std::to_string(i) + ".voxels", cases[i].first);
    ExpectError(p, cases[i].second, [&] { ReadVoxelFile(p); });
  }
  ExpectError(Path("missing.voxels"), "cannot open",
              [&] { ReadVoxelFile(Path("missing.voxels")); });
}

// A point cloud goes through the same entry point, with the loader's up axis and policy.
TEST_F(MapFiles, LoadMapReadsPointClouds) {
  std::string pcd =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 12\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 12\nDATA ascii\n";
  for (int i = 0; i < 8; ++i)
    pcd += std::to_string(0.1 + 0.25 * (i % 2)) + " " + std::to_string(0.1 + 0.25 * ((i / 2) % 2)) +
           " " + std::to_string(0.1 + 0.25 * (i / 4)) + "\n";  // 8 adjacent voxels (no outliers)
  for (int k = 2; k < 6; ++k) pcd += std::to_string(0.1 + 0.25 * k) + " 0.1 0.1\n";  // A rod.
  const std::string p = Write("corners.pcd", pcd);
  MapLoadOptions o;
  o.resolution = 0.25;
  o.unknown_as = Cell::kFree;
  const OccupancyGrid grid = LoadMap(p, o);
  // The grid spans the cloud's voxels: 6 x 2 x 2, of which the cube's 8 and the rod's 4.
  EXPECT_EQ(grid.size(), 24U);
  EXPECT_EQ(grid.Count(Cell::kOccupied), 12U);
  EXPECT_EQ(grid.Count(Cell::kFree), 12U);
  EXPECT_EQ(grid.resolution(), 0.25);
  // Unobserved space stays unknown by default: a bare cloud has no free voxel to cover.
  o.unknown_as = Cell::kUnknown;
  ExpectError(p, "free", [&] { LoadMap(p, o); });
}

TEST_F(MapFiles, LoadMapRefusesUnknownExtensionsAndMapsWithoutFreeSpace) {
  const std::string p = Write("scan.abc", "1 2 3\n");
  const std::string msg = ErrorMessage([&] { LoadMap(p); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  for (const char* ext : {"'.abc'", ".bt", ".ot", ".voxels", ".pcd", ".stl"})
    EXPECT_NE(msg.find(ext), std::string::npos) << msg;
  OccupancyGrid full(Index3(2, 2, 2), Vec3::Zero(), 0.1, Cell::kOccupied);
  const std::string v = Path("full.VOXELS");  // Extensions are case-insensitive.
  WriteVoxelFile(v, full);
  ExpectError(v, "no free voxel", [&] { LoadMap(v); });
  MapLoadOptions res;
  res.resolution = 0.2;
  ExpectError(v, "own resolution", [&] { LoadMap(v, res); });
  res.resolution = -1;
  ExpectError(v, "resolution", [&] { LoadMap(v, res); });
}

}  // namespace
}  // namespace dfsr::datasets
