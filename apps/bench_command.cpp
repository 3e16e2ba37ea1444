// `dfsr bench` (run a benchmark matrix into a results database) and `dfsr merge`.
//
// A local run starts one child process per cell (`dfsr bench MATRIX --cell I`, this binary
// again), at most --jobs at a time; every child writes its cell to the same database in one
// transaction (WAL journal, busy timeout), so a killed child leaves nothing half-written and a
// re-run resumes by skipping the stored cells. A process per cell also keeps timings
// independent of the cells before it (allocator state, caches).
#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "dfsr/bench/matrix.hpp"
#include "dfsr/bench/matrix_stats.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/results_db.hpp"
#include "validators.hpp"

namespace dfsr::apps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BenchArgs {
  std::string matrix;
  bool list = false;
  long cell = -1;          ///< --cell I: run one cell in this process.
  std::string expect_key;  ///< --expect-key: the parent's key of that cell (matrix unchanged).
  std::pair<long, long> shard{0, -1};  ///< --shard K/N; N = -1: not given.
  long jobs = 1;                       ///< Child processes at a time.
  std::string db;                      ///< Default reports/out/<matrix name>/results.db.
  bool force = false;
  bool pin = false;
  bool quiet = false;
  std::string emit_slurm;
  long shards = 0;

  bool sharded() const { return shard.second >= 0; }
  long shard_k() const { return shard.first; }
  long shard_n() const { return shard.second; }
};

std::string DefaultDb(const bench::Matrix& m) {
  return (fs::path("reports") / "out" / m.name / "results.db").string();
}

std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  std::ostringstream o;
  if (t >= 3600) o << t / 3600 << ":" << (t / 60 % 60 < 10 ? "0" : "");
  o << t / 60 % 60 << ":" << (t % 60 < 10 ? "0" : "") << t % 60;
  return o.str();
}

std::string Describe(const bench::MatrixCell& c) {
  std::ostringstream s;
  s << c.scenario << " " << c.config << " seed " << c.seed;
  return s.str();
}

/// The CPUs this process may run on, in order.
std::vector<int> AllowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

/// Pins this process to `count` of the allowed CPUs starting at position `first` (wrapping).
void PinTo(const std::vector<int>& cpus, std::size_t first, int count) {
  if (cpus.empty()) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int k = 0; k < std::max(1, count); ++k) CPU_SET(cpus[(first + k) % cpus.size()], &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0)
    std::cerr << "[dfsr] warning: --pin: sched_setaffinity failed: " << std::strerror(errno)
              << "\n";
}

int ListCells(const bench::Matrix& m, const std::string& db_path) {
  std::set<std::string> stored;
  if (fs::exists(db_path)) {
    reports::ResultsDbOptions o;
    o.read_only = true;
    stored = reports::ResultsDb(db_path, o).CellKeys();
  }
  std::size_t n_stored = 0;
  for (const bench::MatrixCell& c : m.cells) {
    const bool done = stored.count(c.key) != 0;
    n_stored += done ? 1 : 0;
    std::cout << c.index << "\t" << c.key << "\t" << (done ? "stored" : "todo") << "\t"
              << c.scenario << "\t" << c.config << "\t" << c.seed << "\t" << c.json << "\n";
  }
  std::cout << m.cells.size() << " cells in matrix " << m.name << ", " << n_stored << " stored in "
            << db_path << "\n";
  return 0;
}

