// dfsr report: table renderers, the bootstrap ratio, pooling, and the report of a results
// database (selection, errors, the paper / variant / scaling tables and their files).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/paper_table.hpp"
#include "dfsr/reports/report.hpp"
#include "dfsr/reports/report_tables.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/table.hpp"
#include "support/expect_error.hpp"
#include "support/text.hpp"

namespace dfsr::reports {
namespace {

namespace fs = std::filesystem;

using testing::Contains;
using testing::ReadFile;
using testing::ThrowsErrorWith;

/// A fresh folder per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("dfsr_report_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// A run whose times are `factor` times a base that depends on the seed, so every variant's
/// ratio to the baseline is exactly `factor` for each seed.
RunRecord MakeRun(const std::string& scenario, const std::string& stabbing, std::uint64_t seed,
                  double factor, const std::string& scale = "1") {
  RunRecord r;
  r.scenario = scenario;
  r.seed = seed;
  r.variants = {{"seed", "rils"},
                {"redundancy", "vertex"},
                {"stabbing", stabbing},
                {"graph_update", "prior(skip_opposite=true)"}};
  r.map_description = scenario + " map";
  r.dynamic_obstacles = 2;
  r.ticks = 10;
  r.roadmap = {100 + seed, 400, 0.9, 1.5, 300, 20, 0.1};
  const double base = 1.0 + 0.1 * static_cast<double>(seed);
  auto stats = [&](double ms, std::size_t n) {
    std::vector<double> s;
    for (std::size_t i = 0; i < n; ++i) s.push_back(ms * factor * (1.0 + 0.01 * i) / 1e3);
    return EventStats::FromSeconds(s);
  };
  r.decomposition = stats(2.0 * base, 5);
  r.restoration = stats(0.5 * base, 4);
  r.graph_update = stats(10.0 * base, 5);
  r.tick = stats(20.0 * base, 10);
  for (const auto& [kind, e] : std::vector<std::pair<std::string, EventStats>>{
           {"decomposition", r.decomposition}, {"restoration", r.restoration}}) {
    // Samples that reproduce the summary (the order does not matter to it).
    std::vector<double> ms;
    for (std::size_t i = 0; i < e.count; ++i)
      ms.push_back((kind == "decomposition" ? 2.0 : 0.5) * base * factor * (1.0 + 0.01 * i));
    r.samples_ms[kind] = ms;
  }
  r.coverage_trace = {{10, 0.1, 0.5}, {100 + seed, 1.5, 0.9}};
  r.parameters = {{"scale", scale}, {"obstacles", "2"}, {"ticks", "10"}};
  r.checks = {10, 0, 0, 0};
  r.context = {"abc123", "g++ 12", "-O3", "Test CPU", 1, "2026-01-01T00:00:00Z", "testhost"};
  r.wall_s = 2.0;
  return r;
}

fs::path MakeDb(const fs::path& dir, const std::vector<RunRecord>& runs) {
  const fs::path db = dir / "results.db";
  ResultsDb out(db.string());
  for (const RunRecord& r : runs) out.Insert(CellOfRecord(r, "test"));
  return db;
}

std::vector<RunRecord> Matrix() {
  std::vector<RunRecord> runs;
  for (const char* scenario : {"sparse", "cluster"})
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      runs.push_back(MakeRun(scenario, "brute", seed, 1.0));
      runs.push_back(MakeRun(scenario, "rtree", seed, 0.5));
    }
  return runs;
}

// ---- renderers ---------------------------------------------------------------------------

TEST(ReportTable, RenderersEscapeEachFormat) {
  Table t;
  t.id = "t";
  t.caption = "50% of a_b";
  t.header = {"Name", "Value"};
  t.rows = {{"a|b", "—"}, {"x, \"y\"", "ρ & 1"}};
  EXPECT_EQ(RenderMarkdown(t),
            "| Name | Value |\n|---|---:|\n| a\\|b | — |\n| x, \"y\" | ρ & 1 |\n");
  EXPECT_EQ(RenderCsv(t), "Name,Value\na|b,\n\"x, \"\"y\"\"\",ρ & 1\n");
  const std::string tex = RenderLatex(t);
  EXPECT_TRUE(Contains(tex, "\\toprule")) << tex;
  EXPECT_TRUE(Contains(tex, "\\midrule")) << tex;
  EXPECT_TRUE(Contains(tex, "\\bottomrule")) << tex;
  EXPECT_TRUE(Contains(tex, "\\caption{50\\% of a\\_b}")) << tex;
  EXPECT_TRUE(Contains(tex, "\\begin{tabular}{lr}")) << tex;
  EXPECT_TRUE(Contains(tex, "a|b & --- \\\\")) << tex;
  EXPECT_TRUE(Contains(tex, "$\\rho$ \\& 1")) << tex;
  t.csv_header = {"name", "lo", "hi"};
  t.csv_rows = {{"a", "1", "2"}};
  EXPECT_EQ(RenderCsv(t), "name,lo,hi\na,1,2\n");
}

// ---- statistics --------------------------------------------------------------------------

TEST(ReportStats, BootstrapRatioIsDeterministicAndBracketsTheRatio) {
  const std::vector<double> v = {2.0, 2.4, 1.8, 2.2, 2.1};
  const std::vector<double> b = {1.0, 1.1, 1.0, 1.2, 0.9};
  const RatioInterval a = BootstrapRatio(v, b, 2000, 7);
  const RatioInterval c = BootstrapRatio(v, b, 2000, 7);
  EXPECT_DOUBLE_EQ(a.value, 10.5 / 5.2);
  EXPECT_EQ(a.pairs, 5U);
  EXPECT_EQ(a.lo, c.lo);
  EXPECT_EQ(a.hi, c.hi);
  EXPECT_LT(a.lo, a.value);
  EXPECT_GT(a.hi, a.value);
  // Exactly proportional pairs: every resample has the same ratio.
  const RatioInterval p = BootstrapRatio({2, 4, 6}, {1, 2, 3}, 500, 1);
  EXPECT_DOUBLE_EQ(p.lo, 2.0);
  EXPECT_DOUBLE_EQ(p.hi, 2.0);
  const RatioInterval one = BootstrapRatio({3}, {2}, 500, 1);
  EXPECT_DOUBLE_EQ(one.value, 1.5);
  EXPECT_TRUE(std::isnan(one.lo));
  EXPECT_TRUE(std::isnan(BootstrapRatio({}, {}, 500, 1).value));
  EXPECT_THROW(BootstrapRatio({1}, {}, 500, 1), Error);
}

// A known answer: with a unit baseline the ratio is the mean of v, and the percentile
// bootstrap's 95 % interval of a mean of n = 400 values is close to the normal one,
// mean ± 1.96 sd / sqrt(n) (sd the population's: the bootstrap resamples the sample itself).
TEST(ReportStats, BootstrapRatioGivesTheNormalIntervalOfAMean) {
  std::vector<double> v, b;
  for (int i = 0; i < 400; ++i) {
    v.push_back(i % 100);  // 0..99, four times: mean 49.5, population sd sqrt(9999/12).
    b.push_back(1.0);
  }
  const RatioInterval r = BootstrapRatio(v, b, 4000, 11);
  const double half = 1.96 * std::sqrt(9999.0 / 12.0) / std::sqrt(400.0);  // 2.83
  EXPECT_DOUBLE_EQ(r.value, 49.5);
  EXPECT_NEAR(r.lo, 49.5 - half, 0.25);
  EXPECT_NEAR(r.hi, 49.5 + half, 0.25);
  // Another RNG seed gives another, equally good, interval.
  const RatioInterval other = BootstrapRatio(v, b, 4000, 12);
  EXPECT_NE(other.lo, r.lo);
  EXPECT_NEAR(other.lo, 49.5 - half, 0.25);
}

TEST(ReportStats, PoolingSumsCountsAndKeepsOneRunUnchanged) {
  const RunRecord a = MakeRun("cluster", "brute", 1, 1.0);
  const RunRecord b = MakeRun("cluster", "brute", 2, 1.0);
  EXPECT_EQ(PaperMarkdown({PoolRuns({a})}), PaperMarkdown({a}));
  const RunRecord p = PoolRuns({a, b});
  EXPECT_EQ(p.decomposition.count, a.decomposition.count + b.decomposition.count);
  EXPECT_NEAR(p.decomposition.total_s, a.decomposition.total_s + b.decomposition.total_s, 1e-12);
  EXPECT_NEAR(p.decomposition.mean_ms, 1e3 * p.decomposition.total_s / 10.0, 1e-9);
  EXPECT_TRUE(std::isfinite(p.decomposition.median_ms));  // From the pooled samples.
  EXPECT_TRUE(std::isnan(p.graph_update.median_ms));      // No samples: no pooled median.
  EXPECT_DOUBLE_EQ(p.graph_update.max_ms, std::max(a.graph_update.max_ms, b.graph_update.max_ms));
  EXPECT_EQ(p.roadmap.polytopes, 102U);  // Mean of 101 and 102, rounded half away from zero.
  EXPECT_EQ(p.checks.checked_events, 20U);
}

// ---- the report of a database ------------------------------------------------------------

TEST(Report, SelectsWithWhereAndRejectsBadInput) {
  TempDir tmp;
  const fs::path db = MakeDb(tmp.path(), Matrix());
  EXPECT_EQ(SelectRuns(db.string(), "").size(), 12U);
  EXPECT_EQ(SelectRuns(db.string(), "scenario = 'cluster' AND seed <= 2").size(), 4U);
  // Seams are columns of runs_with_variants, by their matrix keys; a seam a run lacks is NULL.
  EXPECT_EQ(SelectRuns(db.string(), "stabbing = 'rtree'").size(), 6U);
  EXPECT_EQ(SelectRuns(db.string(), "seed_generator = 'rils' AND stabbing LIKE 'bru%'").size(), 6U);
  EXPECT_EQ(SelectRuns(db.string(), "query IS NULL").size(), 12U);
  for (const RunRecord& r : SelectRuns(db.string(), "stabbing = 'rtree'"))
    EXPECT_EQ(r.variants.at("stabbing"), "rtree");
  EXPECT_EQ(SelectRuns(db.string(),
                       "id IN (SELECT run_id FROM run_parameters WHERE key = "
                       "'scale' AND value = '1') -- all of them")
                .size(),
            12U);
  auto select = [](const fs::path& path, const std::string& where) {
    return [path, where] { SelectRuns(path.string(), where); };
  };
  EXPECT_TRUE(ThrowsErrorWith(select(db, "1; DROP TABLE runs"), "';' is not allowed"));
  EXPECT_TRUE(ThrowsErrorWith(select(db, "nosuchcolumn = 1"), "nosuchcolumn"));
  EXPECT_TRUE(ThrowsErrorWith(select(db, "scenario = 'nowhere'"), "no run"));
  EXPECT_TRUE(ThrowsErrorWith(select(tmp.path() / "missing.db", ""), "no such database"));
  const fs::path junk = tmp.path() / "junk.db";
  std::ofstream(junk) << "this is not a database, just text that is long enough to be read\n";
  EXPECT_TRUE(ThrowsErrorWith(select(junk, ""), ""));  // Any dfsr::Error.
  EXPECT_EQ(SelectRuns(db.string(), "").size(), 12U);  // Nothing was dropped.
}

TEST(Report, WritesPaperVariantAndScalingTablesInEveryFormat) {
  TempDir tmp;
  std::vector<RunRecord> runs = Matrix();
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
    runs.push_back(MakeRun("cluster", "brute", seed, 4.0, "2"));
  const fs::path db = MakeDb(tmp.path(), runs);
  ReportRequest req;
  req.db_path = db.string();
  req.out_dir = (tmp.path() / "out").string();
  req.plots = false;
  req.tables.default_baseline = {{"stabbing", "brute"}};
  const ReportResult r = WriteReport(req);
  EXPECT_EQ(r.runs, 14U);
  const std::string md = ReadFile(r.markdown);
  const std::string tex = ReadFile(r.latex);
  // Paper tables: the paper's scenarios first, pooled over the baseline's seeds.
  EXPECT_LT(md.find("cluster (default): events, 3 seeds (1, 2, 3)"),
            md.find("sparse (default): events"))
      << md;
  EXPECT_TRUE(Contains(md, "| Decomposition | 15 |")) << md;
  // Variant comparison: rtree at half brute's time, exactly, on every seed.
  EXPECT_TRUE(Contains(md, "## Variant comparison: stabbing index")) << md;
  EXPECT_TRUE(Contains(md, "| rtree | 3 |")) << md;
  EXPECT_TRUE(Contains(md, "0.50 [0.50, 0.50]")) << md;
  EXPECT_TRUE(Contains(md, "brute (baseline)")) << md;
  // Scaling by scale, only for the scenario in which it varies.
  EXPECT_TRUE(Contains(md, "## Scaling: scale")) << md;
  const std::string scaling = ReadFile(tmp.path() / "out" / "csv" / "scaling_scale.csv");
  EXPECT_TRUE(Contains(scaling, "Context,scale,Runs")) << scaling;
  EXPECT_FALSE(Contains(scaling, "sparse")) << scaling;
  const std::string variants = ReadFile(tmp.path() / "out" / "csv" / "variants_stabbing.csv");
  EXPECT_TRUE(Contains(variants, "decomposition_ratio,decomposition_ratio_lo")) << variants;
  EXPECT_TRUE(Contains(variants, ",rtree,0,3,")) << variants;
  // LaTeX: a standalone booktabs document with the same tables.
  EXPECT_TRUE(Contains(tex, "\\usepackage{booktabs}")) << tex;
  EXPECT_TRUE(Contains(tex, "\\label{tab:variants_stabbing}")) << tex;
  EXPECT_TRUE(Contains(tex, "\\end{document}")) << tex;
  EXPECT_TRUE(Contains(md, "plots disabled")) << md;
  EXPECT_GE(r.csv.size(), 6U);
  for (const std::string& csv : r.csv) EXPECT_TRUE(fs::exists(csv)) << csv;
}

// Every seam alike: the door seam, which had no column of its own before schema version 2,
// gets its variant comparison like the stabbing index.
TEST(Report, ComparesAnySeam) {
  TempDir tmp;
  std::vector<RunRecord> runs;
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
    for (const char* door : {"chebyshev", "centroid"}) {
      RunRecord r = MakeRun("cluster", "brute", seed, std::string(door) == "centroid" ? 2.0 : 1.0);
      r.variants["door"] = door;
      runs.push_back(r);
    }
  const fs::path db = MakeDb(tmp.path(), runs);
  ReportRequest req;
  req.db_path = db.string();
  req.out_dir = (tmp.path() / "out").string();
  req.plots = false;
  req.tables.baseline = {{"door", "chebyshev"}};
  const std::string md = ReadFile(WriteReport(req).markdown);
  EXPECT_TRUE(Contains(md, "## Variant comparison: door point")) << md;
  EXPECT_TRUE(Contains(md, "chebyshev (baseline)")) << md;
  EXPECT_TRUE(Contains(md, "2.00 [2.00, 2.00]")) << md;
  EXPECT_FALSE(Contains(md, "## Variant comparison: stabbing index")) << md;
}

TEST(Report, ExplicitBaselineAndAMissingOne) {
  TempDir tmp;
  const fs::path db = MakeDb(tmp.path(), Matrix());
  ReportRequest req;
  req.db_path = db.string();
  req.out_dir = (tmp.path() / "out").string();
  req.plots = false;
  req.tables.baseline = {{"stabbing", "rtree"}};
  std::string md = ReadFile(WriteReport(req).markdown);
  EXPECT_TRUE(Contains(md, "rtree (baseline)")) << md;
  EXPECT_TRUE(Contains(md, "2.00 [2.00, 2.00]")) << md;
  req.tables.baseline = {{"stabbing", "embree_bvh"}};
  md = ReadFile(WriteReport(req).markdown);
  EXPECT_TRUE(Contains(md, "baseline embree\\_bvh is not in the selection")) << md;
}

TEST(Report, OneRunPerScenarioGivesThePaperTablesOfPaperMarkdown) {
  TempDir tmp;
  const RunRecord run = MakeRun("cluster", "brute", 1, 1.0);
  const fs::path db = MakeDb(tmp.path(), {run});
  ReportRequest req;
  req.db_path = db.string();
  req.out_dir = (tmp.path() / "out").string();
  req.plots = false;
  const std::string md = ReadFile(WriteReport(req).markdown);
  EXPECT_TRUE(Contains(md, RenderMarkdown(PaperEventTable(run)))) << md;
  EXPECT_TRUE(Contains(md, RenderMarkdown(PaperMapTable(run)))) << md;
  EXPECT_FALSE(Contains(md, "Variant comparison")) << md;
}

// ---- configuration comparison ("what each idea buys") -------------------------------------

/// Three configurations on three seeds of two scenarios: `default` 4x and `paper` 2x faster
/// than `faithful` on every seed (paper's seed 3 is missing: two pairs).
std::vector<RunRecord> ConfigRuns() {
  std::vector<RunRecord> runs;
  for (const char* scenario : {"cluster_paper", "sparse"})
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
      for (const auto& [config, factor] : std::vector<std::pair<std::string, double>>{
               {"default", 0.25}, {"faithful", 1.0}, {"paper", 0.5}}) {
        if (config == "paper" && seed == 3) continue;
        RunRecord r = MakeRun(scenario, "brute", seed, factor);
        r.config = config;
        r.parameters["root_graph"] = config == "default" ? "1" : "0";  // A config's own key.
        if (config == "paper") r.checks.safety_violations = 2;
        runs.push_back(std::move(r));
      }
  return runs;
}

TEST(ReportConfigComparison, SpeedUpsOverTheReferenceWithIntervalsAndChecks) {
  ReportTableOptions o;
  o.reference_config = "faithful";
  o.config_order = {"faithful", "paper", "default"};
  o.published_rows = true;
  const ReportSection s = ConfigComparisonSection(ConfigRuns(), o);
  ASSERT_EQ(s.tables.size(), 1U);
  const Table& t = s.tables.front();
  EXPECT_EQ(t.id, "configs_vs_faithful");
  // Today's scenarios before the paper-scale ones; the reference first, then config_order;
  // the published row after each scenario that has one.
  ASSERT_EQ(t.rows.size(), 8U);
  EXPECT_EQ(t.rows[0][0], "sparse");
  EXPECT_EQ(t.rows[0][1], "faithful (reference)");
  EXPECT_EQ(t.rows[1][1], "paper");
  EXPECT_EQ(t.rows[2][1], "default");
  EXPECT_EQ(t.rows[3][1], "paper (published)");
  EXPECT_EQ(t.rows[4][0], "cluster_paper");
  const std::size_t tg = 5 + 4 + 2;  // Labels, seeds, counts, 4 times, then t_d, t_r, t_g.
  EXPECT_EQ(t.header[tg], "t_g speed-up [95 % CI]");
  EXPECT_EQ(t.rows[2][tg], "4.00 [4.00, 4.00]");
  EXPECT_EQ(t.rows[1][tg], "2.00 [2.00, 2.00]");
  EXPECT_EQ(t.rows[1][2], "2");  // Seeds.
  // Checks: the paper rows' safety violations summed over their two seeds.
  EXPECT_EQ(t.rows[1][t.header.size() - 3], "4");
  EXPECT_EQ(t.rows[2][t.header.size() - 3], "0");
  // The published rows: the paper's sparse and (for cluster_paper) cluster figures.
  EXPECT_EQ(t.rows[3][3], "651");
  EXPECT_EQ(t.rows[3][7], FormatMs(16.823));
  EXPECT_EQ(t.rows[7][3], "2613");
  EXPECT_EQ(t.rows[7][4], "37753");
  EXPECT_EQ(t.rows[7][7], FormatMs(25.017));
  EXPECT_EQ(t.rows[7][8], kNoValue);  // The paper gives no tick.
  // CSV: machine-readable speed-ups and pairs.
  const std::vector<std::string>& csv = t.csv_rows[2];
  const auto at = [&](const std::string& h) {
    return static_cast<std::size_t>(std::find(t.csv_header.begin(), t.csv_header.end(), h) -
                                    t.csv_header.begin());
  };
  EXPECT_EQ(csv[at("graph_update_speedup")], "4");
  EXPECT_EQ(csv[at("graph_update_pairs")], "3");
  EXPECT_EQ(t.csv_rows[1][at("tick_pairs")], "2");
  // No run of the reference: refused with its name.
  o.reference_config = "nosuch";
  EXPECT_TRUE(ThrowsErrorWith([&] { ConfigComparisonSection(ConfigRuns(), o); }, "'nosuch'"));
}

// Runs in another environment (the clock, the real-time memory: bench::RunConfig) are not
// paired with the reference's: the default's prefault_mib=0 runs, listed first, would
// otherwise stand for its seeds (2x) beside the reference's prefault_mib=16 runs.
TEST(ReportConfigComparison, RunsOfAnotherEnvironmentAreNotPaired) {
  std::vector<RunRecord> runs;
  for (const auto& [config, mib, factor] :
       std::vector<std::tuple<std::string, std::string, double>>{
           {"default", "0", 0.5}, {"faithful", "16", 1.0}, {"default", "16", 0.25}})
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      RunRecord r = MakeRun("cluster", "brute", seed, factor);
      r.config = config;
      r.parameters["prefault_mib"] = mib;
      runs.push_back(std::move(r));
    }
  ReportTableOptions o;
  o.reference_config = "faithful";
  const ReportSection s = ConfigComparisonSection(runs, o);
  const Table& t = s.tables.front();
  const std::size_t tg = 5 + 4 + 2;
  bool seen = false;
  for (const std::vector<std::string>& row : t.rows) {
    if (row[0] != "cluster, prefault_mib=16" || row[1] != "default") continue;
    seen = true;
    EXPECT_EQ(row[tg], "4.00 [4.00, 4.00]");
  }
  EXPECT_TRUE(seen) << RenderText(t);
}

