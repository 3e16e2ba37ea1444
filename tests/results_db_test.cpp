// The results database: round trip, whole-cell transactions (rolled back or killed), clear
// errors, concurrent writers, and merging databases and JSON lines with duplicate detection.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/results_json.hpp"
#include "support/expect_error.hpp"

namespace dfsr::reports {
namespace {

namespace fs = std::filesystem;

/// A fresh folder per test.
class ResultsDbTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("dfsr_db_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

/// A record with every field set, a NaN, and a seam left out (query).
StoredRun Sample(int i, const std::string& experiment = "matrix_a") {
  RunRecord r;
  r.scenario = i % 2 == 0 ? "cluster" : "sparse";
  r.config = "cfg" + std::to_string(i % 3);
  r.seed = static_cast<std::uint64_t>(i) + (1ULL << 40);
  r.variants = {{"seed", "rils"},
                {"redundancy", "vertex(tol=1e-09)"},
                {"stabbing", "brute"},
                {"graph_update", "prior(skip_opposite=true)"},
                {"door", "chebyshev"}};
  r.map_description = "a map";
  r.dynamic_obstacles = 4;
  r.ticks = 10 + static_cast<std::size_t>(i);
  r.roadmap = {100, 900, 0.91, 1.25, 400, 12, 0.5};
  r.decomposition = EventStats::FromSeconds({0.001, 0.002, 0.004});
  r.restoration = EventStats::FromSeconds({0.0005});
  r.graph_update = {};
  r.tick = EventStats::FromSeconds({0.01, 0.02});
  r.tick.max_ms = std::numeric_limits<double>::quiet_NaN();
  r.samples_ms = {{"decomposition", {1.0, 2.0, 4.0}}, {"restoration", {0.5}}, {"tick", {10, 20}}};
  r.coverage_trace = {{1, 0.01, 0.1}, {2, 0.02, 0.25}, {3, 0.5, 0.91}};
  r.counters = {{"door_lps", 1234}, {"pieces_kept", 7}};
  r.parameters = {{"scale", "0.2"}, {"obstacles", "4"}};
  r.checks = {5, 0, 1, 0};
  r.context = {"abc123", "g++ 12", "-O3 (Release)", "Some CPU", 2, "2026-12-13T06:00:00Z", "host1"};
  r.wall_s = 3.5 + i;
  if (i % 2 == 1) r.host_probe = {1, 7.0 + i, 3.25 + i};  // The even ones without the probe.
  StoredRun s;
  s.experiment = experiment;
  s.matrix = R"({"name":"a"})";
  s.cell = R"({"cell":)" + std::to_string(i) + "}";
  s.cell_key = CellKeyOf(s.cell);
  s.cell_index = i;
  s.record = r;
  return s;
}

void ExpectSameRun(const StoredRun& a, const StoredRun& b) {
  EXPECT_EQ(a.experiment, b.experiment);
  EXPECT_EQ(a.matrix, b.matrix);
  EXPECT_EQ(a.cell_key, b.cell_key);
  EXPECT_EQ(a.cell_index, b.cell_index);
  EXPECT_EQ(a.cell, b.cell);
  EXPECT_EQ(ToJsonLine(a.record), ToJsonLine(b.record));
  EXPECT_EQ(a.record.variants, b.record.variants);
  EXPECT_EQ(a.record.counters, b.record.counters);
  EXPECT_EQ(a.record.parameters, b.record.parameters);
  EXPECT_EQ(a.record.context.threads, b.record.context.threads);
  EXPECT_TRUE(SameResult(a, b));
}

/// Rows in every table but meta, read with plain SQLite.
long long DataRows(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  long long rows = 0;
  for (const char* t : {"experiments", "runs", "run_variants", "run_parameters", "events",
                        "event_samples", "roadmap", "coverage_trace", "checks", "counters"}) {
    sqlite3_stmt* st = nullptr;
    const std::string sql = std::string("SELECT count(*) FROM ") + t;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << t;
    if (sqlite3_step(st) == SQLITE_ROW) rows += sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return rows;
}

void Sql(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

using testing::ErrorMessage;
using testing::ThrowsErrorWith;

TEST_F(ResultsDbTest, RoundTripEqualsTheRecord) {
  const std::string path = Path("sub/dir/r.db");  // Parent folders are created.
  {
    ResultsDb db(path);
    for (int i = 0; i < 3; ++i) db.Insert(Sample(i));
  }
  ResultsDbOptions ro;
  ro.read_only = true;
  const ResultsDb db(path, ro);
  const std::vector<StoredRun> runs = db.ReadRuns();
  ASSERT_EQ(runs.size(), 3U);
  for (int i = 0; i < 3; ++i) ExpectSameRun(runs[static_cast<std::size_t>(i)], Sample(i));
  EXPECT_TRUE(std::isnan(runs[0].record.tick.max_ms));
  EXPECT_TRUE(db.HasCell(Sample(1).cell_key));
  EXPECT_FALSE(db.HasCell("0000000000000000"));
  ExpectSameRun(db.ReadCell(Sample(2).cell_key), Sample(2));
  EXPECT_EQ(db.CellKeys().size(), 3U);
  EXPECT_TRUE(ThrowsErrorWith([&] { db.ReadCell("0000000000000000"); }, "no cell"));
}

TEST_F(ResultsDbTest, RoundTripOfARealRun) {
  datasets::ScenarioOptions so;
  so.scale = 0.2;
  so.ticks = 4;
  bench::RunConfig cfg;
  cfg.variants.Set(variants::Seam::kSeedGenerator, "iris");
  cfg.check_every = 1;
  StoredRun s = CellOfRecord(bench::RunScenario(datasets::MakeScenario("sparse", 2, so), cfg));
  ASSERT_GT(s.record.roadmap.polytopes, 0U);
  ASSERT_FALSE(s.record.samples_ms.empty());
  ResultsDb db(Path("real.db"));
  db.Insert(s);
  ExpectSameRun(db.ReadCell(s.cell_key), s);
}

TEST_F(ResultsDbTest, RolledBackInsertLeavesNothing) {
  const std::string path = Path("r.db");
  ResultsDb db(path);
  const std::string what =
      ErrorMessage([&] { db.InsertForTest(Sample(0), [] { throw Error("disk on fire"); }); });
  EXPECT_EQ(what, "disk on fire");
  EXPECT_FALSE(db.HasCell(Sample(0).cell_key));
  EXPECT_TRUE(db.ReadRuns().empty());
  EXPECT_EQ(DataRows(path), 0);
  // The connection is usable again.
  db.Insert(Sample(0));
  EXPECT_EQ(db.ReadRuns().size(), 1U);
}

TEST_F(ResultsDbTest, KilledWriterLeavesNoHalfWrittenCell) {
  const std::string path = Path("r.db");
  { ResultsDb(path).Insert(Sample(0)); }
  const long long before = DataRows(path);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ResultsDb db(path);
    // Every row of cell 1 is written; the process dies before COMMIT.
    db.InsertForTest(Sample(1), [] { ::raise(SIGKILL); });
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  ResultsDb db(path);
  EXPECT_FALSE(db.HasCell(Sample(1).cell_key));
  ASSERT_EQ(db.ReadRuns().size(), 1U);
  EXPECT_EQ(DataRows(path), before);
  db.Insert(Sample(1));  // And the cell can be written afterwards.
  EXPECT_TRUE(db.HasCell(Sample(1).cell_key));
}

TEST_F(ResultsDbTest, StoredCellIsAnErrorUnlessReplaced) {
  ResultsDb db(Path("r.db"));
  db.Insert(Sample(0));
  StoredRun again = Sample(0);
  again.record.wall_s = 99.0;
  const std::string what = ErrorMessage([&] { db.Insert(again); });
  EXPECT_NE(what.find(again.cell_key), std::string::npos) << what;
  EXPECT_NE(what.find("is stored"), std::string::npos) << what;
  db.Insert(again, true);
  const std::vector<StoredRun> runs = db.ReadRuns();
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].record.wall_s, 99.0);
  // A cell whose key is not its cell's hash is refused.
  StoredRun bad = Sample(3);
  bad.cell_key = "0123456789abcdef";
  EXPECT_TRUE(ThrowsErrorWith([&] { db.Insert(bad); }, "not the key"));
}

TEST_F(ResultsDbTest, AnotherBuildOfTheSameExperimentIsRefused) {
  ResultsDb db(Path("r.db"));
  db.Insert(Sample(0));
  StoredRun other = Sample(1);
  other.record.context.flags = "-O0";
  const std::string what = ErrorMessage([&] { db.Insert(other); });
  EXPECT_NE(what.find("another build"), std::string::npos) << what;
  other.record.context.threads = 8;  // Threads may differ within one experiment.
  other.record.context.flags = Sample(0).record.context.flags;
  db.Insert(other);
  EXPECT_EQ(db.ReadCell(other.cell_key).record.context.threads, 8);
}

TEST_F(ResultsDbTest, ClearErrorsForFilesThatAreNotResultsDatabases) {
  const std::string text = Path("text.db");
  std::ofstream(text) << "this is not a database, just some text that is long enough\n";
  EXPECT_TRUE(ThrowsErrorWith([&] { ResultsDb db(text); }, "is not an SQLite database"));

  const std::string foreign = Path("foreign.db");
  Sql(foreign, "CREATE TABLE t (x INTEGER)");
  EXPECT_TRUE(ThrowsErrorWith([&] { ResultsDb db(foreign); }, "not a dfsr results database"));

  const std::string old = Path("old.db");
  { ResultsDb db(old); }
  Sql(old, "UPDATE meta SET value = '99' WHERE key = 'schema_version'");
  const std::string what = ErrorMessage([&] { ResultsDb db(old); });
  EXPECT_NE(what.find("schema_version 99"), std::string::npos) << what;
  EXPECT_NE(what.find(old), std::string::npos) << what;
  EXPECT_NE(what.find(std::string("reads ") + kSchemaVersion), std::string::npos) << what;

  EXPECT_TRUE(
      ThrowsErrorWith([&] { ResultsDb db("/proc/dfsr_no_such/r.db"); }, "/proc/dfsr_no_such"));
  ResultsDbOptions ro;
  ro.read_only = true;
  EXPECT_TRUE(ThrowsErrorWith([&] { ResultsDb db(Path("missing.db"), ro); }, "does not exist"));
  { ResultsDb(Path("ro.db")).Insert(Sample(0)); }
  ResultsDb ro_db(Path("ro.db"), ro);
  EXPECT_TRUE(ThrowsErrorWith([&] { ro_db.Insert(Sample(1)); }, "read-only"));
  if (::geteuid() != 0) {  // root writes through file modes.
    fs::permissions(Path("ro.db"), fs::perms::owner_read);
    EXPECT_TRUE(ThrowsErrorWith([&] { ResultsDb db(Path("ro.db")); }, "read-only"));
  }
}

TEST_F(ResultsDbTest, ReadsTheHostProbeAndItsAbsence) {
  const std::string path = Path("probe.db");
  {
    ResultsDb db(path);
    db.Insert(Sample(0));
    db.Insert(Sample(1));
  }
  {
    ResultsDbOptions ro;
    ro.read_only = true;
    const std::vector<StoredRun> runs = ResultsDb(path, ro).ReadRuns();
    ASSERT_EQ(runs.size(), 2U);
    EXPECT_EQ(runs[0].record.host_probe.version, 0);
    EXPECT_EQ(runs[1].record.host_probe.version, 1);
    EXPECT_EQ(runs[1].record.host_probe.before_ms, 8.0);
    EXPECT_EQ(runs[1].record.host_probe.after_ms, 4.25);
  }
  // A database from before the probe (no columns), read-only: read as not measured; opened
  // for writing: the columns are added and a probed run lands.
  // (The runs table as it was, rebuilt: SQLite's DROP COLUMN trips over the schema's comments;
  // dfsr makes the view again when it opens the database for writing.)
  Sql(path,
      "DROP VIEW runs_with_variants; "
      "CREATE TABLE runs_before (id INTEGER PRIMARY KEY, experiment_id INTEGER NOT NULL, "
      "cell_key TEXT NOT NULL UNIQUE, cell_index INTEGER NOT NULL, cell TEXT NOT NULL, "
      "scenario TEXT NOT NULL, config TEXT NOT NULL, seed INTEGER NOT NULL, map_description "
      "TEXT NOT NULL, dynamic_obstacles INTEGER NOT NULL, ticks INTEGER NOT NULL, wall_s REAL, "
      "date TEXT NOT NULL, threads INTEGER);"
      "INSERT INTO runs_before SELECT id, experiment_id, cell_key, cell_index, cell, scenario, "
      "config, seed, map_description, dynamic_obstacles, ticks, wall_s, date, threads FROM runs;"
      "DROP TABLE runs; ALTER TABLE runs_before RENAME TO runs;");
  {
    ResultsDbOptions ro;
    ro.read_only = true;
    const std::vector<StoredRun> runs = ResultsDb(path, ro).ReadRuns();
    ASSERT_EQ(runs.size(), 2U);
    EXPECT_EQ(runs[1].record.host_probe.version, 0);
  }
  ResultsDb(path).Insert(Sample(3));
  ResultsDbOptions ro;
  ro.read_only = true;
  ExpectSameRun(ResultsDb(path, ro).ReadCell(Sample(3).cell_key), Sample(3));
}

/// A database in schema version 1 (tests/fixtures/results_db_schema_v1.sql): two runs with the
/// four seam columns and the query and door as 'variant.<seam>' run parameters.
void WriteVersion1Database(const std::string& path) {
  std::ifstream in(std::string(DFSR_TEST_FIXTURES) + "/results_db_schema_v1.sql");
  ASSERT_TRUE(in.good());
  std::stringstream schema;
  schema << in.rdbuf();
  Sql(path, schema.str().c_str());
  Sql(path, R"sql(
    INSERT INTO meta VALUES ('schema_version', '1');
    INSERT INTO experiments VALUES (1, 'old', '{}', 'c0', 'g++', '-O2', 'cpu', 'h', 1, 'd');
    INSERT INTO runs (id, experiment_id, cell_key, cell_index, cell, scenario, config, seed,
                      seed_generator, redundancy, stabbing, graph_update, map_description,
                      dynamic_obstacles, ticks, wall_s, date, threads)
      VALUES (1, 1, 'k1', 0, '{"c":1}', 'cluster', 'default', 1, 'rils(points=centres)',
              'vertex(tol=1e-09)', 'brute', 'prior', 'm', 2, 5, 1.5, 'd', 1),
             (2, 1, 'k2', 1, '{"c":2}', 'sparse', 'default', 2, 'iris', 'lp(tol=1e-09)',
              'rtree(max_elements=16)', 'local', 'm', 2, 5, 2.5, 'd', NULL);
    INSERT INTO run_parameters VALUES (1, 'scale', '0.2'), (1, 'variant.query', 'box'),
                                      (1, 'variant.door', 'chebyshev(root_graph=true)'),
                                      (2, 'variant.query', 'points(spacing=0.1)');
    INSERT INTO checks VALUES (1, 3, 0, 0, 0, 1), (2, 3, 0, 0, 0, 1);
  )sql");
}

std::string QueryText(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  std::string out;
  if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK) {
    while (sqlite3_step(st) == SQLITE_ROW) {
      const auto* t = sqlite3_column_text(st, 0);
      out += (out.empty() ? "" : ",") + std::string(t ? reinterpret_cast<const char*>(t) : "");
    }
  } else {
    out = std::string("error: ") + sqlite3_errmsg(db);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

TEST_F(ResultsDbTest, MigratesAVersion1Database) {
  const std::string path = Path("v1.db");
  WriteVersion1Database(path);
  auto check = [](const ResultsDb& db) {
    const std::vector<StoredRun> runs = db.ReadRuns();
    ASSERT_EQ(runs.size(), 2U);
    const std::map<std::string, std::string> first = {{"seed", "rils(points=centres)"},
                                                      {"redundancy", "vertex(tol=1e-09)"},
                                                      {"stabbing", "brute"},
                                                      {"graph_update", "prior"},
                                                      {"query", "box"},
                                                      {"door", "chebyshev(root_graph=true)"}};
    EXPECT_EQ(runs[0].record.variants, first);
    EXPECT_EQ(runs[0].record.parameters, (std::map<std::string, std::string>{{"scale", "0.2"}}));
    EXPECT_EQ(runs[1].record.variants.at("query"), "points(spacing=0.1)");
    EXPECT_EQ(runs[1].record.variants.count("door"), 0U);
    EXPECT_TRUE(runs[1].record.parameters.empty());
    // Seams filter as columns of runs_with_variants.
    EXPECT_EQ(db.CellKeysWhere("stabbing LIKE 'rtree%'"), std::set<std::string>{"k2"});
    EXPECT_EQ(db.CellKeysWhere("seed_generator = 'rils(points=centres)' AND query = 'box'"),
              std::set<std::string>{"k1"});
  };
  {
    // Read-only: migrated in memory; the file is untouched.
    ResultsDbOptions ro;
    ro.read_only = true;
    check(ResultsDb(path, ro));
    EXPECT_EQ(QueryText(path, "SELECT value FROM meta WHERE key = 'schema_version'"), "1");
  }
  { check(ResultsDb(path)); }  // Read-write: migrated in the file, in one transaction.
  EXPECT_EQ(QueryText(path, "SELECT value FROM meta WHERE key = 'schema_version'"), kSchemaVersion);
  EXPECT_NE(QueryText(path, "SELECT seed_generator FROM runs").find("no such column"),
            std::string::npos);
  EXPECT_EQ(QueryText(path, "SELECT count(*) FROM run_parameters WHERE key LIKE 'variant.%'"), "0");
  EXPECT_EQ(QueryText(path, "SELECT count(*) FROM run_variants"), "11");
  EXPECT_EQ(QueryText(path, "SELECT key FROM seams ORDER BY position"),
            "seed_generator,redundancy,stabbing,graph_update,query,door");
  // Opening it again changes nothing; new runs go beside the migrated ones.
  ResultsDb db(path);
  db.Insert(Sample(0));
  EXPECT_EQ(db.ReadRuns().size(), 3U);
  EXPECT_EQ(db.CellKeysWhere("door IS NULL"), (std::set<std::string>{"k2"}));
}

TEST_F(ResultsDbTest, VariantsAreRowsEverySeamAlike) {
  const std::string path = Path("r.db");
  StoredRun s = Sample(0);
  s.record.variants["query"] = "points(spacing=0.1)";
  s.record.variants["some_future_seam"] = "x(y=1)";  // Stored and read back like the others.
  {
    ResultsDb db(path);
    db.Insert(s);
    ExpectSameRun(db.ReadCell(s.cell_key), s);
    EXPECT_EQ(db.CellKeysWhere("query = 'points(spacing=0.1)' AND stabbing = 'brute'"),
              std::set<std::string>{s.cell_key});
    EXPECT_TRUE(db.CellKeysWhere("query = 'box'").empty());
  }
  EXPECT_EQ(QueryText(path, "SELECT count(*) FROM run_variants"), "7");
  EXPECT_EQ(QueryText(path, "SELECT count(*) FROM run_parameters WHERE key LIKE 'variant.%'"), "0");
}

TEST_F(ResultsDbTest, ConcurrentWritersAllLand) {
  const std::string path = Path("r.db");
  { ResultsDb db(path); }
  constexpr int kWriters = 4;
  constexpr int kEach = 5;
  std::vector<pid_t> pids;
  for (int w = 0; w < kWriters; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      try {
        ResultsDb db(path);
        for (int i = 0; i < kEach; ++i) db.Insert(Sample(w * kEach + i));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "writer %d: %s\n", w, e.what());
        ::_exit(1);
      }
      ::_exit(0);
    }
    pids.push_back(pid);
  }
  for (pid_t pid : pids) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  EXPECT_EQ(ResultsDb(path).CellKeys().size(), static_cast<std::size_t>(kWriters * kEach));
}

TEST_F(ResultsDbTest, MergeSkipsIdenticalDuplicatesAndRefusesConflicts) {
  {
    ResultsDb a(Path("a.db"));
    a.Insert(Sample(0));
    a.Insert(Sample(1));
    ResultsDb b(Path("b.db"));
    b.Insert(Sample(1));  // The same result: e.g. a shard merged twice.
    b.Insert(Sample(2));
    StoredRun rerun = Sample(0);  // The same cell run again: another result.
    rerun.record.wall_s = 42.0;
    ResultsDb c(Path("c.db"));
    c.Insert(rerun);
  }
  ResultsDb out(Path("out.db"));
  const MergeStats s = MergeInto(out, {Path("a.db"), Path("b.db")}, false);
  EXPECT_EQ(s.inserted, 3U);
  EXPECT_EQ(s.identical, 1U);
  EXPECT_EQ(s.replaced, 0U);
  for (int i = 0; i < 3; ++i) ExpectSameRun(out.ReadCell(Sample(i).cell_key), Sample(i));

  const std::string what = ErrorMessage([&] { MergeInto(out, {Path("c.db")}, false); });
  EXPECT_NE(what.find(Sample(0).cell_key), std::string::npos) << what;
  EXPECT_NE(what.find("conflicts"), std::string::npos) << what;
  EXPECT_NE(what.find("c.db"), std::string::npos) << what;
  EXPECT_EQ(out.ReadCell(Sample(0).cell_key).record.wall_s, Sample(0).record.wall_s);

  // A conflict anywhere in an input merges nothing of it.
  {
    ResultsDb d(Path("d.db"));
    d.Insert(Sample(5));
    StoredRun rerun = Sample(1);
    rerun.record.wall_s = 43.0;
    d.Insert(rerun);
  }
  EXPECT_TRUE(ThrowsErrorWith([&] { MergeInto(out, {Path("d.db")}, false); }, "conflicts"));
  EXPECT_FALSE(out.HasCell(Sample(5).cell_key));

  const MergeStats f = MergeInto(out, {Path("c.db")}, true);
  EXPECT_EQ(f.replaced, 1U);
  EXPECT_EQ(out.ReadCell(Sample(0).cell_key).record.wall_s, 42.0);
  EXPECT_EQ(out.CellKeys().size(), 3U);
  EXPECT_TRUE(ThrowsErrorWith([&] { MergeInto(out, {Path("out.db")}, false); }, "is the output"));
}

TEST_F(ResultsDbTest, MergeReadsJsonLinesWithAndWithoutCells) {
  const std::string jsonl = Path("results.jsonl");
  {
    std::ofstream out(jsonl);
    out << ToJsonLine(Sample(0)) << "\n\n" << ToJsonLine(Sample(1).record) << "\n";
  }
  ResultsDb out(Path("out.db"));
  const MergeStats s = MergeInto(out, {jsonl, jsonl}, false);
  EXPECT_EQ(s.inserted, 2U);
  EXPECT_EQ(s.identical, 2U);
  ExpectSameRun(out.ReadCell(Sample(0).cell_key), Sample(0));
  const StoredRun plain = CellOfRecord(Sample(1).record);
  EXPECT_EQ(plain.experiment, "run");
  EXPECT_EQ(plain.cell_index, -1);
  ExpectSameRun(out.ReadCell(plain.cell_key), plain);

  // A database merges with a JSON lines file of the same runs: all identical.
  ResultsDb again(Path("again.db"));
  MergeInto(again, {Path("out.db")}, false);
  EXPECT_EQ(MergeInto(again, {jsonl}, false).identical, 2U);

  std::ofstream(Path("bad.jsonl")) << ToJsonLine(Sample(2)) << "\n{\"scenario\": 1}\n";
  const std::string what = ErrorMessage([&] { MergeInto(out, {Path("bad.jsonl")}, false); });
  EXPECT_NE(what.find("bad.jsonl:2"), std::string::npos) << what;
  EXPECT_FALSE(out.HasCell(Sample(2).cell_key)) << "a bad input merges nothing";
}

}  // namespace
}  // namespace dfsr::reports