/// `--cell I`: one cell in this process. Exit 0 (stored or skipped), 3 (checks failed).
int RunCell(const BenchArgs& a, const bench::Matrix& m, const std::string& db_path) {
  if (static_cast<std::size_t>(a.cell) >= m.cells.size())
    throw Error("--cell " + std::to_string(a.cell) + ": matrix " + m.name + " has " +
                std::to_string(m.cells.size()) + " cells (0.." +
                std::to_string(m.cells.size() - 1) + ")");
  const bench::MatrixCell& c = m.cells[static_cast<std::size_t>(a.cell)];
  if (!a.expect_key.empty() && a.expect_key != c.key)
    throw Error("--cell " + std::to_string(a.cell) + ": the matrix file changed (cell key " +
                c.key + ", expected " + a.expect_key + ")");
  reports::ResultsDb db(db_path);
  if (!a.force && db.HasCell(c.key)) {
    if (!a.quiet) std::cerr << "[dfsr] cell " << c.index << " is stored; skipped\n";
    return 0;
  }
  if (a.pin) {
    const std::vector<int> cpus = AllowedCpus();
    const int here = sched_getcpu();
    std::size_t first = 0;
    for (std::size_t i = 0; i < cpus.size(); ++i)
      if (cpus[i] == here) first = i;
    PinTo(cpus, first, c.threads);
  }
  bench::RunConfig cfg = c.ToRunConfig();
  if (!a.quiet) {
    cfg.progress = [&c](const std::string& s) {
      std::cerr << "[dfsr] cell " << c.index << ": " << s << std::endl;
    };
    std::cerr << "[dfsr] cell " << c.index << " (" << Describe(c) << "): " << c.json << std::endl;
  }
  const datasets::Scenario sc = c.MakeScenario();
  reports::StoredRun run;
  run.experiment = m.name;
  run.matrix = m.json;
  run.cell_key = c.key;
  run.cell_index = static_cast<long long>(c.index);
  run.cell = c.json;
  run.record = bench::RunScenario(sc, cfg);
  // Run settings beside the scenario's parameters, so every swept value is a parameter.
  std::ostringstream coverage;
  coverage << c.coverage;
  run.record.parameters["coverage"] = coverage.str();
  run.record.parameters["check_every"] = std::to_string(c.check_every);
  run.record.parameters["threads"] = std::to_string(run.record.context.threads);
  if (!a.force && db.HasCell(c.key))
    throw Error("cell " + std::to_string(c.index) +
                " was stored by another process while this one ran; result discarded");
  db.Insert(run, a.force);
  // As in `dfsr paper`: an inexact query's checked known misses are a finding the tables
  // show, not a failure; every other check must hold (reports::Checks::passed).
  const bool ok = run.record.checks.passed();
  if (!a.quiet)
    std::cerr << "[dfsr] cell " << c.index << " stored in " << db_path << " (" << run.record.wall_s
              << " s, checks " << (ok ? "ok" : "FAILED") << ")\n";
  return ok ? 0 : 3;
}

/// Cells done / total and an ETA: one rewritten line on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(std::string name, std::size_t total, bool quiet)
      : name_(std::move(name)),
        total_(total),
        quiet_(quiet),
        tty_(isatty(STDERR_FILENO) == 1),
        start_(Clock::now()) {}

  void Done(const bench::MatrixCell& c, double seconds, bool ok, std::size_t running) {
    ++done_;
    failed_ += ok ? 0 : 1;
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_);
    std::ostringstream s;
    s << "[dfsr] " << name_ << ": " << done_ << "/" << total_ << " cells";
    if (failed_ > 0) s << " (" << failed_ << " failed)";
    s << ", " << running << " running, " << Duration(elapsed) << " elapsed, ETA " << Duration(eta);
    if (tty_) {
      std::cerr << "\r" << s.str() << "\x1b[K" << std::flush;
      if (done_ == total_) std::cerr << "\n";
    } else {
      std::cerr << s.str() << "; cell " << c.index << " (" << Describe(c) << ") "
                << (ok ? "done" : "FAILED") << " in " << Duration(seconds) << "\n";
    }
  }

  /// A message on its own line (the terminal's progress line is redrawn by the next Done).
  void Say(const std::string& s) const {
    if (tty_ && done_ > 0 && done_ < total_) std::cerr << "\r\x1b[K";
    std::cerr << s << "\n";
  }

 private:
  std::string name_;
  std::size_t total_;
  bool quiet_, tty_;
  Clock::time_point start_;
  std::size_t done_ = 0, failed_ = 0;
};

