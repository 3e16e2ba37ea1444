// `dfsr bench` and `dfsr merge` end to end on bench/configs/smoke.json: a shard writes exactly
// its cells, a re-run resumes (stored cells are not run again), --force reruns, a --jobs 2 run
// equals the sequential one, and merging finds duplicates.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "dfsr/bench/matrix.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/results_json.hpp"
#include "support/text.hpp"

namespace dfsr {
namespace {

namespace fs = std::filesystem;

const std::string kSmoke =
    (fs::path(DFSR_TEST_FIXTURES) / ".." / ".." / "bench" / "configs" / "smoke.json").string();

/// Runs the dfsr binary with `args` (output to `log`); returns its exit code.
int Dfsr(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(DFSR_BINARY) + " " + args + " >" + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::map<std::string, reports::StoredRun> Runs(const fs::path& db) {
  std::map<std::string, reports::StoredRun> out;
  for (auto& r : reports::ResultsDb(db.string()).ReadRuns()) out[r.cell_key] = r;
  return out;
}

/// The output a Dfsr() call wrote.
std::string Log(const fs::path& p) { return testing::ReadFile(p); }

/// What must not depend on timing: the roadmap, event counts, checks.
std::string Deterministic(const reports::RunRecord& r) {
  std::ostringstream s;
  s << r.scenario << " " << r.seed << " " << r.roadmap.polytopes << " " << r.roadmap.edges << " "
    << r.roadmap.samples << " " << r.decomposition.count << " " << r.restoration.count << " "
    << r.graph_update.count << " " << r.tick.count << " " << r.checks.checked_events << " "
    << r.checks.ok();
  for (const auto& [k, v] : r.variants) s << " " << k << "=" << v;
  for (const auto& [k, v] : r.parameters)
    if (k != "threads") s << " " << k << "=" << v;
  return s.str();
}

TEST(BenchCli, ShardResumeForceJobsAndMerge) {
  const fs::path dir = fs::temp_directory_path() / ("dfsr_bench_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const bench::Matrix m = bench::LoadMatrix(kSmoke);
  ASSERT_EQ(m.cells.size(), 27U);
  const fs::path a = dir / "a.db";
  const fs::path b = dir / "b.db";

  // A shard writes exactly its cells.
  ASSERT_EQ(Dfsr("bench " + kSmoke + " --shard 1/3 --db " + a.string(), dir / "1.log"), 0)
      << Log(dir / "1.log");
  std::set<std::string> shard, stored;
  for (std::size_t i : bench::ShardCells(m.cells.size(), 1, 3)) shard.insert(m.cells[i].key);
  const auto first = Runs(a);
  for (const auto& [k, r] : first) stored.insert(k);
  EXPECT_EQ(stored, shard);

  // The rest of the matrix: the shard's cells are kept, not run again.
  ASSERT_EQ(Dfsr("bench " + kSmoke + " --db " + a.string(), dir / "2.log"), 0)
      << Log(dir / "2.log");
  EXPECT_NE(Log(dir / "2.log").find("9 stored, running 18"), std::string::npos)
      << Log(dir / "2.log");
  const auto all = Runs(a);
  ASSERT_EQ(all.size(), 27U);
  for (const auto& [k, r] : first) EXPECT_TRUE(reports::SameResult(all.at(k), r)) << k;
  for (const auto& [k, r] : all) EXPECT_TRUE(r.record.checks.ok()) << r.cell;
  EXPECT_NE(Log(dir / "2.log").find("median [IQR] CV"), std::string::npos);

  // Nothing left to do: nothing runs.
  ASSERT_EQ(Dfsr("bench " + kSmoke + " --db " + a.string(), dir / "3.log"), 0);
  EXPECT_NE(Log(dir / "3.log").find("27 stored, running 0"), std::string::npos)
      << Log(dir / "3.log");
  for (const auto& [k, r] : Runs(a)) EXPECT_TRUE(reports::SameResult(all.at(k), r)) << k;

  // --force reruns the cell it is given.
  ASSERT_EQ(Dfsr("bench " + kSmoke + " --cell 4 --force --quiet --db " + a.string(), dir / "4.log"),
            0)
      << Log(dir / "4.log");
  const auto forced = Runs(a);
  ASSERT_EQ(forced.size(), 27U);
  for (const auto& [k, r] : forced) {
    const bool rerun = !reports::SameResult(all.at(k), r);
    EXPECT_EQ(rerun, k == m.cells[4].key) << k;
  }

  // Two processes at a time give the same cells, counts and checks as one.
  ASSERT_EQ(Dfsr("bench " + kSmoke + " --jobs 2 --db " + b.string(), dir / "5.log"), 0)
      << Log(dir / "5.log");
  const auto parallel = Runs(b);
  ASSERT_EQ(parallel.size(), 27U);
  for (const auto& [k, r] : parallel) {
    ASSERT_EQ(forced.count(k), 1U) << r.cell;
    EXPECT_EQ(Deterministic(r.record), Deterministic(forced.at(k).record));
    EXPECT_EQ(r.cell, forced.at(k).cell);
    EXPECT_EQ(r.cell_index, forced.at(k).cell_index);
  }

  // Merging: the same database twice is all duplicates; two runs of a cell conflict.
  const fs::path merged = dir / "merged.db";
  ASSERT_EQ(Dfsr("merge " + merged.string() + " " + a.string() + " " + a.string(), dir / "6.log"),
            0)
      << Log(dir / "6.log");
  EXPECT_NE(Log(dir / "6.log").find("27 new cell(s), 27 identical duplicate(s) skipped"),
            std::string::npos)
      << Log(dir / "6.log");
  EXPECT_EQ(Dfsr("merge " + merged.string() + " " + b.string(), dir / "7.log"), 2);
  EXPECT_NE(Log(dir / "7.log").find("conflicts"), std::string::npos) << Log(dir / "7.log");
  ASSERT_EQ(Dfsr("merge --force " + merged.string() + " " + b.string(), dir / "8.log"), 0);
  EXPECT_NE(Log(dir / "8.log").find("27 replaced"), std::string::npos) << Log(dir / "8.log");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dfsr
