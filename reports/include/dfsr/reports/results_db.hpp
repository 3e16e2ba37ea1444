// The results database (reports/schema.sql): one SQLite file holding any number of
// experiments and their runs. Every cell is written in one transaction, so a killed writer
// leaves a whole cell or nothing; many processes may write one database at once (WAL journal,
// busy timeout, BEGIN IMMEDIATE).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "dfsr/reports/navigation_record.hpp"
#include "dfsr/reports/run_record.hpp"

struct sqlite3;

namespace dfsr::reports {

/// The schema_version written to and required in `meta` (reports/schema.sql).
inline constexpr const char* kSchemaVersion = "2";

/// One cell of a matrix as stored: the experiment it belongs to, its identity and its record.
struct StoredRun {
  std::string experiment = "run";  ///< experiments.name: the matrix name, "paper", "run"...
  std::string matrix = "{}";       ///< experiments.matrix: the matrix as canonical JSON.
  std::string cell_key;            ///< Hash of `cell`: the idempotence key (unique).
  long long cell_index = -1;       ///< Index in its matrix; -1 for single runs.
  std::string cell = "{}";         ///< The cell as canonical JSON.
  RunRecord record;
};

/// For records that did not come from a matrix (`dfsr run`, `dfsr paper`, old results.jsonl):
/// a cell built from the record's identity (scenario, config, seed, variants, parameters), so
/// the same run read twice gets the same key.
StoredRun CellOfRecord(const RunRecord& record, const std::string& experiment = "run");

/// Stable 16-hex-digit key of a canonical JSON text (64-bit FNV-1a).
std::string CellKeyOf(const std::string& canonical_json);

/// True when two stored runs are the same result (same cell and the same record, timings and
/// context included): a harmless duplicate, unlike a re-run of the cell.
bool SameResult(const StoredRun& a, const StoredRun& b);

struct ResultsDbOptions {
  /// Open for reading only: never creates the file, inserts throw.
  bool read_only = false;
  /// How long a writer waits for another writer's transaction (ms); cells are short
  /// transactions, but a slow disk under many Slurm tasks can hold the lock for seconds.
  int busy_timeout_ms = 120000;
};

class ResultsDb {
 public:
  /// Opens `path`, creating the file and its parent directories (unless read_only) and the
  /// schema when the database is empty. Throws dfsr::Error naming the path for a file that is
  /// not an SQLite database, a database without dfsr's `meta` table, a schema_version other
  /// than kSchemaVersion (version 1 is migrated in one transaction when not read_only, and
  /// refused read-only saying so), or a path that cannot be created or written.
  explicit ResultsDb(const std::string& path, const ResultsDbOptions& options = {});
  ~ResultsDb();
  ResultsDb(const ResultsDb&) = delete;
  ResultsDb& operator=(const ResultsDb&) = delete;

  const std::string& path() const { return path_; }

  bool HasCell(const std::string& cell_key) const;
  /// Every stored cell key.
  std::set<std::string> CellKeys() const;
  /// The stored run of a cell; throws dfsr::Error if there is none.
  StoredRun ReadCell(const std::string& cell_key) const;
  /// Every stored run, in insertion order.
  std::vector<StoredRun> ReadRuns() const;
  /// The cell keys of the runs satisfying `where`, one read-only SQL expression over the
  /// view runs_with_variants: the runs table's columns plus one column per seam, named by its
  /// matrix key ("stabbing = 'brute' AND seed <= 3"); "" selects every run. Throws
  /// dfsr::Error for an invalid or writing expression.
  std::set<std::string> CellKeysWhere(const std::string& where) const;

  /// Inserts the run and all of its child rows (and its experiment row if new) in one
  /// transaction. An existing run of the same cell_key is replaced when `replace`, else it is
  /// an error naming the cell. Throws dfsr::Error (nothing is written) on any failure,
  /// including an experiment of the same name, matrix, commit and host recorded with another
  /// compiler, flags or CPU (a different build: use another database).
  void Insert(const StoredRun& run, bool replace = false);

  /// Inserts navigation trials (and their cells and experiment rows if new) in one
  /// transaction; a trial already stored for its cell and index is replaced (re-importing a
  /// navigation.jsonl is idempotent). Throws dfsr::Error (nothing is written) on any failure,
  /// as Insert does for another build's experiment.
  void InsertNavigation(const std::vector<NavigationTrialRecord>& trials);
  /// Every stored navigation trial, by cell insertion order then index (empty for a database
  /// written before navigation existed).
  std::vector<NavigationTrialRecord> ReadNavigation() const;

  /// Test hook: Insert with `before_commit` called after every row is written and before
  /// COMMIT (a test throws there, or kills the process, to see that nothing is left).
  void InsertForTest(const StoredRun& run, const std::function<void()>& before_commit);

 private:
  void InsertRows(const StoredRun& run, bool replace);
  long long ExperimentId(const std::string& name, const std::string& matrix, const RunContext& c);
  std::vector<StoredRun> ReadRunsWhere(const std::string& cell_key) const;
  std::string path_;
  bool read_only_ = false;
  sqlite3* db_ = nullptr;
};

/// What MergeInto did.
struct MergeStats {
  std::size_t inserted = 0;   ///< New cells.
  std::size_t identical = 0;  ///< Duplicates equal to the stored run: skipped.
  std::size_t replaced = 0;   ///< Conflicting duplicates replaced (force only).
};

/// Merges databases (*.db, *.sqlite) and results.jsonl files into `out`, in order.
/// Duplicates are found by cell_key: an identical duplicate is skipped and counted; a
/// conflicting one (the same cell with another result) is an error naming the cell and both
/// sources, unless `force`, when the later one wins. JSON lines carry their cell when written
/// by `dfsr bench` (keys experiment, matrix, cell_key, cell_index, cell); others get
/// CellOfRecord. An input is read and checked whole before any of it is written (a bad line
/// or a conflict merges nothing of it); then each cell is one transaction.
MergeStats MergeInto(ResultsDb& out, const std::vector<std::string>& inputs, bool force);

/// A JSON line of a stored run: ToJsonLine(record) plus its experiment and cell keys, so
/// results.jsonl files merge with their cell identity.
std::string ToJsonLine(const StoredRun& run);
/// Inverse of ToJsonLine(StoredRun); a line without cell keys gets CellOfRecord.
StoredRun StoredRunFromJsonLine(const std::string& line);

}  // namespace dfsr::reports