TEST(ReportConfigComparison, VaryingSpeedUpsGetAnIntervalAndTheReportHasTheTable) {
  TempDir tmp;
  std::vector<RunRecord> runs;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    RunRecord f = MakeRun("cluster", "brute", seed, 1.0);
    f.config = "faithful";
    // default: 3x, 5x, 3x, 5x faster: mean speed-up between, interval inside [3, 5].
    RunRecord d = MakeRun("cluster", "rtree", seed, seed % 2 == 1 ? 1.0 / 3.0 : 0.2);
    d.config = "default";
    runs.push_back(f);
    runs.push_back(d);
  }
  const fs::path db = MakeDb(tmp.path(), runs);
  ReportRequest req;
  req.db_path = db.string();
  req.out_dir = (tmp.path() / "out").string();
  req.plots = false;
  const ReportResult r = WriteReport(req);
  const std::string md = ReadFile(r.markdown);
  EXPECT_TRUE(Contains(md, "## Configuration comparison: what each idea buys")) << md;
  EXPECT_TRUE(Contains(md, "2000 paired resamples of the seeds")) << md;
  const std::string csv = ReadFile(tmp.path() / "out" / "csv" / "configs_vs_faithful.csv");
  EXPECT_TRUE(Contains(csv, "graph_update_speedup,graph_update_speedup_lo")) << csv;
  // The ratio of the means lies strictly between the seeds' speed-ups; so does the interval.
  const ReportSection s = ConfigComparisonSection(runs, {});
  const std::vector<std::string>& row = s.tables.front().csv_rows[1];
  const std::vector<std::string>& h = s.tables.front().csv_header;
  const auto col = [&](const std::string& name) {
    return std::stod(
        row[static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin())]);
  };
  EXPECT_GT(col("graph_update_speedup"), 3.0);
  EXPECT_LT(col("graph_update_speedup"), 5.0);
  EXPECT_GE(col("graph_update_speedup_lo"), 3.0);
  EXPECT_LT(col("graph_update_speedup_lo"), col("graph_update_speedup"));
  EXPECT_LE(col("graph_update_speedup_hi"), 5.0);
  EXPECT_GT(col("graph_update_speedup_hi"), col("graph_update_speedup"));
  // Without a reference run the report has no such section.
  req.tables.reference_config = "paper";
  req.out_dir = (tmp.path() / "out2").string();
  EXPECT_FALSE(Contains(ReadFile(WriteReport(req).markdown), "what each idea buys"));
}