std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

/// Runs `cells` of the matrix, each in a child `dfsr bench MATRIX --cell I`, at most `jobs`
/// at once. Child output goes to <db folder>/logs/cell-<I>.log. Returns the worst exit code.
int RunCells(const BenchArgs& a, const bench::Matrix& m, const std::string& db_path,
             const std::vector<std::size_t>& cells) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const fs::path logs = fs::path(db_path).parent_path() / "logs";
  fs::create_directories(logs);
  const std::vector<int> cpus = AllowedCpus();
  // CPUs per pinned child: its polyhedronization threads (0 = all cores: a fair share).
  int max_threads = 1;
  for (std::size_t i : cells) {
    const int t = m.cells[i].threads > 0
                      ? m.cells[i].threads
                      : static_cast<int>(std::max<std::size_t>(1, cpus.size() / a.jobs));
    max_threads = std::max(max_threads, t);
  }

  Progress progress(m.name, cells.size(), a.quiet);
  struct Child {
    std::size_t cell, slot;
    Clock::time_point start;
  };
  std::map<pid_t, Child> running;
  std::vector<bool> slot_busy(static_cast<std::size_t>(a.jobs), false);
  int worst = 0;
  std::size_t next = 0;
  std::cout.flush();
  std::cerr.flush();
  while (next < cells.size() || !running.empty()) {
    while (next < cells.size() && running.size() < static_cast<std::size_t>(a.jobs)) {
      const bench::MatrixCell& c = m.cells[cells[next]];
      std::size_t slot = 0;
      while (slot_busy[slot]) ++slot;
      std::vector<std::string> argv = {
          self,   "bench", a.matrix,       "--cell", std::to_string(c.index),
          "--db", db_path, "--expect-key", c.key};
      if (a.force) argv.emplace_back("--force");
      const std::string log = (logs / ("cell-" + std::to_string(c.index) + ".log")).string();
      const pid_t pid = fork();
      if (pid < 0) throw Error(std::string("bench: fork failed: ") + std::strerror(errno));
      if (pid == 0) {
        // Child: only async-signal-safe work would be strictly required here; this process
        // is single-threaded, so the few library calls below are safe.
        if (a.pin) PinTo(cpus, slot * static_cast<std::size_t>(max_threads), max_threads);
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
          ::dup2(fd, STDOUT_FILENO);
          ::dup2(fd, STDERR_FILENO);
          ::close(fd);
        }
        std::vector<char*> cargv;
        for (std::string& s : argv) cargv.push_back(s.data());
        cargv.push_back(nullptr);
        ::execv(self.c_str(), cargv.data());
        ::_exit(127);
      }
      slot_busy[slot] = true;
      running[pid] = {c.index, slot, Clock::now()};
      ++next;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("bench: waitpid failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Child child = it->second;
    running.erase(it);
    slot_busy[child.slot] = false;
    const bench::MatrixCell& c = m.cells[child.cell];
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const double seconds = std::chrono::duration<double>(Clock::now() - child.start).count();
    progress.Done(c, seconds, code == 0, running.size());
    if (code != 0) {
      const std::string log = (logs / ("cell-" + std::to_string(c.index) + ".log")).string();
      progress.Say("[dfsr] cell " + std::to_string(c.index) + " (" + Describe(c) + ") " +
                   (code == 3 ? "stored, but its ORACLE CHECKS FAILED" : "failed") + " (exit " +
                   std::to_string(code) + "): " + LastLine(log) + " [log: " + log + "]");
      // Checks failing (3) are a result; an error (2) or a crash is worse.
      worst = std::max(worst, code == 3 ? 3 : 4);
    }
  }
  return worst == 4 ? 2 : worst;
}

