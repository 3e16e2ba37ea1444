#include "dfsr/reports/results_db.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>

#include "dfsr/geometry/fnv1a.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/results_json.hpp"
#include "dfsr/reports/schema_sql.hpp"  // Generated from reports/schema.sql (CMakeLists.txt).
#include "dfsr/variants/seams.hpp"

namespace dfsr::reports {
namespace {

using Json = nlohmann::json;  // Sorted keys: dump() is the canonical text.

/// A prepared statement with typed binds and reads; every failure is a dfsr::Error naming the
/// database.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) Fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(stmt_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& Bind(int i, const std::string& v) {
    Check(sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& Bind(int i, long long v) {
    Check(sqlite3_bind_int64(stmt_, i, v));
    return *this;
  }
  Stmt& BindCount(int i, std::size_t v) { return Bind(i, static_cast<long long>(v)); }
  /// JSON and dfsr write non-finite numbers as null; so does the database.
  Stmt& BindReal(int i, double v) {
    Check(std::isfinite(v) ? sqlite3_bind_double(stmt_, i, v) : sqlite3_bind_null(stmt_, i));
    return *this;
  }

  /// Steps once; true while there is a row.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail("step");
  }
  void Run() {
    while (Step()) {
    }
    Reset();
  }
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  std::string Text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(p));
  }
  long long Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  std::size_t Count(int col) const { return static_cast<std::size_t>(Int(col)); }
  double Real(int col) const {
    return sqlite3_column_type(stmt_, col) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                          : sqlite3_column_double(stmt_, col);
  }

 private:
  void Check(int rc) const {
    if (rc != SQLITE_OK) Fail("bind");
  }
  [[noreturn]] void Fail(const char* what) const {
    throw Error("results database " + path_ + ": " + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* stmt_ = nullptr;
};

void Exec(sqlite3* db, const std::string& path, const char* sql) {
  char* msg = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    const std::string text = msg != nullptr ? msg : sqlite3_errmsg(db);
    sqlite3_free(msg);
    throw Error("results database " + path + ": " + text);
  }
}

/// BEGIN IMMEDIATE takes the write lock up front, so two writers never deadlock upgrading
/// read locks; the destructor rolls back anything not committed.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::string& path) : db_(db), path_(path) {
    Exec(db_, path_, "BEGIN IMMEDIATE");
  }
  ~Transaction() {
    if (open_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit() {
    Exec(db_, path_, "COMMIT");
    open_ = false;
  }

 private:
  sqlite3* db_;
  const std::string& path_;
  bool open_ = true;
};

const char* const kEventKinds[] = {"decomposition", "restoration", "graph_update", "tick"};

EventStats& EventOf(RunRecord& r, const std::string& kind) {
  if (kind == "decomposition") return r.decomposition;
  if (kind == "restoration") return r.restoration;
  if (kind == "graph_update") return r.graph_update;
  if (kind == "tick") return r.tick;
  throw Error("results database: unknown event kind '" + kind + "'");
}

std::string Describe(const StoredRun& s) {
  return "cell " + s.cell_key + " (" + s.record.scenario + ", seed " +
         std::to_string(s.record.seed) + ", config " + s.record.config + ")";
}

bool IsSqliteFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[16] = {};
  in.read(magic, sizeof magic);
  return in.gcount() == sizeof magic && std::string(magic, 15) == "SQLite format 3";
}

/// SQL text of a string literal.
std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

/// Writes the code's seam table into `seams` and (re)creates the view runs_with_variants (the
/// runs with one column per seam, by its matrix key) when they differ from it. In a write
/// transaction.
void EnsureSeams(sqlite3* db, const std::string& path) {
  std::string stored, wanted;
  {
    Stmt s(db, path, "SELECT name, key, title, position FROM seams ORDER BY position");
    while (s.Step())
      stored += s.Text(0) + "|" + s.Text(1) + "|" + s.Text(2) + "|" + s.Text(3) + "\n";
  }
  std::string columns;
  for (const variants::SeamInfo& info : variants::Seams()) {
    wanted += std::string(info.record) + "|" + info.key + "|" + info.title + "|" +
              std::to_string(static_cast<int>(info.seam)) + "\n";
    columns += ", (SELECT v.spec FROM run_variants v WHERE v.run_id = r.id AND v.seam = " +
               Quoted(info.record) + ") AS \"" + info.key + "\"";
  }
  if (stored == wanted) return;
  Exec(db, path, "DELETE FROM seams");
  Stmt ins(db, path, "INSERT INTO seams (name, key, title, position) VALUES (?, ?, ?, ?)");
  for (const variants::SeamInfo& info : variants::Seams()) {
    ins.Bind(1, std::string(info.record)).Bind(2, std::string(info.key));
    ins.Bind(3, std::string(info.title)).Bind(4, static_cast<long long>(info.seam)).Run();
  }
  Exec(db, path, "DROP VIEW IF EXISTS runs_with_variants");
  Exec(db, path,
       ("CREATE VIEW runs_with_variants AS SELECT r.*" + columns + " FROM runs r").c_str());
}

/// True if `table` has `column` (columns added to a table of an older database).
bool HasColumn(sqlite3* db, const std::string& path, const char* table, const char* column) {
  Stmt s(db, path,
         ("SELECT count(*) FROM pragma_table_info('" + std::string(table) + "') WHERE name = '" +
          column + "'")
             .c_str());
  return s.Step() && s.Int(0) > 0;
}

