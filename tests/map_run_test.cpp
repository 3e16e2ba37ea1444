// The dynamic benchmark on real maps, as a researcher runs it: Debian's geb079.bt (an OctoMap
// corridor scan) and office1.pcd (a Kinect scan, camera frame), with generated obstacles and
// with tracks replayed from a CSV, every event checked by the oracles; then `dfsr run --map`,
// `dfsr run --scenario real --real-map`, a refusal, and a matrix naming a map file, through
// the dfsr binary. Event counts are reduced so the file takes seconds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/datasets/map_scenario.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "support/real_maps.hpp"
#include "support/run_dfsr.hpp"
#include "support/scratch_dir.hpp"

namespace dfsr {
namespace {

namespace fs = std::filesystem;
using testing::Contains;

using testing::kGeb079;
using testing::kOffice1;

/// Every event checked; a low coverage keeps the polyhedronization of a real map short.
bench::RunConfig Checked() {
  bench::RunConfig cfg;
  cfg.check_every = 1;
  cfg.polyhedronization.target_coverage = 0.3;
  return cfg;
}

void ExpectAllChecksPass(const reports::RunRecord& r, std::size_t min_events) {
  EXPECT_GT(r.roadmap.polytopes, 5U);
  EXPECT_GE(r.decomposition.count, min_events) << "too few decompositions to mean anything";
  EXPECT_GT(r.graph_update.count, 0U);
  EXPECT_GE(r.checks.checked_events, r.decomposition.count);
  EXPECT_EQ(r.checks.safety_violations, 0U);
  EXPECT_EQ(r.checks.graph_mismatches, 0U);
  EXPECT_EQ(r.checks.restore_mismatches, 0U);
}

/// The scenario's obstacles written as an obstacle CSV: every 0.5 s, in the map's frame.
std::string TracksCsv(const datasets::Scenario& sc, const Vec3& shift, double until) {
  std::ostringstream csv;
  csv << "# written by map_run_test\nt,id,x,y,z,qw,qx,qy,qz,hx,hy,hz\n";
  csv.precision(17);
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o)
    for (double t = 0.0; t <= until; t += 0.5) {
      const Obb p = sc.obstacles[o].PoseAt(t);
      const Eigen::Quaterniond q(p.rotation);
      const Vec3 c = p.center + shift;
      csv << t << ",person" << o << "," << c.x() << "," << c.y() << "," << c.z() << "," << q.w()
          << "," << q.x() << "," << q.y() << "," << q.z() << "," << p.half.x() << "," << p.half.y()
          << "," << p.half.z() << "\n";
    }
  return csv.str();
}

class MapRun : public testing::ScratchDir {};

TEST_F(MapRun, Geb079WithPeopleAndWithReplayedTracks) {
  DFSR_SKIP_WITHOUT(kGeb079);
  datasets::MapScenarioSpec spec;
  spec.path = kGeb079;
  spec.load.resolution = 0.1;
  datasets::ScenarioOptions o;
  o.ticks = 40;
  const datasets::Scenario sc = datasets::MakeMapScenario(spec, 1, o);
  EXPECT_EQ(sc.name, "map:geb079");
  ASSERT_EQ(sc.obstacles.size(), 2U);
  const reports::RunRecord r = bench::RunScenario(sc, Checked());
  EXPECT_EQ(r.scenario, "map:geb079");
  EXPECT_EQ(r.parameters.at("map_hash"), datasets::FileHash(kGeb079));
  ExpectAllChecksPass(r, 60);

  // The same people replayed from a CSV (an OctoMap is read in its own frame: no shift).
  spec.obstacle_csv = Write("people.csv", TracksCsv(sc, Vec3::Zero(), 4.0));
  const datasets::Scenario replay = datasets::MakeMapScenario(spec, 1);
  EXPECT_EQ(replay.ticks, 41) << "0 to 4 s at 10 Hz";
  ASSERT_EQ(replay.obstacles.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_TRUE(replay.obstacles[i].PlacedAt(2.5)->center.isApprox(
        sc.obstacles[i].PoseAt(2.5).center, 1e-9));
  ExpectAllChecksPass(bench::RunScenario(replay, Checked()), 60);
}

TEST_F(MapRun, Office1CameraFrameScan) {
  DFSR_SKIP_WITHOUT(kOffice1);
  datasets::MapScenarioSpec spec;
  spec.path = kOffice1.string();
  spec.load = testing::Office1LoadOptions();  // a bare scan: its points are the obstacles
  datasets::ScenarioOptions o;
  o.ticks = 40;
  const datasets::Scenario sc = datasets::MakeMapScenario(spec, 1, o);
  EXPECT_EQ(sc.name, "map:office1");
  ASSERT_EQ(sc.obstacles.size(), 2U);
  bench::RunConfig cfg = Checked();
  cfg.polyhedronization.target_coverage = 0.8;
  ExpectAllChecksPass(bench::RunScenario(sc, cfg), 60);

  // Replayed in the scan's own (camera) frame: the CSV goes through the same up-axis rotation
  // and local shift as the points, so the replayed boxes land where the generated ones were.
  datasets::MapLoadInfo loaded;
  datasets::LoadMap(spec.path, spec.load, &loaded);
  const std::string world = TracksCsv(sc, loaded.shift, 3.0);
  // World to file frame: the inverse rotation, applied to centre and orientation.
  std::ostringstream file_frame;
  file_frame.precision(17);
  std::istringstream lines(world);
  std::string line;
  const Eigen::Quaterniond back(loaded.rotation.transpose());
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') {
      file_frame << line << "\n";
      continue;
    }
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    const Vec3 c =
        loaded.rotation.transpose() * Vec3(std::stod(f[2]), std::stod(f[3]), std::stod(f[4]));
    const Eigen::Quaterniond q = back * Eigen::Quaterniond(std::stod(f[5]), std::stod(f[6]),
                                                           std::stod(f[7]), std::stod(f[8]));
    file_frame << f[0] << "," << f[1] << "," << c.x() << "," << c.y() << "," << c.z() << ","
               << q.w() << "," << q.x() << "," << q.y() << "," << q.z() << "," << f[9] << ","
               << f[10] << "," << f[11] << "\n";
  }
  spec.obstacle_csv = Write("office.csv", file_frame.str());
  const datasets::Scenario replay = datasets::MakeMapScenario(spec, 1);
  for (std::size_t i = 0; i < 2; ++i) {
    const Obb a = *replay.obstacles[i].PlacedAt(1.5);
    const Obb b = sc.obstacles[i].PoseAt(1.5);
    EXPECT_TRUE(a.center.isApprox(b.center, 1e-9))
        << a.center.transpose() << " vs " << b.center.transpose();
    EXPECT_TRUE(a.rotation.isApprox(b.rotation, 1e-9));
  }
  ExpectAllChecksPass(bench::RunScenario(replay, cfg), 40);
}

