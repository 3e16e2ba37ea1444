// `dfsr bench` killed by SIGKILL at ten random points (seeded) and resumed each time ends with
// the same results database as an uninterrupted run, compared on everything but timings and
// context (scripts/compare-results.py's facts): nothing lost, nothing duplicated, nothing
// half-written. The kill takes the whole process group (the matrix runner and the cell it is
// running), as a crash or an out-of-memory kill would.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "dfsr/geometry/rng.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/results_json.hpp"
#include "support/text.hpp"

namespace dfsr {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kSmoke =
    (fs::path(DFSR_TEST_FIXTURES) / ".." / ".." / "bench" / "configs" / "smoke.json").string();

/// Starts `dfsr bench kSmoke --db DB --quiet` in its own process group; output to `log`.
pid_t StartBench(const fs::path& db, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const std::string cmd = std::string("exec ") + DFSR_BINARY + " bench " + kSmoke + " --db " +
                            db.string() + " --quiet >>" + log.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // Both sides, so the group exists before either goes on.
  return pid;
}

/// Waits for `pid`; its exit code, or 128 + signal.
int Wait(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Whether `pid` has exited (reaped here if so; *code gets its code).
bool Exited(pid_t pid, int* code) {
  int status = 0;
  if (::waitpid(pid, &status, WNOHANG) != pid) return false;
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

/// scripts/compare-results.py's facts of a run: everything that is not a timing or context.
nlohmann::json Facts(const reports::StoredRun& run) {
  const nlohmann::json r = nlohmann::json::parse(reports::ToJsonLine(run.record));
  nlohmann::json events = nlohmann::json::object();
  for (const auto& [k, v] : r.at("events").items()) events[k] = v.at("count");
  nlohmann::json roadmap = nlohmann::json::object();
  for (const char* k : {"polytopes", "edges", "coverage", "samples", "rejected"})
    roadmap[k] = r.at("roadmap").at(k);
  return {{"scenario", r.at("scenario")},
          {"config", r.at("config")},
          {"seed", r.at("seed")},
          {"variants", r.at("variants")},
          {"map", r.at("map")},
          {"roadmap", roadmap},
          {"events", events},
          {"checks", r.at("checks")},
          {"counters", r.value("counters", nlohmann::json::object())},
          {"parameters", r.value("parameters", nlohmann::json::object())},
          {"cell", nlohmann::json::parse(run.cell)},
          {"cell_index", run.cell_index}};
}

std::map<std::string, nlohmann::json> FactsOf(const fs::path& db) {
  std::map<std::string, nlohmann::json> out;
  reports::ResultsDbOptions o;
  o.read_only = true;
  for (const auto& r : reports::ResultsDb(db.string(), o).ReadRuns()) {
    EXPECT_EQ(out.count(r.cell_key), 0U) << "cell stored twice: " << r.cell_key;
    out[r.cell_key] = Facts(r);
  }
  return out;
}

TEST(BenchKillResume, TenSigkillsThenResumeEqualsAnUninterruptedRun) {
  const fs::path dir =
      fs::temp_directory_path() / ("dfsr_kill_resume_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);

  // The uninterrupted run, timed: the kill points are drawn within its duration.
  const auto t0 = Clock::now();
  ASSERT_EQ(Wait(StartBench(dir / "reference.db", dir / "reference.log")), 0)
      << testing::ReadFile(dir / "reference.log");
  const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto reference = FactsOf(dir / "reference.db");
  ASSERT_EQ(reference.size(), 27U);

  // Ten kills at seeded random points; each run resumes what the previous one left.
  const fs::path db = dir / "killed.db";
  Rng rng(20261215);
  int killed_mid_run = 0;
  for (int k = 0; k < 10; ++k) {
    const pid_t pid = StartBench(db, dir / "killed.log");
    // A tenth of the whole run on average, so the ten kills land all through the matrix.
    const double after_s = rng.Uniform(0.02, 0.2) * total_s;
    std::this_thread::sleep_for(std::chrono::duration<double>(after_s));
    int code = 0;
    if (Exited(pid, &code)) {
      EXPECT_EQ(code, 0) << testing::ReadFile(dir / "killed.log");
      continue;  // It finished before the kill point.
    }
    ASSERT_EQ(::kill(-pid, SIGKILL), 0);
    EXPECT_EQ(Wait(pid), 128 + SIGKILL);
    ++killed_mid_run;
  }
  EXPECT_GE(killed_mid_run, 8) << "the kill points must land while the matrix runs";
  // The resumption that finishes.
  ASSERT_EQ(Wait(StartBench(db, dir / "killed.log")), 0) << testing::ReadFile(dir / "killed.log");

  const auto resumed = FactsOf(db);
  ASSERT_EQ(resumed.size(), reference.size());
  for (const auto& [key, facts] : reference) {
    ASSERT_EQ(resumed.count(key), 1U) << "cell lost: " << key;
    EXPECT_EQ(resumed.at(key), facts) << "cell " << key << " differs";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dfsr
