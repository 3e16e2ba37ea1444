// A matrix that names a map file as a scenario: "map:FILE" or {"map": FILE, ...}, paths
// resolved against the matrix file, cells keyed by the file's content, bad entries refused
// naming the key path; a map cell expands into a scenario that runs.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "dfsr/bench/matrix.hpp"
#include "dfsr/datasets/map_scenario.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "support/expect_error.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr::bench {
namespace {

using testing::ThrowsErrorWith;

class MatrixMap : public testing::ScratchDir {
 protected:
  void SetUp() override {
    ScratchDir::SetUp();
    std::filesystem::create_directories(dir_ / "maps");
    WriteRoom(0);
  }
  /// maps/room.voxels: 8 x 6 x 2.5 m at 0.2 m, one pillar at x = `pillar` (0: none).
  void WriteRoom(double pillar) const {
    OccupancyGrid g(Index3(40, 30, 13), Vec3::Zero(), 0.2);
    g.FillBox(Aabb{Vec3(0, 0, 0), Vec3(8, 6, 0.2)}, Cell::kOccupied);
    if (pillar > 0)
      g.FillBox(Aabb{Vec3(pillar, 2, 0), Vec3(pillar + 0.4, 2.4, 2.6)}, Cell::kOccupied);
    datasets::WriteVoxelFile(Path("maps/room.voxels"), g);
  }
  /// The matrix text written to m.json and loaded from there.
  Matrix Load(const std::string& text) const { return LoadMatrix(Write("m.json", text)); }
};

TEST_F(MatrixMap, MapScenariosExpandWithContentKeys) {
  const Matrix m = Load(R"({"name": "mine", "seeds": [1, 2],
    "scenarios": ["cluster", "map:maps/room.voxels",
                  {"map": "maps/room.voxels", "name": "flyers", "obstacles":
                   {"count": 3, "size": [0.4, 0.4, 0.4], "speed": 0.5, "motion": "flying"}}]})");
  ASSERT_EQ(m.cells.size(), 6U);
  const MatrixCell& room = m.cells[2];
  EXPECT_EQ(room.scenario, "map:room");
  ASSERT_TRUE(room.map.has_value());
  EXPECT_EQ(room.map->path, Path("maps/room.voxels")) << "resolved against the matrix file";
  EXPECT_FALSE(m.cells[0].map.has_value());
  const MatrixCell& flyers = m.cells[4];
  EXPECT_EQ(flyers.scenario, "map:flyers");
  EXPECT_EQ(flyers.map->obstacles.count, 3);
  EXPECT_FALSE(flyers.map->obstacles.on_ground);
  // The cell holds the file's hash, not its path.
  const nlohmann::json cell = nlohmann::json::parse(room.json);
  EXPECT_EQ(cell["map"]["hash"], datasets::FileHash(Path("maps/room.voxels")));
  EXPECT_EQ(room.json.find("room.voxels"), std::string::npos) << room.json;

  // The string and the object with every default spelled out are the same cell.
  const Matrix spelled = Load(R"({"name": "mine", "seeds": [1, 2],
    "scenarios": [{"map": "maps/room.voxels", "res": 0, "unknown_as": "unknown", "up_axis": "z",
                   "obstacles": {"count": 2, "size": [0.5, 0.5, 1.8], "speed": 1,
                                 "motion": "ground"}}]})");
  EXPECT_EQ(spelled.cells[0].key, room.key);

  // A changed file is a different cell; the built-in one is untouched.
  WriteRoom(4.0);
  const Matrix changed = Load(R"({"name": "mine", "seeds": [1, 2],
    "scenarios": ["cluster", "map:maps/room.voxels"]})");
  EXPECT_NE(changed.cells[2].key, room.key);
  EXPECT_EQ(changed.cells[0].key, m.cells[0].key);
}

TEST_F(MatrixMap, AMapCellRuns) {
  const Matrix m = Load(R"({"name": "mine", "scenarios": ["map:maps/room.voxels"],
    "parameters": {"ticks": 8, "obstacles": [1, 2], "coverage": 0.5}, "check_every": 1})");
  ASSERT_EQ(m.cells.size(), 2U);
  for (const MatrixCell& c : m.cells) {
    const datasets::Scenario sc = c.MakeScenario();
    EXPECT_EQ(sc.name, "map:room");
    EXPECT_EQ(sc.obstacles.size(), static_cast<std::size_t>(c.scenario_options.obstacles));
    EXPECT_EQ(sc.ticks, 8);
    const reports::RunRecord r = RunScenario(sc, c.ToRunConfig());
    EXPECT_EQ(r.scenario, "map:room");
    EXPECT_EQ(r.parameters.at("map_hash"), datasets::FileHash(Path("maps/room.voxels")));
    EXPECT_GT(r.decomposition.count, 0U);
    EXPECT_TRUE(r.checks.ok());
    EXPECT_EQ(r.checks.safety_violations, 0U);
  }
}

TEST_F(MatrixMap, BadMapEntriesNameTheirPath) {
  auto fails = [&](const std::string& scenarios, const std::string& extra,
                   const std::string& part) {
    return ThrowsErrorWith(
        [&] { Load(R"({"name": "x", "scenarios": )" + scenarios + extra + "}"); }, part);
  };
  EXPECT_TRUE(fails(R"(["map:maps/absent.bt"])", "", "'scenarios[0]' cannot read"));
  EXPECT_TRUE(fails(R"(["map:maps/absent.bt"])", "", Path("maps/absent.bt")));
  EXPECT_TRUE(fails(R"(["map:"])", "", "'scenarios[0]' names no map file"));
  EXPECT_TRUE(fails(R"([{"file": "maps/room.voxels"}])", "",
                    "'scenarios[0].file' is not a known key; valid: map, name"));
  EXPECT_TRUE(fails(R"([{"name": "r"}])", "", "'scenarios[0].map' is missing"));
  EXPECT_TRUE(fails(R"(["map:maps/room.voxels", {"map": "maps/room.voxels"}])", "",
                    "'scenarios[1]' repeats scenario 'map:room' (give each map its own \"name\")"));
  EXPECT_TRUE(
      fails(R"([{"map": "maps/room.voxels", "up_axis": "w"}])", "", "'scenarios[0].up_axis'"));
  EXPECT_TRUE(fails(R"([{"map": "maps/room.voxels", "unknown_as": "maybe"}])", "",
                    "'scenarios[0].unknown_as' must be unknown, occupied or free"));
  EXPECT_TRUE(fails(R"([{"map": "maps/room.voxels", "obstacles": {"size": [1, 1]}}])", "",
                    "'scenarios[0].obstacles.size' must be [x, y, z]"));
  EXPECT_TRUE(fails(R"([{"map": "maps/room.voxels", "obstacles": {"count": -1}}])", "",
                    "'scenarios[0].obstacles.count' must be in [0, 4096]"));
  EXPECT_TRUE(fails(R"([{"map": "maps/room.voxels", "obstacle_csv": "absent.csv"}])", "",
                    "'scenarios[0].obstacle_csv' cannot read"));
  EXPECT_TRUE(fails(R"(["map:maps/room.voxels"])", R"(, "parameters": {"scale": [1, 0.5]})",
                    "'scenarios[0]' is a map: parameter scale must be 1"));
  EXPECT_TRUE(fails(R"([7])", "", "'scenarios[0]' must be a scenario name"));
  EXPECT_TRUE(fails(R"(["moon"])", "", "'scenarios[0]' unknown scenario 'moon'"));
}

}  // namespace
}  // namespace dfsr::bench