/// Schema version 1 -> 2: the four seam columns of runs and the 'variant.<seam>' run
/// parameters become run_variants rows. In a write transaction; the new tables exist.
void MigrateFromVersion1(sqlite3* db, const std::string& path) {
  for (const char* column : {"seed_generator", "redundancy", "stabbing", "graph_update"}) {
    const std::string record = std::string(column) == "seed_generator" ? "seed" : column;
    Exec(db, path,
         ("INSERT INTO run_variants (run_id, seam, spec) SELECT id, " + Quoted(record) + ", " +
          column + " FROM runs")
             .c_str());
    Exec(db, path, ("ALTER TABLE runs DROP COLUMN " + std::string(column)).c_str());
  }
  Exec(db, path,
       "INSERT INTO run_variants (run_id, seam, spec) SELECT run_id, substr(key, 9), value "
       "FROM run_parameters WHERE key LIKE 'variant.%'");
  Exec(db, path, "DELETE FROM run_parameters WHERE key LIKE 'variant.%'");
  Exec(db, path, "UPDATE meta SET value = '2' WHERE key = 'schema_version'");
}

}  // namespace

std::string CellKeyOf(const std::string& canonical_json) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(Fnv1aOf(canonical_json)));
  return buf;
}

StoredRun CellOfRecord(const RunRecord& record, const std::string& experiment) {
  StoredRun s;
  s.experiment = experiment;
  s.record = record;
  Json cell = {{"scenario", record.scenario},
               {"config", record.config},
               {"seed", record.seed},
               {"variants", record.variants},
               {"parameters", record.parameters}};
  s.cell = cell.dump();
  s.cell_key = CellKeyOf(s.cell);
  return s;
}

bool SameResult(const StoredRun& a, const StoredRun& b) {
  return a.cell_key == b.cell_key && a.cell == b.cell &&
         ToJsonLine(a.record) == ToJsonLine(b.record);
}

std::string ToJsonLine(const StoredRun& run) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ToJsonLine(run.record));
  j["experiment"] = run.experiment;
  j["matrix"] = nlohmann::ordered_json::parse(run.matrix);
  j["cell_key"] = run.cell_key;
  j["cell_index"] = run.cell_index;
  j["cell"] = nlohmann::ordered_json::parse(run.cell);
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

StoredRun StoredRunFromJsonLine(const std::string& line) {
  const RunRecord record = FromJsonLine(line);  // Validates the record part.
  const Json j = Json::parse(line);
  if (!j.contains("cell_key")) return CellOfRecord(record);
  StoredRun s;
  s.record = record;
  try {
    s.experiment = j.at("experiment").get<std::string>();
    s.matrix = j.at("matrix").dump();
    s.cell_key = j.at("cell_key").get<std::string>();
    s.cell_index = j.at("cell_index").get<long long>();
    s.cell = j.at("cell").dump();
  } catch (const Json::exception& e) {
    throw Error(std::string("results JSON: bad cell keys (experiment, matrix, cell_key, "
                            "cell_index, cell): ") +
                e.what());
  }
  if (CellKeyOf(s.cell) != s.cell_key)
    throw Error("results JSON: cell_key " + s.cell_key + " is not the key of its cell");
  return s;
}