/// Frequency governors and a direct measurement of timing noise, before timing anything.
void WarnIfNoisy(bool quiet) {
  for (const std::string& w : bench::MachineNoiseWarnings())
    std::cerr << "[dfsr] warning: " << w << "\n";
  const bench::SeedSummary noise = bench::MeasureTimingNoise();
  std::ostringstream s;
  s << std::setprecision(2) << "timing noise: CV " << 100 * noise.cv << " % over " << noise.n
    << " runs of the same " << std::setprecision(3) << 1e3 * noise.median << " ms of work";
  if (noise.cv > bench::kNoisyMachineCv)
    std::cerr << "[dfsr] warning: " << s.str() << " (> " << 100 * bench::kNoisyMachineCv
              << " %): other load or frequency scaling; timings will be noisy\n";
  else if (!quiet)
    std::cerr << "[dfsr] " << s.str() << "\n";
}

/// The local run (all cells or one shard): skip stored cells, run the rest, print statistics.
int RunMatrix(const BenchArgs& a, const bench::Matrix& m, const std::string& db_path) {
  std::vector<std::size_t> selection;
  if (a.sharded()) {
    selection = bench::ShardCells(m.cells.size(), static_cast<std::size_t>(a.shard_k()),
                                  static_cast<std::size_t>(a.shard_n()));
  } else {
    for (std::size_t i = 0; i < m.cells.size(); ++i) selection.push_back(i);
  }
  std::set<std::string> stored;
  {
    reports::ResultsDb db(db_path);  // Creates the database before the children race to.
    stored = db.CellKeys();
  }
  std::vector<std::size_t> todo;
  for (std::size_t i : selection)
    if (a.force || stored.count(m.cells[i].key) == 0) todo.push_back(i);
  if (!todo.empty()) WarnIfNoisy(a.quiet);
  if (!a.quiet) {
    std::cerr << "[dfsr] " << m.name << ": " << selection.size() << " cells"
              << (a.sharded() ? " in shard " + std::to_string(a.shard_k()) + "/" +
                                    std::to_string(a.shard_n())
                              : std::string())
              << ", " << (selection.size() - todo.size()) << " stored, running " << todo.size()
              << " on " << a.jobs << " process(es); database " << db_path << std::endl;
  }
  const int code = todo.empty() ? 0 : RunCells(a, m, db_path, todo);

  reports::ResultsDbOptions o;
  o.read_only = true;
  const std::vector<reports::StoredRun> runs = reports::ResultsDb(db_path, o).ReadRuns();
  bench::Matrix shown = m;
  if (a.sharded()) {
    shown.cells.clear();
    for (std::size_t i : selection) shown.cells.push_back(m.cells[i]);
  }
  std::cout << bench::StatisticsText(bench::MatrixStatistics(shown, runs));
  std::size_t have = 0;
  const std::set<std::string> now = [&] {
    std::set<std::string> k;
    for (const auto& r : runs) k.insert(r.cell_key);
    return k;
  }();
  for (std::size_t i : selection) have += now.count(m.cells[i].key);
  std::cout << have << "/" << selection.size() << " cells stored in " << db_path << "\n";
  return code;
}

/// The bench command once its options are parsed.
int Bench(const BenchArgs& a) {
  if (a.sharded() && a.shard_k() >= a.shard_n())
    throw CLI::ValidationError("--shard", "K must be in [0, N) (shards count from 0), got '" +
                                              std::to_string(a.shard_k()) + "/" +
                                              std::to_string(a.shard_n()) + "'");
  const bench::Matrix m = bench::LoadMatrix(a.matrix);  // Fails early on a bad matrix.
  const std::string db = a.db.empty() ? DefaultDb(m) : a.db;
  if (!a.emit_slurm.empty())
    return EmitSlurm(a.matrix, a.emit_slurm, db, static_cast<int>(a.shards));
  if (a.list) return ListCells(m, db);
  if (a.cell >= 0) return RunCell(a, m, db);
  return RunMatrix(a, m, db);
}

}  // namespace