TEST(ReportConfigComparison, ConfigurationsFollowTheMatrixOrder) {
  // An ablation's rows are steps: the report keeps the matrix's order (cell index), not the
  // alphabet ("+zeta" is the matrix's first step here, "+alpha" its second).
  TempDir tmp;
  const fs::path db = tmp.path() / "results.db";
  {
    ResultsDb out(db.string());
    long long index = 0;
    for (const char* config : {"faithful", "+zeta", "+alpha"})
      for (std::uint64_t seed = 1; seed <= 2; ++seed) {
        RunRecord r = MakeRun("cluster", "brute", seed, config[0] == 'f' ? 1.0 : 0.5);
        r.config = config;
        StoredRun s = CellOfRecord(r, "test");
        s.cell_index = index++;
        out.Insert(s);
      }
  }
  ReportRequest req;
  req.db_path = db.string();
  req.out_dir = (tmp.path() / "out").string();
  req.plots = false;
  const std::string md = ReadFile(WriteReport(req).markdown);
  const auto zeta = md.find("| +zeta |"), alpha = md.find("| +alpha |");
  ASSERT_NE(zeta, std::string::npos) << md;
  ASSERT_NE(alpha, std::string::npos) << md;
  EXPECT_LT(zeta, alpha) << md;
}

}  // namespace
}  // namespace dfsr::reports
