// Roadmap files: a cluster roadmap (static, and a dynamic snapshot with a decomposition tree)
// written and read back in JSON and binary gives the same rows, hierarchy, edges and doors,
// bit for bit; damaged files are refused naming the file and the problem.
#include <gtest/gtest.h>

#include <bit>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "dfsr/datasets/roadmap_file.hpp"
#include "support/expect_error.hpp"
#include "support/roadmap_fixture.hpp"
#include "support/scratch_dir.hpp"
#include "support/text.hpp"

namespace dfsr::datasets {
namespace {

using dfsr::testing::ErrorMessage;

/// The cluster roadmap's file, built once: static, and after one obstacle decomposed it.
struct Files {
  RoadmapFile static_file;
  RoadmapFile dynamic_file;
  std::size_t roots = 0;
  std::size_t edges = 0;
  std::vector<Polytope> root_polytopes;  ///< The roadmap's own rows, root by root.
};

const Files& ClusterFiles() {
  static const Files f = [] {
    Files out;
    const Scenario sc = dfsr::testing::ReducedCluster();
    dfsr::testing::SmallRoadmap s = dfsr::testing::BuildClusterRoadmap(sc);
    RoadmapMapInfo info = MapInfoOf(sc.map, "scenario:cluster", sc.robot_radius);
    info.world_offset = {5e5 + 0.1, 4e6 - 0.3, 100.7};  // A georeferenced map's local frame.
    const std::map<std::string, std::string> variants = {{"seed", "rils"}, {"stabbing", "brute"}};
    out.static_file = RoadmapFileOf(*s.roadmap, info, variants);
    out.static_file.statistics = {{"coverage", s.poly.coverage}};
    out.roots = s.roadmap->hierarchy().root_count();
    for (std::size_t r = 0; r < out.roots; ++r)
      out.root_polytopes.push_back(s.roadmap->hierarchy()[static_cast<NodeId>(r)].piece.poly);
    out.edges = s.roadmap->graph().edge_count();
    const int id = s.roadmap->AddObstacle();
    const Vec3 centre = s.roadmap->graph().Room(0);
    s.roadmap->Place(id, Obb::FromYaw(centre, 0.0, Vec3(0.4, 0.4, 0.4)));
    s.roadmap->UpdateGraph();
    out.dynamic_file = RoadmapFileOf(*s.roadmap, info, variants);
    return out;
  }();
  return f;
}

class RoadmapFiles : public dfsr::testing::ScratchDir {};

void ExpectRefused(const std::string& path, const std::string& problem) {
  const std::string msg = ErrorMessage([&] { ReadRoadmapFile(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(problem), std::string::npos) << msg;
}

/// Same doubles bit for bit (== would take -0.0 for 0.0).
void ExpectBitIdentical(const RoadmapFile& a, const RoadmapFile& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    ASSERT_EQ(a.nodes[i].rows.size(), b.nodes[i].rows.size());
    for (std::size_t r = 0; r < a.nodes[i].rows.size(); ++r)
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(a.nodes[i].rows[r][c]),
                  std::bit_cast<std::uint64_t>(b.nodes[i].rows[r][c]));
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.edges[i].door[c]),
                std::bit_cast<std::uint64_t>(b.edges[i].door[c]));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.edges[i].width),
              std::bit_cast<std::uint64_t>(b.edges[i].width));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.edges[i].cost),
              std::bit_cast<std::uint64_t>(b.edges[i].cost));
  }
}

TEST_F(RoadmapFiles, ModelHoldsTheRoadmap) {
  const Files& f = ClusterFiles();
  ASSERT_GT(f.roots, 10U);
  EXPECT_EQ(f.static_file.nodes.size(), f.roots);  // Static: the roots are the leaves.
  EXPECT_EQ(f.static_file.Leaves().size(), f.roots);
  EXPECT_EQ(f.static_file.edges.size(), f.edges);
  for (const RoadmapFileNode& n : f.static_file.nodes) {
    EXPECT_EQ(n.parent, -1);
    EXPECT_EQ(n.root, n.id);
  }
  // The dynamic snapshot has a decomposition tree: decomposed roots and children.
  const auto& nodes = f.dynamic_file.nodes;
  EXPECT_GT(nodes.size(), f.roots);
  EXPECT_LT(f.dynamic_file.Leaves().size(), nodes.size());
  bool child = false;
  for (const RoadmapFileNode& n : nodes) child = child || n.parent >= 0;
  EXPECT_TRUE(child);
  // h3 = -d: a room centre (inside its polytope) satisfies every row h·(x, 1) <= 0.
  const Polytope p = PolytopeOf(f.static_file.nodes.front());
  ASSERT_EQ(p.size(), f.static_file.nodes.front().rows.size());
  EXPECT_EQ(p.row(0).d, -f.static_file.nodes.front().rows[0][3]);
}

