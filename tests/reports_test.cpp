// Reports library: timing summaries, results.jsonl round trip, paper tables, run context.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/context.hpp"
#include "dfsr/reports/paper_table.hpp"
#include "dfsr/reports/results_json.hpp"
#include "dfsr/reports/run_record.hpp"
#include "support/expect_error.hpp"
#include "support/text.hpp"

namespace dfsr::reports {
namespace {

using testing::Contains;
using testing::ThrowsErrorWith;

/// Replaces the only occurrence of `from` (the test fails if it is not exactly one).
std::string ReplaceOnce(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(s.find(from, at + 1), std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

EventStats Stats(std::size_t count, double total_s, double mean, double median, double p95,
                 double max) {
  EventStats e;
  e.count = count;
  e.total_s = total_s;
  e.mean_ms = mean;
  e.median_ms = median;
  e.p95_ms = p95;
  e.max_ms = max;
  return e;
}

RunRecord SampleRecord() {
  RunRecord r;
  r.scenario = "cluster";
  r.config = "paper";
  r.seed = 18446744073709551615ULL;  // Full uint64 range must survive JSON.
  r.variants = {{"seed_generator", "firi(iterations=4)"},
                {"stabbing_index", "segment_tree(leaf=8)"}};
  r.map_description = "50 x 50 x 5 m at 0.2 m, \"clustered\" | perlin";
  r.dynamic_obstacles = 4;
  r.ticks = 3000;
  r.roadmap = {2600, 37000, 0.9512, 12.5, 4000, 321, 0.75};
  r.decomposition = Stats(850, 2.4, 2.8235, 2.5, 6.25, 11.0);
  r.restoration = Stats(810, 0.4, 0.4938, 0.45, 0.9, 1.5);
  r.graph_update = Stats(800, 20.0, 25.0, 24.0, 40.0, 80.125);
  r.checks = {1660, 0, 0, 0};
  r.context = {
      "0123456789ab-dirty",   "g++ 12.2.0", "-O3 -DNDEBUG (Release)", "Some CPU @ 3 GHz", 8,
      "2024-01-02T03:04:05Z", "node-7"};
  r.wall_s = 123.456;
  r.host_probe = {1, 7.25, 3.5};
  return r;
}

void ExpectEventEq(const EventStats& a, const EventStats& b) {
  EXPECT_EQ(a.count, b.count);
  EXPECT_DOUBLE_EQ(a.total_s, b.total_s);
  EXPECT_DOUBLE_EQ(a.mean_ms, b.mean_ms);
  EXPECT_DOUBLE_EQ(a.median_ms, b.median_ms);
  EXPECT_DOUBLE_EQ(a.p95_ms, b.p95_ms);
  EXPECT_DOUBLE_EQ(a.max_ms, b.max_ms);
}

void ExpectRecordEq(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.config, b.config);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.variants, b.variants);
  EXPECT_EQ(a.map_description, b.map_description);
  EXPECT_EQ(a.dynamic_obstacles, b.dynamic_obstacles);
  EXPECT_EQ(a.ticks, b.ticks);
  EXPECT_EQ(a.roadmap.polytopes, b.roadmap.polytopes);
  EXPECT_EQ(a.roadmap.edges, b.roadmap.edges);
  EXPECT_DOUBLE_EQ(a.roadmap.coverage, b.roadmap.coverage);
  EXPECT_DOUBLE_EQ(a.roadmap.build_s, b.roadmap.build_s);
  EXPECT_EQ(a.roadmap.samples, b.roadmap.samples);
  EXPECT_EQ(a.roadmap.rejected, b.roadmap.rejected);
  EXPECT_DOUBLE_EQ(a.roadmap.graph_build_s, b.roadmap.graph_build_s);
  ExpectEventEq(a.decomposition, b.decomposition);
  ExpectEventEq(a.restoration, b.restoration);
  ExpectEventEq(a.graph_update, b.graph_update);
  EXPECT_EQ(a.checks.checked_events, b.checks.checked_events);
  EXPECT_EQ(a.checks.safety_violations, b.checks.safety_violations);
  EXPECT_EQ(a.checks.known_misses, b.checks.known_misses);
  EXPECT_EQ(a.checks.graph_mismatches, b.checks.graph_mismatches);
  EXPECT_EQ(a.checks.restore_mismatches, b.checks.restore_mismatches);
  EXPECT_EQ(a.context.commit, b.context.commit);
  EXPECT_EQ(a.context.compiler, b.context.compiler);
  EXPECT_EQ(a.context.flags, b.context.flags);
  EXPECT_EQ(a.context.cpu, b.context.cpu);
  EXPECT_EQ(a.context.threads, b.context.threads);
  EXPECT_EQ(a.context.date, b.context.date);
  EXPECT_EQ(a.context.host, b.context.host);
  EXPECT_DOUBLE_EQ(a.wall_s, b.wall_s);
  EXPECT_EQ(a.host_probe.version, b.host_probe.version);
  EXPECT_DOUBLE_EQ(a.host_probe.before_ms, b.host_probe.before_ms);
  EXPECT_DOUBLE_EQ(a.host_probe.after_ms, b.host_probe.after_ms);
}

/// Success if reading `line` is a dfsr::Error naming `part`.
::testing::AssertionResult LineErrorWith(const std::string& line, std::string_view part) {
  return ThrowsErrorWith([&] { FromJsonLine(line); }, part);
}

// ---- EventStats --------------------------------------------------------------------------

TEST(EventStats, EmptyIsAllZero) {
  const EventStats s = EventStats::FromSeconds({});
  EXPECT_EQ(s.count, 0U);
  EXPECT_EQ(s.total_s, 0.0);
  EXPECT_EQ(s.mean_ms, 0.0);
  EXPECT_EQ(s.median_ms, 0.0);
  EXPECT_EQ(s.p95_ms, 0.0);
  EXPECT_EQ(s.max_ms, 0.0);
}

TEST(EventStats, EvenCountInterpolatesMedianAndP95) {
  // Unsorted on purpose. Sorted: 1, 2, 3, 4 ms; median = (2 + 3) / 2; p95 at rank
  // h = (n - 1) * 0.95 = 2.85 -> 3 + 0.85 * (4 - 3).
  const EventStats s = EventStats::FromSeconds({0.004, 0.001, 0.003, 0.002});
  EXPECT_EQ(s.count, 4U);
  EXPECT_NEAR(s.total_s, 0.010, 1e-15);
  EXPECT_NEAR(s.mean_ms, 2.5, 1e-12);
  EXPECT_NEAR(s.median_ms, 2.5, 1e-12);
  EXPECT_NEAR(s.p95_ms, 3.85, 1e-12);
  EXPECT_NEAR(s.max_ms, 4.0, 1e-12);
}

TEST(EventStats, OddCountAndHundredSamples) {
  const EventStats odd = EventStats::FromSeconds({5.0, 1.0, 3.0, 2.0, 4.0});
  EXPECT_NEAR(odd.median_ms, 3000.0, 1e-9);
  EXPECT_NEAR(odd.p95_ms, 4800.0, 1e-9);  // h = 3.8.
  EXPECT_NEAR(odd.max_ms, 5000.0, 1e-9);

  std::vector<double> ms(100);
  for (std::size_t i = 0; i < ms.size(); ++i) ms[i] = static_cast<double>(100 - i) * 1e-3;
  const EventStats s = EventStats::FromSeconds(ms);
  EXPECT_NEAR(s.median_ms, 50.5, 1e-9);
  EXPECT_NEAR(s.p95_ms, 95.05, 1e-9);  // h = 94.05 between 95 and 96 ms.
  EXPECT_NEAR(s.max_ms, 100.0, 1e-9);
  EXPECT_NEAR(s.mean_ms, 50.5, 1e-9);
}

TEST(EventStats, SingleSample) {
  const EventStats s = EventStats::FromSeconds({0.0025});
  EXPECT_EQ(s.count, 1U);
  EXPECT_DOUBLE_EQ(s.mean_ms, 2.5);
  EXPECT_DOUBLE_EQ(s.median_ms, 2.5);
  EXPECT_DOUBLE_EQ(s.p95_ms, 2.5);
  EXPECT_DOUBLE_EQ(s.max_ms, 2.5);
}

TEST(EventStats, RejectsInvalidDurations) {
  EXPECT_THROW(EventStats::FromSeconds({0.001, -0.001}), Error);
  EXPECT_THROW(EventStats::FromSeconds({std::nan("")}), Error);
}

// ---- results.jsonl -----------------------------------------------------------------------

TEST(ResultsJson, OneLineWithTheDocumentedKeys) {
  const std::string line = ToJsonLine(SampleRecord());
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(line.front(), '{');
  EXPECT_EQ(line.back(), '}');
  // Every documented key, nested ones included.
  std::istringstream keys(
      "scenario config seed variants map description dynamic_obstacles ticks roadmap "
      "polytopes edges coverage build_s samples rejected graph_build_s events "
      "decomposition restoration graph_update count total_s mean_ms median_ms p95_ms "
      "max_ms checks checked_events safety_violations graph_mismatches restore_mismatches "
      "context commit compiler flags cpu threads date host wall_s host_probe version before_ms "
      "after_ms");
  for (std::string key; keys >> key;) {
    EXPECT_TRUE(Contains(line, "\"" + key + "\":")) << key;
  }
}

TEST(ResultsJson, RoundTrip) {
  const RunRecord r = SampleRecord();
  ExpectRecordEq(FromJsonLine(ToJsonLine(r)), r);
  ExpectRecordEq(FromJsonLine(ToJsonLine(RunRecord{})), RunRecord{});
  // A run without the host probe (version 0, as records before it) writes no key for it.
  EXPECT_FALSE(Contains(ToJsonLine(RunRecord{}), "host_probe"));
}

TEST(ResultsJson, NonFiniteBecomesNullAndBack) {
  RunRecord r = SampleRecord();
  r.roadmap.coverage = std::nan("");
  const std::string line = ToJsonLine(r);
  EXPECT_TRUE(Contains(line, "\"coverage\":null"));
  EXPECT_TRUE(std::isnan(FromJsonLine(line).roadmap.coverage));
}

TEST(ResultsJson, MalformedInputThrowsNamingTheProblem) {
  const std::string good = ToJsonLine(SampleRecord());
  EXPECT_TRUE(LineErrorWith("", "results JSON"));
  EXPECT_TRUE(LineErrorWith(good.substr(0, good.size() / 2), "parse"));
  EXPECT_TRUE(LineErrorWith("[1, 2]", "object"));
  EXPECT_TRUE(LineErrorWith(ReplaceOnce(good, ",\"wall_s\":123.456", ""), "'wall_s'"));
  EXPECT_TRUE(
      LineErrorWith(ReplaceOnce(good, "\"edges\":37000", "\"edges\":\"many\""), "'roadmap.edges'"));
  EXPECT_TRUE(LineErrorWith(ReplaceOnce(good, "\"polytopes\":2600", "\"polytopes\":-1"),
                            "'roadmap.polytopes'"));
  EXPECT_TRUE(LineErrorWith(ReplaceOnce(good, "\"p95_ms\":40.0", "\"p95_ms\":\"x\""),
                            "'events.graph_update.p95_ms'"));
  EXPECT_TRUE(
      LineErrorWith(ReplaceOnce(good, "\"checks\":{", "\"checks\":[],\"x\":{"), "'checks'"));
  EXPECT_TRUE(
      LineErrorWith(ReplaceOnce(good, "\"firi(iterations=4)\"", "4"), "'variants.seed_generator'"));
  EXPECT_TRUE(
      LineErrorWith(ReplaceOnce(good, "\"version\":1", "\"version\":0"), "'host_probe.version'"));
  EXPECT_TRUE(LineErrorWith(ReplaceOnce(good, "\"before_ms\":7.25", "\"before_ms\":\"fast\""),
                            "'host_probe.before_ms'"));
  EXPECT_TRUE(LineErrorWith(ReplaceOnce(good, ",\"after_ms\":3.5", ""), "'host_probe.after_ms'"));
  // A number too large for a double (found by the results_json fuzzer: it escaped as
  // nlohmann's out_of_range and terminated the reader).
  EXPECT_TRUE(LineErrorWith(ReplaceOnce(good, "\"wall_s\":123.456", "\"wall_s\":0.1e3086587"),
                            "number overflow"));
}

TEST(ResultsJson, AppendCreatesDirectoriesAndReadsBack) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("dfsr_reports_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path file = dir / "a" / "b" / "results.jsonl";
  RunRecord first = SampleRecord();
  RunRecord second = SampleRecord();
  second.scenario = "sparse";
  AppendJsonLine(file.string(), first);
  AppendJsonLine(file.string(), second);
  const std::vector<RunRecord> back = ReadJsonLines(file.string());
  ASSERT_EQ(back.size(), 2U);
  ExpectRecordEq(back[0], first);
  ExpectRecordEq(back[1], second);

  { std::ofstream(file, std::ios::app) << "\n{\"scenario\": 1}\n"; }
  EXPECT_TRUE(ThrowsErrorWith([&] { ReadJsonLines(file.string()); }, file.string() + ":4:"));
  EXPECT_THROW(ReadJsonLines((dir / "missing.jsonl").string()), Error);
  fs::remove_all(dir);
}

// ---- paper tables ------------------------------------------------------------------------

TEST(PaperTable, FiguresFromTheDesign) {
  const PaperFigures cluster = PaperFiguresFor("cluster");
  EXPECT_EQ(cluster.polytopes, 2613U);
  EXPECT_EQ(cluster.edges, 37753U);
  EXPECT_EQ(cluster.decomposition.count, 853U);
  EXPECT_DOUBLE_EQ(cluster.graph_update.mean_ms, 25.017);
  const PaperFigures sparse = PaperFiguresFor("sparse");
  EXPECT_EQ(sparse.edges, 5468U);
  EXPECT_DOUBLE_EQ(sparse.restoration.mean_ms, 0.3632);
  const PaperFigures real = PaperFiguresFor("real");
  EXPECT_EQ(real.polytopes, 0U);
  EXPECT_DOUBLE_EQ(real.restoration.total_s, 0.151254);
  EXPECT_EQ(PaperFiguresFor("lab").decomposition.count, 0U);
}

TEST(PaperTable, MarkdownHasRowsPaperFiguresChecksAndContext) {
  RunRecord real = SampleRecord();
  real.scenario = "real";
  real.config = "default";
  real.checks.graph_mismatches = 2;
  const std::string md = PaperMarkdown({SampleRecord(), real});

  EXPECT_TRUE(Contains(md, "## cluster (paper)"));
  EXPECT_TRUE(Contains(md, "## real (default)"));
  EXPECT_TRUE(Contains(md,
                       "| Times | Total Time (s) | Average (ms) | Median (ms) | p95 (ms) | "
                       "Max (ms) | Paper avg (ms) | Ratio (ours/paper) |"));
  EXPECT_TRUE(Contains(md,
                       "| Decomposition | 850 | 2.4000 | 2.824 | 2.500 | 6.250 | 11.000 | "
                       "2.784 | 1.01 |"));
  EXPECT_TRUE(Contains(md, "| Restoration | 810 |"));
  EXPECT_TRUE(Contains(md, "| Graph Update | 800 |"));
  EXPECT_TRUE(Contains(md, "| 25.017 |"));
  EXPECT_TRUE(Contains(md, "| 0.1414 |"));  // The real-world restoration average.
  EXPECT_TRUE(Contains(md, "| 2600 | 37000 | 0.9512 | 12.50 | 2613 | 37753 |"));
  EXPECT_TRUE(Contains(md, "| — | — |"));  // No paper polytopes / edges for "real".
  EXPECT_TRUE(Contains(md,
                       "Checks: 1660 events checked, safety violations 0, graph mismatches "
                       "0, restore mismatches 0 — OK"));
  EXPECT_TRUE(Contains(md, "graph mismatches 2, restore mismatches 0 — FAILED"));
  // An inexact query: known misses and unexplained violations apart; only the first pass.
  Checks c{50, 3, 0, 0, 3};
  EXPECT_EQ(ChecksLine(c, false),
            "Checks: 50 events checked, safety violations 3 (3 known misses of the inexact "
            "query, 0 unexplained), graph mismatches 0, restore mismatches 0 — graph and "
            "restoration OK; every safety violation is a checked miss of the inexact query");
  c.known_misses = 2;
  EXPECT_TRUE(Contains(ChecksLine(c, false),
                       "(2 known misses of the inexact query, 1 "
                       "unexplained), graph mismatches 0, restore "
                       "mismatches 0 — FAILED"));
  EXPECT_FALSE(c.passed());
  EXPECT_TRUE(Contains(md, "- seed_generator: `firi(iterations=4)`"));
  EXPECT_TRUE(Contains(md,
                       "Map: 50 x 50 x 5 m at 0.2 m, \"clustered\" | perlin; 4 dynamic "
                       "obstacles; 3000 ticks; seed 18446744073709551615."));
  EXPECT_TRUE(Contains(md, "0123456789ab-dirty"));
  EXPECT_TRUE(Contains(md, "Some CPU @ 3 GHz"));
  EXPECT_TRUE(Contains(md, "8 threads"));
  EXPECT_TRUE(Contains(md, "2024-01-02T03:04:05Z"));
  EXPECT_TRUE(Contains(md, "host probe v1 7.25 / 3.50 ms before / after the events"));
  EXPECT_EQ((HostProbeTimes{2, 7.254, 13.0}).Describe(),
            "host probe v2 7.25 / 13.00 ms before / after the events");
  RunRecord unprobed = SampleRecord();
  unprobed.host_probe = {};
  EXPECT_FALSE(Contains(PaperMarkdown({unprobed}), "host probe"));
}

TEST(PaperTable, NoPaperFigureMeansDash) {
  RunRecord lab = SampleRecord();
  lab.scenario = "lab";
  lab.restoration = EventStats{};
  const std::string md = PaperMarkdown({lab});
  EXPECT_TRUE(Contains(md, "| Restoration | 0 | 0.0000 | 0.000 | 0.000 | 0.000 | 0.000 | — | — |"));
  EXPECT_EQ(PaperMarkdown({}), "No runs.\n");
}

TEST(PaperTable, TextIsAlignedAndHasTheSameContent) {
  const std::string text = PaperText({SampleRecord()});
  EXPECT_FALSE(Contains(text, "| Decomposition"));
  EXPECT_TRUE(Contains(text, "cluster (paper)\n==============="));
  for (const char* s : {"Decomposition", "Restoration", "Graph Update", "Ratio (ours/paper)",
                        "2.784", "37753", "— OK", "seed_generator: firi(iterations=4)"}) {
    EXPECT_TRUE(Contains(text, s)) << s;
  }
  // Event rows line up: the header and the three rows have the same display length.
  std::vector<std::size_t> widths;
  std::size_t pos = text.find("Event");
  for (int i = 0; i < 5; ++i) {
    const std::size_t end = text.find('\n', pos);
    const std::string row = text.substr(pos, end - pos);
    if (i != 1) widths.push_back(row.size());  // Row 1 is the dashed rule.
    pos = end + 1;
  }
  for (std::size_t w : widths) EXPECT_EQ(w, widths.front());
}

// ---- context -----------------------------------------------------------------------------

TEST(Context, FieldsAreFilled) {
  const RunContext c = CaptureContext(3);
  EXPECT_FALSE(c.commit.empty());
  EXPECT_FALSE(c.compiler.empty());
  EXPECT_FALSE(c.flags.empty());
  EXPECT_FALSE(c.cpu.empty());
  EXPECT_FALSE(c.host.empty());
  EXPECT_EQ(c.threads, 3);
  ASSERT_EQ(c.date.size(), 20U) << c.date;  // 2024-01-02T03:04:05Z
  EXPECT_EQ(c.date[10], 'T');
  EXPECT_EQ(c.date.back(), 'Z');
  EXPECT_GE(CaptureContext(0).threads, 1);
  EXPECT_THROW(CaptureContext(-1), Error);
}

}  // namespace
}  // namespace dfsr::reports
