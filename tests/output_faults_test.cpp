// Output faults as a user meets them: a full disk (a small tmpfs the test mounts, filled to a
// few free-space levels) and a read-only output folder, under `dfsr paper`, `dfsr bench`
// (results database) and `dfsr roadmap --out`. Each command either succeeds with every output
// whole, or exits non-zero naming a file in the folder it could not write; never a truncated
// or half-written file left as if it were good, never a temporary file left behind.
// Mounting needs root (CAP_SYS_ADMIN); without it the tests skip, saying so.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dfsr/datasets/roadmap_file.hpp"
#include "dfsr/datasets/voxel_file.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/results_json.hpp"
#include "support/roadmap_fixture.hpp"
#include "support/run_dfsr.hpp"
#include "support/text.hpp"

namespace dfsr {
namespace {

namespace fs = std::filesystem;

/// A tmpfs of `kib` KiB mounted on a fresh folder for the test's lifetime.
class SmallDisk {
 public:
  explicit SmallDisk(const std::string& name, int kib) {
    dir_ = fs::temp_directory_path() / ("dfsr_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string opts = "size=" + std::to_string(kib) + "k";
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, opts.c_str()) != 0)
      error_ =
          std::string("cannot mount a tmpfs (needs root / CAP_SYS_ADMIN): ") + std::strerror(errno);
  }
  ~SmallDisk() {
    if (error_.empty()) ::umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  /// Empty if mounted, else why not.
  const std::string& error() const { return error_; }
  const fs::path& dir() const { return dir_; }
  /// Removes everything, then fills the disk until `free_bytes` (rounded to pages) are left.
  void Fill(std::size_t free_bytes) {
    for (const auto& e : fs::directory_iterator(dir_)) fs::remove_all(e.path());
    const fs::space_info s = fs::space(dir_);
    if (s.available <= free_bytes) return;
    std::ofstream f(dir_ / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (std::size_t n = s.available - free_bytes; n >= block.size(); n -= block.size())
      f.write(block.data(), static_cast<std::streamsize>(block.size()));
  }
  /// Frees the space Fill took (the outputs stay).
  void RemoveFiller() { fs::remove(dir_ / "filler"); }
  /// Remounts read-only (true) or read-write.
  void SetReadOnly(bool ro) {
    const unsigned long flags = MS_REMOUNT | (ro ? MS_RDONLY : 0UL);
    ASSERT_EQ(::mount("tmpfs", dir_.c_str(), "tmpfs", flags, nullptr), 0) << std::strerror(errno);
  }

 private:
  fs::path dir_;
  std::string error_;
};

#define REQUIRE_MOUNTED(disk) \
  if (!(disk).error().empty()) GTEST_SKIP() << (disk).error()

/// The log folder beside the disk (never on it: the test's own files must not fail).
fs::path LogDir(const std::string& name) {
  return fs::temp_directory_path() / ("dfsr_" + std::to_string(::getpid()) + "_" + name + "_log");
}

/// No temporary file (WriteFileAtomically's `.tmp.`) is left anywhere under `dir`.
void ExpectNoTemporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

/// Every line of a results.jsonl parses as a run record (none cut short).
void ExpectWholeJsonLines(const fs::path& path) {
  if (!fs::exists(path)) return;
  EXPECT_NO_THROW(reports::ReadJsonLines(path.string())) << path;
  const std::string text = testing::ReadFile(path);
  EXPECT_TRUE(text.empty() || text.back() == '\n') << path << " ends in a partial line";
}

/// Once there is space again, a results database left by a failed run opens for writing (a
/// file the failed run only created is then initialised) and holds whole runs only.
void ExpectReadableDb(const fs::path& path) {
  if (!fs::exists(path)) return;
  EXPECT_NO_THROW(reports::ResultsDb(path.string()).ReadRuns()) << path;
}

/// The outcome of one command on a faulty folder: success with whole files, or a non-zero exit
/// whose message names a file under `dir`.
void ExpectWholeOrNamedFailure(const testing::DfsrOutput& r, const fs::path& dir,
                               const std::string& what) {
  if (r.code != 0) {
    EXPECT_TRUE(testing::Contains(r.err, dir.string()))
        << what << ": exit " << r.code << " without naming the file:\n"
        << r.err;
    EXPECT_TRUE(testing::Contains(r.err, "No space left on device") ||
                testing::Contains(r.err, "Read-only file system") ||
                testing::Contains(r.err, "database or disk is full") ||
                testing::Contains(r.err, "disk I/O error"))
        << what << ": the reason is not said:\n"
        << r.err;
    EXPECT_NE(r.code, 3) << what << ": a write failure reported as failed checks";
  }
  ExpectNoTemporaries(dir);
}

// Free space levels (bytes): nothing, a page, a few pages, enough for the small outputs only.
const std::vector<std::size_t> kFreeLevels = {0, 4096, 12288, 49152, 196608};

TEST(OutputFaults, PaperOnAFullDisk) {
  SmallDisk disk("paper_full", 1024);
  REQUIRE_MOUNTED(disk);
  int failed = 0;
  for (std::size_t free : kFreeLevels) {
    disk.Fill(free);
    const fs::path out = disk.dir() / "out";
    const auto r = testing::RunDfsr(
        "paper --scenarios cluster --configs default --scale 0.2 "
        "--ticks 3 --quiet --out " +
            out.string(),
        LogDir("paper_full"));
    ExpectWholeOrNamedFailure(r, disk.dir(), "paper, " + std::to_string(free) + " bytes free");
    failed += r.code != 0 ? 1 : 0;
    disk.RemoveFiller();
    ExpectWholeJsonLines(out / "results.jsonl");
    ExpectReadableDb(out / "results.db");
    if (r.code == 0) {
      EXPECT_TRUE(testing::Contains(testing::ReadFile(out / "paper.md"), "| "));
      EXPECT_EQ(reports::ReadJsonLines((out / "results.jsonl").string()).size(), 1U);
    }
  }
  EXPECT_GE(failed, 3) << "the small levels must fail";
  fs::remove_all(LogDir("paper_full"));
}

TEST(OutputFaults, BenchDatabaseOnAFullDisk) {
  SmallDisk disk("bench_full", 1024);
  REQUIRE_MOUNTED(disk);
  const fs::path logs = LogDir("bench_full");
  fs::create_directories(logs);
  const fs::path matrix = logs / "tiny.json";
  std::ofstream(matrix) << R"({"name": "tiny", "scenarios": ["cluster"], "seeds": [1, 2],
    "variants": {"seed_generator": "rils"}, "parameters": {"scale": 0.2, "ticks": 3},
    "check_every": 3, "threads": 1})";
  int failed = 0;
  for (std::size_t free : kFreeLevels) {
    disk.Fill(free);
    const fs::path db = disk.dir() / "out" / "results.db";
    const auto r =
        testing::RunDfsr("bench " + matrix.string() + " --quiet --db " + db.string(), logs);
    failed += r.code != 0 ? 1 : 0;
    if (r.code != 0) {
      EXPECT_TRUE(testing::Contains(r.err + r.out, "fail") || testing::Contains(r.err, "error"))
          << r.err;
    }
    ExpectNoTemporaries(disk.dir());
    disk.RemoveFiller();
    ExpectReadableDb(db);
    // With space again the matrix resumes to completion from whatever the failure left.
    if (r.code != 0) {
      const auto again =
          testing::RunDfsr("bench " + matrix.string() + " --quiet --db " + db.string(), logs);
      EXPECT_EQ(again.code, 0) << again.err;
    }
    reports::ResultsDbOptions o;
    o.read_only = true;
    EXPECT_EQ(reports::ResultsDb(db.string(), o).ReadRuns().size(), 2U);
  }
  EXPECT_GE(failed, 2);
  fs::remove_all(logs);
}

TEST(OutputFaults, RoadmapFileOnAFullDisk) {
  SmallDisk disk("roadmap_full", 1024);
  REQUIRE_MOUNTED(disk);
  const fs::path logs = LogDir("roadmap_full");
  fs::create_directories(logs);
  const fs::path map = logs / "blocks.voxels";
  datasets::WriteVoxelFile(map.string(), testing::RandomBlockMap(1));
  int failed = 0;
  for (const char* ext : {".json", ".dfsrmap"}) {
    for (std::size_t free : kFreeLevels) {
      disk.Fill(free);
      const fs::path out = disk.dir() / (std::string("roadmap") + ext);
      const auto r = testing::RunDfsr(
          "roadmap --map " + map.string() + " --coverage 0.5 --quiet --out " + out.string(), logs);
      ExpectWholeOrNamedFailure(r, disk.dir(), std::string("roadmap ") + ext);
      failed += r.code != 0 ? 1 : 0;
      EXPECT_EQ(fs::exists(out), r.code == 0) << out;
      if (r.code == 0) EXPECT_NO_THROW(datasets::ReadRoadmapFile(out.string()));
    }
  }
  EXPECT_GE(failed, 2);  // No space at all, for each format.
  fs::remove_all(logs);
}

/// A PNG cut short lacks its IEND chunk (the last 12 bytes).
bool WholePng(const fs::path& path) {
  const std::string png = testing::ReadFile(path);
  return png.size() > 20 && png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
         png.compare(png.size() - 8, 4, "IEND") == 0;
}

// The pictures and exports (dfsr/viz): PNG figures, PLY and OBJ (+ MTL) meshes, a VTK series
// and the HTML viewer, each on a disk filled to a few free-space levels: whole files, or a
// failure naming the file and the reason, never a cut file or a temporary one left behind.
TEST(OutputFaults, VizExportsOnAFullDisk) {
  SmallDisk disk("viz_full", 1024);
  REQUIRE_MOUNTED(disk);
  const fs::path logs = LogDir("viz_full");
  fs::create_directories(logs);
  const fs::path map = logs / "blocks.voxels";
  datasets::WriteVoxelFile(map.string(), testing::RandomBlockMap(1));
  const std::string from = "--map " + map.string() + " --coverage 0.5 --quiet ";
  struct Case {
    std::string what, args;
  };
  const fs::path out = disk.dir() / "out";
  const std::vector<Case> cases = {
      {"render PNG figures", "render " + from + "--size 320x240 --out " + out.string()},
      {"roadmap PLY", "roadmap " + from + "--out " + (out / "r.ply").string()},
      {"roadmap OBJ", "roadmap " + from + "--out " + (out / "r.obj").string()},
      {"render viewer", "render " + from + "--voxels --out " + (out / "v.html").string()},
      {"run VTK series", "run --scenario cluster --scale 0.2 --ticks 4 --quiet --out " +
                             (logs / "run").string() + " --export-vtk " + (out / "vtk").string()}};
  for (const Case& c : cases) {
    int failed = 0;
    bool skipped = false;
    for (std::size_t free : kFreeLevels) {
      disk.Fill(free);
      std::error_code ec;
      fs::create_directories(out, ec);
      const auto r = testing::RunDfsr(c.args, logs);
      if (r.code != 0 && testing::Contains(r.err, "three.js not found")) {
        skipped = true;  // a build without npm has no viewer to write
        break;
      }
      ExpectWholeOrNamedFailure(r, disk.dir(),
                                c.what + ", " + std::to_string(free) + " bytes free");
      failed += r.code != 0 ? 1 : 0;
      disk.RemoveFiller();
      if (!fs::exists(out)) continue;
      for (const auto& e : fs::recursive_directory_iterator(out)) {
        const fs::path& p = e.path();
        if (p.extension() == ".png") EXPECT_TRUE(WholePng(p)) << c.what << ": " << p;
        if (p.extension() == ".obj") EXPECT_TRUE(fs::exists(fs::path(p).replace_extension(".mtl")));
        if (p.extension() == ".html")
          EXPECT_TRUE(testing::Contains(testing::ReadFile(p), "</html>")) << p;
        if (p.extension() == ".vtp" || p.extension() == ".pvd")
          EXPECT_TRUE(testing::Contains(testing::ReadFile(p), "</VTKFile>")) << p;
        if (p.extension() == ".ply") {
          const std::string ply = testing::ReadFile(p);
          EXPECT_TRUE(testing::Contains(ply, "end_header")) << p;
        }
      }
      if (r.code == 0 && c.what == "render PNG figures")
        for (const char* f : {"map", "slice", "roadmap", "graph", "decomposition"})
          EXPECT_TRUE(WholePng(out / (std::string(f) + ".png"))) << f;
    }
    if (!skipped) EXPECT_GE(failed, 1) << c.what << ": no space at all must fail";
  }
  fs::remove_all(logs);
}

TEST(OutputFaults, ReadOnlyOutputFolder) {
  SmallDisk disk("read_only", 256);
  REQUIRE_MOUNTED(disk);
  fs::create_directories(disk.dir() / "out");
  disk.SetReadOnly(true);
  const fs::path logs = LogDir("read_only");
  fs::create_directories(logs);
  const fs::path map = logs / "blocks.voxels";
  datasets::WriteVoxelFile(map.string(), testing::RandomBlockMap(1));
  const fs::path out = disk.dir() / "out";
  struct Case {
    std::string what, args;
  };
  const std::vector<Case> cases = {
      {"paper", "paper --scenarios cluster --configs default --scale 0.2 --ticks 3 --quiet --out " +
                    out.string()},
      {"run into a new folder",
       "run --scenario cluster --configs default --scale 0.2 --ticks 3 --quiet --out " +
           (out / "new").string()},
      {"roadmap", "roadmap --map " + map.string() + " --quiet --out " + (out / "r.json").string()},
      {"bench",
       "bench " +
           (fs::path(DFSR_TEST_FIXTURES) / ".." / ".." / "bench" / "configs" / "smoke.json")
               .string() +
           " --cell 0 --quiet --db " + (out / "results.db").string()},
  };
  for (const Case& c : cases) {
    const auto r = testing::RunDfsr(c.args, logs);
    EXPECT_NE(r.code, 0) << c.what;
    EXPECT_NE(r.code, 3) << c.what;
    EXPECT_TRUE(testing::Contains(r.err, out.string())) << c.what << ":\n" << r.err;
    EXPECT_TRUE(testing::Contains(r.err, "Read-only file system")) << c.what << ":\n" << r.err;
  }
  disk.SetReadOnly(false);
  fs::remove_all(logs);
}

}  // namespace
}  // namespace dfsr