TEST_F(RoadmapFiles, JsonAndBinaryRoundTripBitIdentical) {
  const Files& f = ClusterFiles();
  for (const RoadmapFile* file : {&f.static_file, &f.dynamic_file}) {
    for (const char* name : {"r.json", "r.dfsrmap", "r.bin"}) {
      WriteRoadmapFile(Path(name), *file);
      const RoadmapFile back = ReadRoadmapFile(Path(name));
      EXPECT_TRUE(back == *file) << name;
      ExpectBitIdentical(back, *file);
    }
    // Read back, the rows are the roadmap's own polytopes again.
    const RoadmapFile back = ReadRoadmapFile(Path("r.json"));
    for (std::size_t r = 0; r < f.roots; ++r)
      EXPECT_TRUE(PolytopeOf(back.nodes[r]) == f.root_polytopes[r]) << "root " << r;
    EXPECT_LT(std::filesystem::file_size(Path("r.dfsrmap")),
              std::filesystem::file_size(Path("r.json")));
  }
  EXPECT_NE(
      dfsr::testing::ReadFile(Path("r.json")).find("\"hrep\": \"h0*x + h1*y + h2*z + h3 <= 0\""),
      std::string::npos);
  const std::string msg = ErrorMessage([&] { WriteRoadmapFile(Path("r.txt"), f.static_file); });
  EXPECT_NE(msg.find(".json"), std::string::npos) << msg;
}

TEST_F(RoadmapFiles, DamagedBinaryFilesAreRefused) {
  const Files& f = ClusterFiles();
  WriteRoadmapBinary(Path("good.dfsrmap"), f.static_file);
  const std::string good = dfsr::testing::ReadFile(Path("good.dfsrmap"));
  ExpectRefused(Path("missing.dfsrmap"), "cannot open");
  ExpectRefused(Write("empty.dfsrmap", ""), "empty");
  for (const std::size_t cut : {std::size_t{10}, std::size_t{40}, good.size() / 2, good.size() - 1})
    ExpectRefused(Write("cut.dfsrmap", good.substr(0, cut)), "truncated");
  std::string magic = good;
  magic[0] = 'X';
  ExpectRefused(Write("magic.dfsrmap", magic), "neither a binary roadmap");
  std::string version = good;
  version[8] = 2;
  ExpectRefused(Write("version.dfsrmap", version), "version 2 is not supported");
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x10);
  ExpectRefused(Write("flipped.dfsrmap", flipped), "checksum mismatch");
  std::string sum = good;
  sum.back() = static_cast<char>(sum.back() ^ 1);
  ExpectRefused(Write("sum.dfsrmap", sum), "checksum mismatch");
  ExpectRefused(Write("long.dfsrmap", good + "x"), "corrupt");
}

// Both forms hold the same model: a binary file may not carry a statistic that JSON, which has
// no NaN, cannot (the reader refuses it; the JSON writer writes null, which its reader refuses).
TEST_F(RoadmapFiles, NonFiniteStatisticsAreRefusedInEitherForm) {
  RoadmapFile file = ClusterFiles().static_file;
  file.statistics["build_s"] = std::numeric_limits<double>::quiet_NaN();
  WriteRoadmapBinary(Path("nan.dfsrmap"), file);
  ExpectRefused(Path("nan.dfsrmap"), "statistic 'build_s' is not finite");
  WriteRoadmapJson(Path("nan.json"), file);
  ExpectRefused(Path("nan.json"), "wrong type");
}

TEST_F(RoadmapFiles, DamagedJsonFilesAreRefused) {
  const Files& f = ClusterFiles();
  WriteRoadmapJson(Path("good.json"), f.static_file);
  const std::string good = dfsr::testing::ReadFile(Path("good.json"));
  ExpectRefused(Write("cut.json", good.substr(0, good.size() / 2)), "not valid JSON");
  ExpectRefused(Write("garbage.json", "hello"), "neither a binary roadmap");
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  ExpectRefused(Write("version.json", edited("\"version\": 1", "\"version\": 7")),
                "version 7 is not supported");
  ExpectRefused(Write("format.json", edited("dfsr-roadmap", "other")), "not a roadmap file");
  ExpectRefused(Write("nomap.json", edited("\"map\"", "\"mop\"")), "missing field 'map'");
  ExpectRefused(Write("type.json", edited("\"leaf\": true", "\"leaf\": 3")), "wrong type");
  ExpectRefused(Write("edge.json", edited("\"a\": ", "\"a\": 99999")), "edge 99999");
  ExpectRefused(Write("leaves.json", edited("\"leaf\": true", "\"leaf\": false")), "leaves");
  ExpectRefused(Write("sum.json", edited("\"checksum\": \"", "\"checksum\": \"zz")), "16 hex");
}

}  // namespace
}  // namespace dfsr::datasets