ResultsDb::ResultsDb(const std::string& path, const ResultsDbOptions& options)
    : path_(path), read_only_(options.read_only) {
  namespace fs = std::filesystem;
  if (read_only_ && !fs::exists(path)) throw Error("results database " + path + " does not exist");
  if (!read_only_ && fs::path(path).has_parent_path()) {
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
    if (ec)
      throw Error("cannot create the directory of results database " + path + ": " + ec.message());
  }
  const int flags = read_only_ ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    // SQLite's "unable to open database file" does not say why: the system's reason does
    // (a read-only file system, a full disk, permissions). Its last errno is that of its
    // read-only retry, so a folder that cannot be written is asked first.
    const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : ".";
    int os_error = db_ != nullptr ? sqlite3_system_errno(db_) : 0;
    if (!read_only_ && ::access(dir.c_str(), W_OK) != 0) os_error = errno;
    if (os_error != 0) msg += std::string(" (") + std::strerror(os_error) + ")";
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error("cannot open results database " + path + ": " + msg);
  }
  try {
    sqlite3_busy_timeout(db_, options.busy_timeout_ms);
    if (!read_only_ && sqlite3_db_readonly(db_, "main") == 1)
      throw Error("results database " + path + " is read-only (cannot write results there)");
    long long tables = 0;
    {
      // The first read: a file that is not a database fails here.
      sqlite3_stmt* st = nullptr;
      const int rc =
          sqlite3_prepare_v2(db_, "SELECT count(*) FROM sqlite_master", -1, &st, nullptr);
      if (rc == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) tables = sqlite3_column_int64(st, 0);
      const int err = sqlite3_errcode(db_);
      sqlite3_finalize(st);
      if (err == SQLITE_NOTADB || err == SQLITE_CORRUPT)
        throw Error(path + " is not an SQLite database (expected a dfsr results database)");
      if (rc != SQLITE_OK)
        throw Error("cannot read results database " + path + ": " + sqlite3_errmsg(db_));
    }
    if (tables == 0) {
      if (read_only_) throw Error(path + " is an empty database, not a dfsr results database");
      // WAL lets readers run beside one writer; set before the first write, once per file.
      Exec(db_, path_, "PRAGMA journal_mode=WAL");
      Transaction t(db_, path_);
      Exec(db_, path_, kSchemaSql);  // IF NOT EXISTS: a concurrent creator is harmless.
      Stmt(db_, path_, "INSERT OR IGNORE INTO meta (key, value) VALUES ('schema_version', ?)")
          .Bind(1, std::string(kSchemaVersion))
          .Run();
      t.Commit();
    }
    {
      // Scoped: a statement left stepping keeps a read transaction open, and a write
      // transaction begun under it fails at once when another writer committed meanwhile.
      Stmt has(db_, path_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='meta'");
      if (!has.Step() || has.Int(0) == 0)
        throw Error(path +
                    " is an SQLite database but not a dfsr results database (no meta table)");
    }
    auto version = [&] {
      Stmt s(db_, path_, "SELECT value FROM meta WHERE key='schema_version'");
      return s.Step() ? s.Text(0) : std::string("(none)");
    };
    const std::string v = version();
    if (v == "1") {
      if (read_only_) {
        // Read-only: the file stays as it is; its migrated copy lives in memory.
        sqlite3* copy = nullptr;
        if (sqlite3_open(":memory:", &copy) != SQLITE_OK) {
          sqlite3_close(copy);
          throw Error("results database " + path + ": cannot open an in-memory copy");
        }
        sqlite3_backup* b = sqlite3_backup_init(copy, "main", db_, "main");
        const int rc = b == nullptr ? SQLITE_ERROR : sqlite3_backup_step(b, -1);
        sqlite3_backup_finish(b);
        if (rc != SQLITE_DONE) {
          const std::string msg = sqlite3_errmsg(copy);
          sqlite3_close(copy);
          throw Error("results database " + path + ": cannot copy it for migration: " + msg);
        }
        sqlite3_close(db_);
        db_ = copy;
      }
      Transaction t(db_, path_);
      if (version() == "1") {  // Another writer may have migrated it meanwhile.
        Exec(db_, path_, kSchemaSql);
        MigrateFromVersion1(db_, path_);
        EnsureSeams(db_, path_);
      }
      t.Commit();
    } else if (v != kSchemaVersion) {
      throw Error("results database " + path + " has schema_version " + v + "; this dfsr reads " +
                  kSchemaVersion + " (and migrates version 1)");
    }
    if (!read_only_) {
      Transaction t(db_, path_);
      // Tables added since (the navigation ones) appear in older databases too.
      Exec(db_, path_, kSchemaSql);
      // Columns added since (session 19): NULL in the rows written before.
      if (!HasColumn(db_, path_, "navigation_collisions", "unavoidable_from_s"))
        Exec(db_, path_, "ALTER TABLE navigation_collisions ADD COLUMN unavoidable_from_s REAL");
      // Session 27: the host probe.
      for (const auto& [name, type] :
           {std::pair{"host_probe_version", "INTEGER"}, std::pair{"host_probe_before_ms", "REAL"},
            std::pair{"host_probe_after_ms", "REAL"}})
        if (!HasColumn(db_, path_, "runs", name))
          Exec(db_, path_,
               (std::string("ALTER TABLE runs ADD COLUMN ") + name + " " + type).c_str());
      EnsureSeams(db_, path_);
      t.Commit();
    }
    Exec(db_, path_, "PRAGMA foreign_keys=ON");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultsDb::~ResultsDb() { sqlite3_close(db_); }

bool ResultsDb::HasCell(const std::string& cell_key) const {
  Stmt s(db_, path_, "SELECT 1 FROM runs WHERE cell_key = ?");
  s.Bind(1, cell_key);
  return s.Step();
}

std::set<std::string> ResultsDb::CellKeys() const {
  std::set<std::string> keys;
  Stmt s(db_, path_, "SELECT cell_key FROM runs");
  while (s.Step()) keys.insert(s.Text(0));
  return keys;
}

void ResultsDb::Insert(const StoredRun& run, bool replace) {
  if (read_only_) throw Error("results database " + path_ + " was opened read-only");
  Transaction t(db_, path_);
  InsertRows(run, replace);
  t.Commit();
}

void ResultsDb::InsertForTest(const StoredRun& run, const std::function<void()>& before_commit) {
  if (read_only_) throw Error("results database " + path_ + " was opened read-only");
  Transaction t(db_, path_);
  InsertRows(run, false);
  before_commit();
  t.Commit();
}

long long ResultsDb::ExperimentId(const std::string& name, const std::string& matrix,
                                  const RunContext& c) {
  // The experiment: one per (name, matrix, commit, host), created by its first run.
  {
    Stmt find(db_, path_,
              "SELECT id, compiler, flags, cpu FROM experiments WHERE name = ? AND matrix = ? "
              "AND commit_id = ? AND host = ?");
    find.Bind(1, name).Bind(2, matrix).Bind(3, c.commit).Bind(4, c.host);
    if (find.Step()) {
      if (find.Text(1) != c.compiler || find.Text(2) != c.flags || find.Text(3) != c.cpu) {
        throw Error("results database " + path_ + ": experiment '" + name + "' at commit " +
                    c.commit + " on " + c.host +
                    " was recorded by another build (compiler, flags or CPU differ: '" +
                    find.Text(2) + "' vs '" + c.flags + "'); write to another database");
      }
      return find.Int(0);
    }
  }
  Stmt ins(db_, path_,
           "INSERT INTO experiments (name, matrix, commit_id, compiler, flags, cpu, host, "
           "threads, date) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  ins.Bind(1, name).Bind(2, matrix).Bind(3, c.commit).Bind(4, c.compiler);
  ins.Bind(5, c.flags).Bind(6, c.cpu).Bind(7, c.host).Bind(8, static_cast<long long>(c.threads));
  ins.Bind(9, c.date).Run();
  return sqlite3_last_insert_rowid(db_);
}

void ResultsDb::InsertNavigation(const std::vector<NavigationTrialRecord>& trials) {
  if (read_only_) throw Error("results database " + path_ + " is open read-only");
  Transaction t(db_, path_);
  for (const NavigationTrialRecord& r : trials) {
    if (CellKeyOf(r.cell) != r.cell_key)
      throw Error("results database: navigation trial " + std::to_string(r.index) +
                  ": cell_key is not the key of its cell");
    long long cell_id = -1;
    {
      Stmt find(db_, path_, "SELECT id FROM navigation_cells WHERE cell_key = ?");
      find.Bind(1, r.cell_key);
      if (find.Step()) cell_id = find.Int(0);
    }
    if (cell_id < 0) {
      const long long experiment_id = ExperimentId("navigate", "{}", r.context);
      Stmt ins(db_, path_,
               "INSERT INTO navigation_cells (experiment_id, cell_key, cell, scenario, config, "
               "experiment, seed, search, linear_solver, prediction, warm_start, threads, date) "
               "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      ins.Bind(1, experiment_id).Bind(2, r.cell_key).Bind(3, r.cell).Bind(4, r.scenario);
      ins.Bind(5, r.config).Bind(6, r.experiment).Bind(7, r.seed).Bind(8, r.search);
      ins.Bind(9, r.linear_solver).BindReal(10, r.prediction_s);
      ins.Bind(11, static_cast<long long>(r.warm_start));
      ins.Bind(12, static_cast<long long>(r.context.threads)).Bind(13, r.context.date).Run();
      cell_id = sqlite3_last_insert_rowid(db_);
    }
    for (const char* sql : {"DELETE FROM navigation_trials WHERE cell_id = ? AND idx = ?",
                            "DELETE FROM navigation_replans WHERE cell_id = ? AND trial = ?",
                            "DELETE FROM navigation_snapshots WHERE cell_id = ? AND trial = ?",
                            "DELETE FROM navigation_tracks WHERE cell_id = ? AND trial = ?",
                            "DELETE FROM navigation_collisions WHERE cell_id = ? AND trial = ?"})
      Stmt(db_, path_, sql).Bind(1, cell_id).Bind(2, static_cast<long long>(r.index)).Run();
    auto point = [](const std::array<double, 3>& p) { return Json(p).dump(); };
    Stmt ins(db_, path_,
             "INSERT INTO navigation_trials (cell_id, idx, start, goal, reached, success, "
             "collisions, static_collisions, obstacle_collisions, time_s, flown_m, shortest_m, "
             "initial_corridor_m, replans, replan_failures, stops, fallbacks, failure) VALUES "
             "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    ins.Bind(1, cell_id).Bind(2, static_cast<long long>(r.index)).Bind(3, point(r.start));
    ins.Bind(4, point(r.goal)).Bind(5, static_cast<long long>(r.reached));
    ins.Bind(6, static_cast<long long>(r.success)).Bind(7, r.collisions);
    ins.Bind(8, r.static_collisions).Bind(9, r.obstacle_collisions).BindReal(10, r.time_s);
    ins.BindReal(11, r.flown_m).BindReal(12, r.shortest_m).BindReal(13, r.initial_corridor_m);
    ins.Bind(14, r.replans).Bind(15, r.replan_failures).Bind(16, r.stops);
    ins.Bind(17, r.fallbacks).Bind(18, r.failure).Run();
    Stmt rep(db_, path_,
             "INSERT INTO navigation_replans (cell_id, trial, idx, update_ms, search_ms, "
             "trajectory_ms, qp_iterations, qp_attempts) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < r.replan_samples.size(); ++i) {
      const NavigationReplan& p = r.replan_samples[i];
      rep.Bind(1, cell_id).Bind(2, static_cast<long long>(r.index));
      rep.Bind(3, static_cast<long long>(i)).BindReal(4, p.update_ms).BindReal(5, p.search_ms);
      rep.BindReal(6, p.trajectory_ms).Bind(7, p.qp_iterations).Bind(8, p.qp_attempts).Run();
    }
    if (!r.pictures.empty()) {
      Stmt snap(db_, path_,
                "INSERT INTO navigation_snapshots (cell_id, trial, idx, event, role, reason, "
                "time_s, data) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
      for (std::size_t i = 0; i < r.pictures.snapshots.size(); ++i) {
        const NavigationSnapshot& sn = r.pictures.snapshots[i];
        snap.Bind(1, cell_id).Bind(2, static_cast<long long>(r.index));
        snap.Bind(3, static_cast<long long>(i)).Bind(4, static_cast<long long>(sn.event));
        snap.Bind(5, sn.role).Bind(6, sn.reason).BindReal(7, sn.time_s);
        snap.Bind(8, SnapshotToJson(sn)).Run();
      }
      Stmt track(db_, path_,
                 "INSERT INTO navigation_tracks (cell_id, trial, track, map) VALUES (?, ?, ?, ?)");
      track.Bind(1, cell_id).Bind(2, static_cast<long long>(r.index));
      track.Bind(3, TrackToJson(r.pictures.track)).Bind(4, MapSliceToJson(r.pictures.map)).Run();
    }
    Stmt col(db_, path_,
             "INSERT INTO navigation_collisions (cell_id, trial, idx, t, cause, obstacle, "
             "position, velocity, since_tick_s, since_replan_s, closing_speed, "
             "obstacle_normal_speed, robot_normal_speed, in_roadmap_leaf, in_corridor, holding, "
             "covered_at_tick, unavoidable_from_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
             "?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < r.collision_episodes.size(); ++i) {
      const NavigationCollision& c = r.collision_episodes[i];
      col.Bind(1, cell_id).Bind(2, static_cast<long long>(r.index));
      col.Bind(3, static_cast<long long>(i)).BindReal(4, c.t).Bind(5, c.cause);
      col.Bind(6, static_cast<long long>(c.obstacle)).Bind(7, point(c.position));
      col.Bind(8, point(c.velocity)).BindReal(9, c.since_tick_s).BindReal(10, c.since_replan_s);
      col.BindReal(11, c.closing_speed).BindReal(12, c.obstacle_normal_speed);
      col.BindReal(13, c.robot_normal_speed).Bind(14, static_cast<long long>(c.in_roadmap_leaf));
      col.Bind(15, static_cast<long long>(c.in_corridor));
      col.Bind(16, static_cast<long long>(c.holding));
      col.Bind(17, static_cast<long long>(c.covered_at_tick));
      col.BindReal(18, c.unavoidable_from_s).Run();
    }
  }
  t.Commit();
}

std::vector<NavigationTrialRecord> ResultsDb::ReadNavigation() const {
  std::vector<NavigationTrialRecord> out;
  {
    Stmt has(db_, path_,
             "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='navigation_cells'");
    if (!has.Step() || has.Int(0) == 0) return out;
  }
  Stmt s(db_, path_,
         "SELECT c.id, c.cell_key, c.cell, c.scenario, c.config, c.experiment, c.seed, c.search, "
         "c.linear_solver, c.prediction, c.warm_start, c.threads, c.date, e.commit_id, "
         "e.compiler, e.flags, e.cpu, e.host, t.idx, t.start, t.goal, t.reached, t.success, "
         "t.collisions, t.static_collisions, t.obstacle_collisions, t.time_s, t.flown_m, "
         "t.shortest_m, t.initial_corridor_m, t.replans, t.replan_failures, t.stops, "
         "t.fallbacks, t.failure FROM navigation_trials t JOIN navigation_cells c ON c.id = "
         "t.cell_id JOIN experiments e ON e.id = c.experiment_id ORDER BY c.id, t.idx");
  std::vector<long long> cell_ids;
  while (s.Step()) {
    NavigationTrialRecord r;
    cell_ids.push_back(s.Int(0));
    r.cell_key = s.Text(1);
    r.cell = s.Text(2);
    r.scenario = s.Text(3);
    r.config = s.Text(4);
    r.experiment = s.Text(5);
    r.seed = s.Int(6);
    r.search = s.Text(7);
    r.linear_solver = s.Text(8);
    r.prediction_s = s.Real(9);
    r.warm_start = s.Int(10) != 0;
    {
      const Json cell = Json::parse(r.cell);
      r.replan_trigger = cell.value("replan_trigger", std::string("corridor_changed"));
      r.tick_margin = cell.value("tick_margin", false);
      r.evade = cell.value("evade", false);
      r.evade_sweep = cell.value("evade_sweep", false);
      r.evade_predicted = cell.value("evade_predicted", false);
    }
    r.context.threads = static_cast<int>(s.Int(11));
    r.context.date = s.Text(12);
    r.context.commit = s.Text(13);
    r.context.compiler = s.Text(14);
    r.context.flags = s.Text(15);
    r.context.cpu = s.Text(16);
    r.context.host = s.Text(17);
    r.index = static_cast<int>(s.Int(18));
    const Json start = Json::parse(s.Text(19)), goal = Json::parse(s.Text(20));
    for (std::size_t a = 0; a < 3; ++a) {
      r.start[a] = start.at(a).get<double>();
      r.goal[a] = goal.at(a).get<double>();
    }
    r.reached = s.Int(21) != 0;
    r.success = s.Int(22) != 0;
    r.collisions = s.Int(23);
    r.static_collisions = s.Int(24);
    r.obstacle_collisions = s.Int(25);
    r.time_s = s.Real(26);
    r.flown_m = s.Real(27);
    r.shortest_m = s.Real(28);
    r.initial_corridor_m = s.Real(29);
    r.replans = s.Int(30);
    r.replan_failures = s.Int(31);
    r.stops = s.Int(32);
    r.fallbacks = s.Int(33);
    r.failure = s.Text(34);
    out.push_back(std::move(r));
  }
  Stmt rep(db_, path_,
           "SELECT update_ms, search_ms, trajectory_ms, qp_iterations, qp_attempts FROM "
           "navigation_replans WHERE cell_id = ? AND trial = ? ORDER BY idx");
  for (std::size_t i = 0; i < out.size(); ++i) {
    rep.Bind(1, cell_ids[i]).Bind(2, static_cast<long long>(out[i].index));
    while (rep.Step())
      out[i].replan_samples.push_back(
          {rep.Real(0), rep.Real(1), rep.Real(2), rep.Int(3), rep.Int(4)});
    rep.Reset();
  }
  // Tables a database written before them lacks (then no trial has their rows).
  auto has_tables = [this](const char* names, long long count) {
    const std::string sql =
        std::string("SELECT count(*) FROM sqlite_master WHERE type='table' AND name IN (") + names +
        ")";
    Stmt has(db_, path_, sql.c_str());
    return has.Step() && has.Int(0) == count;
  };
  if (has_tables("'navigation_collisions'", 1)) {
    // A read-only database from before session 19 has no unavoidable_from_s: read as NULL.
    const std::string unavoidable =
        HasColumn(db_, path_, "navigation_collisions", "unavoidable_from_s") ? "unavoidable_from_s"
                                                                             : "NULL";
    Stmt col(
        db_, path_,
        ("SELECT t, cause, obstacle, position, velocity, since_tick_s, since_replan_s, "
         "closing_speed, obstacle_normal_speed, robot_normal_speed, in_roadmap_leaf, "
         "in_corridor, holding, covered_at_tick, " +
         unavoidable + " FROM navigation_collisions WHERE cell_id = ? AND trial = ? ORDER BY idx")
            .c_str());
    for (std::size_t i = 0; i < out.size(); ++i) {
      col.Bind(1, cell_ids[i]).Bind(2, static_cast<long long>(out[i].index));
      while (col.Step()) {
        NavigationCollision c;
        c.t = col.Real(0);
        c.cause = col.Text(1);
        c.obstacle = static_cast<int>(col.Int(2));
        const Json position = Json::parse(col.Text(3)), velocity = Json::parse(col.Text(4));
        for (std::size_t a = 0; a < 3; ++a) {
          c.position[a] = position.at(a).get<double>();
          c.velocity[a] = velocity.at(a).get<double>();
        }
        c.since_tick_s = col.Real(5);
        c.since_replan_s = col.Real(6);
        c.closing_speed = col.Real(7);
        c.obstacle_normal_speed = col.Real(8);
        c.robot_normal_speed = col.Real(9);
        c.in_roadmap_leaf = col.Int(10) != 0;
        c.in_corridor = col.Int(11) != 0;
        c.holding = col.Int(12) != 0;
        c.covered_at_tick = col.Int(13) != 0;
        c.unavoidable_from_s = col.Real(14);
        out[i].collision_episodes.push_back(c);
      }
      col.Reset();
    }
  }
  if (!has_tables("'navigation_snapshots', 'navigation_tracks'", 2)) return out;
  Stmt snap(db_, path_,
            "SELECT idx, data FROM navigation_snapshots WHERE cell_id = ? AND trial = ? ORDER BY "
            "idx");
  Stmt track(db_, path_,
             "SELECT track, map FROM navigation_tracks WHERE cell_id = ? AND trial = ?");
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::string where = "results database " + path_ + ": navigation trial " +
                              std::to_string(out[i].index) + " of cell " + out[i].cell_key + ": ";
    try {
      snap.Bind(1, cell_ids[i]).Bind(2, static_cast<long long>(out[i].index));
      while (snap.Step()) out[i].pictures.snapshots.push_back(SnapshotFromJson(snap.Text(1)));
      snap.Reset();
      track.Bind(1, cell_ids[i]).Bind(2, static_cast<long long>(out[i].index));
      if (track.Step()) {
        out[i].pictures.track = TrackFromJson(track.Text(0));
        out[i].pictures.map = MapSliceFromJson(track.Text(1));
      } else if (!out[i].pictures.snapshots.empty()) {
        throw Error("snapshots without their track and map (navigation_tracks)");
      }
      track.Reset();
    } catch (const Error& e) {
      throw Error(where + e.what());
    }
  }
  return out;
}

void ResultsDb::InsertRows(const StoredRun& run, bool replace) {
  const RunRecord& r = run.record;
  const RunContext& c = r.context;
  if (CellKeyOf(run.cell) != run.cell_key)
    throw Error("results database: " + Describe(run) + ": cell_key is not the key of its cell");

  const long long experiment_id = ExperimentId(run.experiment, run.matrix, c);

  if (HasCell(run.cell_key)) {
    if (!replace) throw Error("results database " + path_ + ": " + Describe(run) + " is stored");
    for (const char* sql :
         {"DELETE FROM run_parameters WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?)",
          "DELETE FROM run_variants WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?)",
          "DELETE FROM events WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?)",
          "DELETE FROM event_samples WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?)",
          "DELETE FROM roadmap WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?)",
          "DELETE FROM coverage_trace WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?)",
          "DELETE FROM checks WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?)",
          "DELETE FROM counters WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?)",
          "DELETE FROM runs WHERE cell_key = ?"}) {
      Stmt(db_, path_, sql).Bind(1, run.cell_key).Run();
    }
  }

  {
    Stmt ins(db_, path_,
             "INSERT INTO runs (experiment_id, cell_key, cell_index, cell, scenario, config, "
             "seed, map_description, dynamic_obstacles, ticks, wall_s, date, threads, "
             "host_probe_version, host_probe_before_ms, host_probe_after_ms) "
             "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    ins.Bind(1, experiment_id).Bind(2, run.cell_key).Bind(3, run.cell_index).Bind(4, run.cell);
    ins.Bind(5, r.scenario).Bind(6, r.config).Bind(7, static_cast<long long>(r.seed));
    ins.Bind(8, r.map_description);
    ins.BindCount(9, r.dynamic_obstacles).BindCount(10, r.ticks).BindReal(11, r.wall_s);
    ins.Bind(12, c.date).Bind(13, static_cast<long long>(c.threads));
    if (r.host_probe.version > 0) {  // Else the three stay NULL: not measured.
      ins.Bind(14, static_cast<long long>(r.host_probe.version));
      ins.BindReal(15, r.host_probe.before_ms).BindReal(16, r.host_probe.after_ms);
    }
    ins.Run();
  }
  const long long run_id = sqlite3_last_insert_rowid(db_);

  Stmt variant(db_, path_, "INSERT INTO run_variants (run_id, seam, spec) VALUES (?, ?, ?)");
  for (const auto& [seam, spec] : r.variants)
    variant.Bind(1, run_id).Bind(2, seam).Bind(3, spec).Run();

  Stmt param(db_, path_, "INSERT INTO run_parameters (run_id, key, value) VALUES (?, ?, ?)");
  for (const auto& [k, v] : r.parameters) param.Bind(1, run_id).Bind(2, k).Bind(3, v).Run();

  Stmt event(db_, path_,
             "INSERT INTO events (run_id, kind, count, total_s, mean_ms, median_ms, p95_ms, "
             "max_ms) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  RunRecord copy = r;  // EventOf needs a mutable record.
  for (const char* kind : kEventKinds) {
    const EventStats& e = EventOf(copy, kind);
    event.Bind(1, run_id).Bind(2, std::string(kind)).BindCount(3, e.count).BindReal(4, e.total_s);
    event.BindReal(5, e.mean_ms).BindReal(6, e.median_ms).BindReal(7, e.p95_ms);
    event.BindReal(8, e.max_ms).Run();
  }

  Stmt sample(db_, path_, "INSERT INTO event_samples (run_id, kind, idx, ms) VALUES (?, ?, ?, ?)");
  for (const auto& [kind, values] : r.samples_ms) {
    for (std::size_t i = 0; i < values.size(); ++i)
      sample.Bind(1, run_id).Bind(2, kind).BindCount(3, i).BindReal(4, values[i]).Run();
  }

  Stmt roadmap(db_, path_,
               "INSERT INTO roadmap (run_id, polytopes, edges, coverage, build_s, samples, "
               "rejected, graph_build_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  roadmap.Bind(1, run_id).BindCount(2, r.roadmap.polytopes).BindCount(3, r.roadmap.edges);
  roadmap.BindReal(4, r.roadmap.coverage).BindReal(5, r.roadmap.build_s);
  roadmap.BindCount(6, r.roadmap.samples).BindCount(7, r.roadmap.rejected);
  roadmap.BindReal(8, r.roadmap.graph_build_s).Run();

  Stmt trace(db_, path_,
             "INSERT INTO coverage_trace (run_id, idx, polytopes, seconds, coverage) "
             "VALUES (?, ?, ?, ?, ?)");
  for (std::size_t i = 0; i < r.coverage_trace.size(); ++i) {
    const CoveragePoint& p = r.coverage_trace[i];
    trace.Bind(1, run_id).BindCount(2, i).BindCount(3, p.polytopes).BindReal(4, p.seconds);
    trace.BindReal(5, p.coverage).Run();
  }

  Stmt counter(db_, path_, "INSERT INTO counters (run_id, name, value) VALUES (?, ?, ?)");
  for (const auto& [name, value] : r.counters)
    counter.Bind(1, run_id).Bind(2, name).Bind(3, static_cast<long long>(value)).Run();

  Stmt checks(db_, path_,
              "INSERT INTO checks (run_id, checked_events, safety_violations, graph_mismatches, "
              "restore_mismatches, ok) VALUES (?, ?, ?, ?, ?, ?)");
  checks.Bind(1, run_id).BindCount(2, r.checks.checked_events);
  checks.BindCount(3, r.checks.safety_violations).BindCount(4, r.checks.graph_mismatches);
  checks.BindCount(5, r.checks.restore_mismatches).Bind(6, r.checks.ok() ? 1LL : 0LL).Run();
}

namespace {

// The runs with their experiment's context; `probe` reads the host probe's three columns (a
// read-only database from before session 27 has none: "0, NULL, NULL").
std::string RunSelect(const std::string& probe) {
  return "SELECT r.id, e.name, e.matrix, r.cell_key, r.cell_index, r.cell, r.scenario, r.config, "
         "r.seed, r.map_description, r.dynamic_obstacles, r.ticks, r.wall_s, r.date, "
         "COALESCE(r.threads, e.threads), e.commit_id, e.compiler, e.flags, e.cpu, e.host, " +
         probe + " FROM runs r JOIN experiments e ON e.id = r.experiment_id ";
}

}  // namespace

std::vector<StoredRun> ResultsDb::ReadRunsWhere(const std::string& cell_key) const {
  // All runs, or the one of cell_key: the same queries with a filter on the run id.
  const std::string runs_filter = cell_key.empty() ? "" : "WHERE r.cell_key = ?1 ";
  const std::string child_filter =
      cell_key.empty() ? "" : " WHERE run_id IN (SELECT id FROM runs WHERE cell_key = ?1)";
  auto query = [&](const std::string& sql) {
    auto st = std::make_unique<Stmt>(db_, path_, sql.c_str());
    if (!cell_key.empty()) st->Bind(1, cell_key);
    return st;
  };
  std::vector<StoredRun> out;
  std::map<long long, std::size_t> by_id;
  {
    const std::string probe =
        HasColumn(db_, path_, "runs", "host_probe_version")
            ? "COALESCE(r.host_probe_version, 0), r.host_probe_before_ms, r.host_probe_after_ms"
            : "0, NULL, NULL";
    auto q = query(RunSelect(probe) + runs_filter + "ORDER BY r.id");
    Stmt& s = *q;
    while (s.Step()) {
      StoredRun run;
      run.experiment = s.Text(1);
      run.matrix = s.Text(2);
      run.cell_key = s.Text(3);
      run.cell_index = s.Int(4);
      run.cell = s.Text(5);
      RunRecord& r = run.record;
      r.scenario = s.Text(6);
      r.config = s.Text(7);
      r.seed = static_cast<std::uint64_t>(s.Int(8));
      r.map_description = s.Text(9);
      r.dynamic_obstacles = s.Count(10);
      r.ticks = s.Count(11);
      r.wall_s = s.Real(12);
      r.context.date = s.Text(13);
      r.context.threads = static_cast<int>(s.Int(14));
      r.context.commit = s.Text(15);
      r.context.compiler = s.Text(16);
      r.context.flags = s.Text(17);
      r.context.cpu = s.Text(18);
      r.context.host = s.Text(19);
      r.host_probe.version = static_cast<int>(s.Int(20));
      if (r.host_probe.version > 0) {
        r.host_probe.before_ms = s.Real(21);
        r.host_probe.after_ms = s.Real(22);
      }
      by_id[s.Int(0)] = out.size();
      out.push_back(std::move(run));
    }
  }
  auto record_of = [&](long long id) -> RunRecord& { return out[by_id.at(id)].record; };
  {
    auto q = query("SELECT run_id, key, value FROM run_parameters" + child_filter);
    Stmt& s = *q;
    while (s.Step()) record_of(s.Int(0)).parameters[s.Text(1)] = s.Text(2);
  }
  {
    auto q = query("SELECT run_id, seam, spec FROM run_variants" + child_filter);
    Stmt& s = *q;
    while (s.Step()) record_of(s.Int(0)).variants[s.Text(1)] = s.Text(2);
  }
  {
    auto q = query(
        "SELECT run_id, kind, count, total_s, mean_ms, median_ms, p95_ms, max_ms FROM events" +
        child_filter);
    Stmt& s = *q;
    while (s.Step()) {
      EventStats& e = EventOf(record_of(s.Int(0)), s.Text(1));
      e.count = s.Count(2);
      e.total_s = s.Real(3);
      e.mean_ms = s.Real(4);
      e.median_ms = s.Real(5);
      e.p95_ms = s.Real(6);
      e.max_ms = s.Real(7);
    }
  }
  {
    auto q = query("SELECT run_id, kind, ms FROM event_samples" + child_filter +
                   " ORDER BY run_id, kind, idx");
    Stmt& s = *q;
    while (s.Step()) record_of(s.Int(0)).samples_ms[s.Text(1)].push_back(s.Real(2));
  }
  {
    auto q = query(
        "SELECT run_id, polytopes, edges, coverage, build_s, samples, rejected, graph_build_s "
        "FROM roadmap" +
        child_filter);
    Stmt& s = *q;
    while (s.Step()) {
      RoadmapStats& m = record_of(s.Int(0)).roadmap;
      m.polytopes = s.Count(1);
      m.edges = s.Count(2);
      m.coverage = s.Real(3);
      m.build_s = s.Real(4);
      m.samples = s.Count(5);
      m.rejected = s.Count(6);
      m.graph_build_s = s.Real(7);
    }
  }
  {
    auto q = query("SELECT run_id, polytopes, seconds, coverage FROM coverage_trace" +
                   child_filter + " ORDER BY run_id, idx");
    Stmt& s = *q;
    while (s.Step())
      record_of(s.Int(0)).coverage_trace.push_back({s.Count(1), s.Real(2), s.Real(3)});
  }
  {
    auto q = query(
        "SELECT run_id, checked_events, safety_violations, graph_mismatches, "
        "restore_mismatches FROM checks" +
        child_filter);
    Stmt& s = *q;
    while (s.Step()) {
      Checks& k = record_of(s.Int(0)).checks;
      k.checked_events = s.Count(1);
      k.safety_violations = s.Count(2);
      k.graph_mismatches = s.Count(3);
      k.restore_mismatches = s.Count(4);
    }
  }
  {
    auto q = query("SELECT run_id, name, value FROM counters" + child_filter);
    Stmt& s = *q;
    while (s.Step()) record_of(s.Int(0)).counters[s.Text(1)] = static_cast<std::uint64_t>(s.Int(2));
  }
  return out;
}

std::vector<StoredRun> ResultsDb::ReadRuns() const { return ReadRunsWhere(""); }

std::set<std::string> ResultsDb::CellKeysWhere(const std::string& where) const {
  if (where.empty()) return CellKeys();
  // The newlines keep a trailing "--" comment in the expression from eating the parenthesis.
  const std::string sql = "SELECT cell_key FROM runs_with_variants WHERE (\n" + where + "\n)";
  sqlite3_stmt* stmt = nullptr;
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, &tail) != SQLITE_OK || stmt == nullptr) {
    sqlite3_finalize(stmt);
    throw Error("report: --where '" + where +
                "' is not a valid SQL expression over the runs and their seams "
                "(runs_with_variants): " +
                sqlite3_errmsg(db_));
  }
  const bool one_statement =
      tail == nullptr || std::string(tail).find_first_not_of(" \t\r\n") == std::string::npos;
  if (!one_statement || sqlite3_stmt_readonly(stmt) == 0) {
    sqlite3_finalize(stmt);
    throw Error("report: --where must be one read-only SQL expression");
  }
  std::set<std::string> keys;
  int step = 0;
  while ((step = sqlite3_step(stmt)) == SQLITE_ROW) {
    const auto* text = sqlite3_column_text(stmt, 0);
    if (text != nullptr) keys.insert(reinterpret_cast<const char*>(text));
  }
  const std::string msg = sqlite3_errmsg(db_);
  sqlite3_finalize(stmt);
  if (step != SQLITE_DONE) throw Error("report: --where '" + where + "': " + msg);
  return keys;
}

StoredRun ResultsDb::ReadCell(const std::string& cell_key) const {
  if (cell_key.empty()) throw Error("results database " + path_ + ": empty cell key");
  std::vector<StoredRun> runs = ReadRunsWhere(cell_key);
  if (runs.empty()) throw Error("results database " + path_ + ": no cell " + cell_key);
  return std::move(runs.front());
}

MergeStats MergeInto(ResultsDb& out, const std::vector<std::string>& inputs, bool force) {
  MergeStats stats;
  std::map<std::string, std::string> source_of;  // cell_key -> input it came from
  for (const std::string& input : inputs) {
    if (std::filesystem::weakly_canonical(input) == std::filesystem::weakly_canonical(out.path()))
      throw Error("merge: input " + input + " is the output database");
    std::vector<StoredRun> runs;
    if (IsSqliteFile(input)) {
      ResultsDbOptions o;
      o.read_only = true;
      runs = ResultsDb(input, o).ReadRuns();
    } else {
      std::ifstream in(input);
      if (!in) throw Error("merge: cannot open " + input);
      std::string line;
      for (std::size_t number = 1; std::getline(in, line); ++number) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        try {
          runs.push_back(StoredRunFromJsonLine(line));
        } catch (const std::exception& e) {
          throw Error("merge: " + input + ":" + std::to_string(number) + ": " + e.what());
        }
      }
    }
    // Classify the whole input first, so a conflict merges nothing of it.
    enum class Kind { kNew, kIdentical, kConflict };
    std::vector<Kind> kinds;
    std::map<std::string, const StoredRun*> in_input;  // cell_key -> its last run here
    const std::set<std::string> stored = out.CellKeys();
    for (const StoredRun& run : runs) {
      const auto earlier = in_input.find(run.cell_key);
      Kind kind = Kind::kNew;
      if (earlier != in_input.end()) {
        kind = SameResult(*earlier->second, run) ? Kind::kIdentical : Kind::kConflict;
      } else if (stored.count(run.cell_key) != 0) {
        kind = SameResult(out.ReadCell(run.cell_key), run) ? Kind::kIdentical : Kind::kConflict;
      }
      if (kind == Kind::kConflict && !force) {
        const auto it = source_of.find(run.cell_key);
        const std::string where = earlier != in_input.end() ? input
                                  : it != source_of.end()   ? it->second
                                                            : out.path();
        throw Error("merge: " + Describe(run) + " in " + input +
                    " conflicts with the result already in " + where +
                    " (a re-run of the same cell); pass --force to keep the later one");
      }
      kinds.push_back(kind);
      in_input[run.cell_key] = &run;
    }
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const StoredRun& run = runs[i];
      switch (kinds[i]) {
        case Kind::kIdentical:
          ++stats.identical;
          continue;
        case Kind::kConflict:
          out.Insert(run, true);
          ++stats.replaced;
          break;
        case Kind::kNew:
          out.Insert(run, false);
          ++stats.inserted;
          break;
      }
      source_of[run.cell_key] = input;
    }
  }
  return stats;
}

}  // namespace dfsr::reports