Command AddBenchCommand(CLI::App& dfsr) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = dfsr.add_subcommand(
      "bench", "the cells of a benchmark matrix into a results database (bench/configs/README.md)");
  cmd->footer(
      "A local run starts a process per cell (at most --jobs at once) and skips the stored "
      "cells.\nExit status: 0 all stored and checks passed; 3 some cell's oracle checks failed "
      "(it is stored); 2 an error.");
  cmd->add_option("MATRIX", a->matrix, "the matrix file (JSON)")->required();
  CLI::Option* list =
      cmd->add_flag("--list", a->list, "print the cells and whether they are stored");
  CLI::Option* cell = cmd->add_option("--cell", a->cell, "run cell I in this process")
                          ->type_name("I")
                          ->check(IntegerIn(0, 1LL << 40));
  cmd->add_option("--expect-key", a->expect_key,
                  "with --cell: refuse to run unless the cell's key is KEY (the matrix file is "
                  "unchanged since --list)")
      ->type_name("KEY")
      ->needs(cell);
  CLI::Option* shard =
      cmd->add_option("--shard", a->shard, "run the cells i with i % N == K (K counts from 0)")
          ->type_name("K/N")
          ->delimiter('/')
          ->check(IntegerIn(0, 1LL << 30));
  CLI::Option* emit = cmd->add_option("--emit-slurm", a->emit_slurm,
                                      "write Slurm scripts into DIR that run the matrix as a job "
                                      "array and merge its shards (nothing runs)")
                          ->type_name("DIR");
  cmd->add_option("--shards", a->shards,
                  "with --emit-slurm: array tasks, each one shard; default: one task per cell")
      ->type_name("N")
      ->check(IntegerIn(1, 1LL << 20))
      ->needs(emit);
  list->excludes(cell)->excludes(shard)->excludes(emit);
  cell->excludes(shard)->excludes(emit);
  shard->excludes(emit);
  cmd->add_option("--jobs", a->jobs, "child processes at a time")
      ->type_name("J")
      ->check(IntegerIn(1, 4096))
      ->capture_default_str();
  cmd->add_option("--db", a->db,
                  "the results database; default: reports/out/<matrix name>/results.db")
      ->type_name("PATH");
  cmd->add_flag("--force", a->force, "rerun (and replace) the selected cells even if stored");
  cmd->add_flag("--pin", a->pin, "pin each child process to its own CPU(s)");
  cmd->add_flag("--quiet", a->quiet, "errors and the final table only");
  return {cmd, [a] { return Bench(*a); }};
}

Command AddMergeCommand(CLI::App& dfsr) {
  struct MergeArgs {
    std::string out;
    std::vector<std::string> inputs;
    bool force = false;
  };
  auto a = std::make_shared<MergeArgs>();
  CLI::App* cmd =
      dfsr.add_subcommand("merge", "merges shard databases and results.jsonl files into one");
  cmd->footer(
      "The same cell with the same result is skipped and counted; with another result it is an "
      "error naming the cell and both inputs, unless --force.");
  cmd->add_option("OUT.db", a->out, "the database merged into (created if missing)")->required();
  cmd->add_option("IN", a->inputs, "input databases (.db) and results.jsonl files")->required();
  cmd->add_flag("--force", a->force, "a cell with another result: the later input wins");
  return {cmd, [a] {
            for (const std::string& in : a->inputs)
              if (!fs::exists(in)) throw Error("merge: input " + in + " does not exist");
            reports::ResultsDb out(a->out);
            const reports::MergeStats s = reports::MergeInto(out, a->inputs, a->force);
            std::cout << "merged " << a->inputs.size() << " input(s) into " << a->out << ": "
                      << s.inserted << " new cell(s), " << s.identical
                      << " identical duplicate(s) skipped, " << s.replaced << " replaced\n";
            return 0;
          }};
}

}  // namespace dfsr::apps