class MapRunCommand : public testing::ScratchDir {
 protected:
  testing::DfsrOutput Dfsr(const std::string& args) const {
    return testing::RunDfsr(args, dir_ / "run");
  }
};

TEST_F(MapRunCommand, RunOnGeb079WritesAMapRow) {
  DFSR_SKIP_WITHOUT(kGeb079);
  const testing::DfsrOutput o =
      Dfsr("run --map " + kGeb079 + " --res 0.1 --obstacles 1 --obstacle-size 0.4,0.4,1.0 " +
           "--obstacle-speed 0.8 --ticks 30 --coverage 0.3 --check-every 1 --quiet --out " +
           Path("out"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_TRUE(Contains(o.out, "map:geb079")) << o.out;
  EXPECT_TRUE(Contains(o.out, "safety violations 0, graph mismatches 0, restore mismatches 0"))
      << o.out;
  std::ifstream rows(Path("out/results.jsonl"));
  std::string row;
  ASSERT_TRUE(std::getline(rows, row));
  const nlohmann::json r = nlohmann::json::parse(row);
  EXPECT_EQ(r["scenario"], "map:geb079");
  EXPECT_EQ(r["parameters"]["map_hash"], datasets::FileHash(kGeb079));
  EXPECT_EQ(r["parameters"]["obstacle_size"], "0.4x0.4x1");
  EXPECT_EQ(r["parameters"]["obstacle_base_speed"], "0.8");
  EXPECT_EQ(r["parameters"]["ticks"], "30");
}

TEST_F(MapRunCommand, RefusalsAndUsageErrors) {
  OccupancyGrid low(Index3(40, 40, 10), Vec3::Zero(), 0.1);
  datasets::WriteVoxelFile(Path("low.voxels"), low);
  testing::DfsrOutput o = Dfsr("run --map " + Path("low.voxels") + " --quiet --out " + Path("o"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(
      o.err,
      "no free place for a box of half-extents (0.25, 0.25, 0.9) m in map " + Path("low.voxels")))
      << o.err;
  o = Dfsr("run --map " + Path("low.voxels") + " --obstacle-csv " + Path("absent.csv") +
           " --quiet --out " + Path("o"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "obstacle CSV '" + Path("absent.csv") + "'")) << o.err;
  o = Dfsr("run --scenario cluster --obstacle-size 1,1,1 --out " + Path("o"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "--obstacle-size requires --map")) << o.err;
  o = Dfsr("run --map " + Path("low.voxels") + " --scenario cluster --out " + Path("o"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "excludes")) << o.err;
  o = Dfsr("run --out " + Path("o"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "--scenario or --map")) << o.err;
  o = Dfsr("run --map " + Path("low.voxels") + " --obstacle-size 1,0,1 --out " + Path("o"));
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(Contains(o.err, "three lengths > 0 m")) << o.err;
}

TEST_F(MapRunCommand, MatrixWithAMapScenarioRuns) {
  OccupancyGrid g(Index3(40, 30, 13), Vec3::Zero(), 0.2);
  g.FillBox(Aabb{Vec3(0, 0, 0), Vec3(8, 6, 0.2)}, Cell::kOccupied);
  g.FillBox(Aabb{Vec3(4, 2, 0), Vec3(4.4, 2.4, 2.6)}, Cell::kOccupied);
  fs::create_directories(dir_ / "m");
  datasets::WriteVoxelFile(Path("m/room.voxels"), g);
  const std::string matrix =
      Write("m/rooms.json", R"({"name": "rooms", "scenarios": ["map:room.voxels"],
        "seeds": [1, 2], "parameters": {"ticks": 10, "coverage": 0.5}, "check_every": 1})");
  testing::DfsrOutput o = Dfsr("bench " + matrix + " --list --db " + Path("r.db"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_TRUE(Contains(o.out + o.err, "map:room")) << o.out << o.err;
  o = Dfsr("bench " + matrix + " --jobs 2 --quiet --db " + Path("r.db"));
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  o = Dfsr("bench " + matrix + " --list --db " + Path("r.db"));
  EXPECT_TRUE(Contains(o.out + o.err, "2 cells in matrix rooms, 2 stored")) << o.out << o.err;
}

}  // namespace
}  // namespace dfsr
