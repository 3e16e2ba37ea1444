#include "dfsr/reports/report_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dfsr/geometry/fnv1a.hpp"
#include "dfsr/geometry/rng.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/paper_table.hpp"
#include "dfsr/reports/quantile.hpp"
#include "dfsr/variants/seams.hpp"

namespace dfsr::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- event kinds -------------------------------------------------------------------------

struct Kind {
  const char* key;
  const char* title;
  EventStats RunRecord::*stats;
};

const std::vector<Kind>& Kinds() {
  static const std::vector<Kind> kinds = {
      {"decomposition", "Decomposition", &RunRecord::decomposition},
      {"restoration", "Restoration", &RunRecord::restoration},
      {"graph_update", "Graph update", &RunRecord::graph_update},
      {"tick", "Tick", &RunRecord::tick}};
  return kinds;
}

// ---- seams: RunRecord::variants keys (record names), in the seam table's order -----------

const std::vector<std::string>& ReportSeams() {
  static const std::vector<std::string> seams = [] {
    std::vector<std::string> out;
    for (const variants::SeamInfo& info : variants::Seams()) out.emplace_back(info.record);
    return out;
  }();
  return seams;
}

std::string SeamTitle(const std::string& record) {
  return variants::InfoOf(variants::SeamFromRecord(record)).title;
}

// ---- factors: what identifies a run apart from its seed ----------------------------------

/// (name, value) pairs in a fixed order: scenario, config, the seams, then "param:<key>".
using Factors = std::vector<std::pair<std::string, std::string>>;

Factors FactorsOf(const RunRecord& r) {
  Factors f = {{"scenario", r.scenario}, {"config", r.config}};
  for (const std::string& seam : ReportSeams()) {
    const auto it = r.variants.find(seam);
    f.emplace_back(seam, it == r.variants.end() ? "" : it->second);
  }
  for (const auto& [k, v] : r.parameters) f.emplace_back("param:" + k, v);
  return f;
}

/// Factor names that take more than one value within a scenario (a factor missing from some
/// runs counts), plus "scenario" when there are several: what a label must show to tell runs
/// apart, without the facts that merely differ between scenarios (obstacles, ticks).
std::set<std::string> Varying(const std::vector<const RunRecord*>& runs) {
  std::map<std::string, std::map<std::string, std::set<std::string>>> values;  // scenario, k
  std::map<std::string, std::size_t> runs_of;
  std::map<std::string, std::map<std::string, std::size_t>> present;
  for (const RunRecord* r : runs) {
    ++runs_of[r->scenario];
    for (const auto& [k, v] : FactorsOf(*r)) {
      values[r->scenario][k].insert(v);
      ++present[r->scenario][k];
    }
  }
  std::set<std::string> out;
  if (values.size() > 1) out.insert("scenario");
  for (const auto& [scenario, factors] : values) {
    for (const auto& [k, vs] : factors) {
      if (vs.size() > 1 || present[scenario][k] != runs_of[scenario]) out.insert(k);
    }
  }
  return out;
}

/// Identity of a run without its seed and without the factors in `drop`.
std::string KeyOf(const RunRecord& r, const std::set<std::string>& drop) {
  std::string key;
  for (const auto& [k, v] : FactorsOf(r)) {
    if (drop.count(k) > 0) continue;
    key += k + '=' + v + '\x1f';
  }
  return key;
}

/// The values of the factors in `show`, comma separated ("cluster, rtree, scale=2").
std::string LabelOf(const RunRecord& r, const std::set<std::string>& show) {
  std::string label;
  for (const auto& [k, v] : FactorsOf(r)) {
    if (show.count(k) == 0) continue;
    if (!label.empty()) label += ", ";
    label += k.rfind("param:", 0) == 0 ? k.substr(6) + '=' + v : v;
  }
  return label.empty() ? "all" : label;
}

int ScenarioRank(const std::string& s) {
  if (s == "cluster") return 0;
  if (s == "sparse") return 1;
  if (s == "real") return 2;
  if (s == "cluster_paper") return 3;
  if (s == "sparse_paper") return 4;
  return 5;
}

/// Report order: the paper's scenarios first, then by every factor, then by seed.
bool RunBefore(const RunRecord* a, const RunRecord* b) {
  const int ra = ScenarioRank(a->scenario);
  const int rb = ScenarioRank(b->scenario);
  if (ra != rb) return ra < rb;
  const Factors fa = FactorsOf(*a);
  const Factors fb = FactorsOf(*b);
  if (fa != fb) return fa < fb;
  return a->seed < b->seed;
}

/// Runs grouped by KeyOf(drop), groups in report order of their first run.
std::vector<std::vector<const RunRecord*>> GroupBy(const std::vector<const RunRecord*>& sorted,
                                                   const std::set<std::string>& drop) {
  std::vector<std::vector<const RunRecord*>> groups;
  std::map<std::string, std::size_t> index;
  for (const RunRecord* r : sorted) {
    const std::string key = KeyOf(*r, drop);
    const auto [it, fresh] = index.emplace(key, groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(r);
  }
  return groups;
}

std::set<std::string> SeamsAndParams(const RunRecord& r) {
  std::set<std::string> s(ReportSeams().begin(), ReportSeams().end());
  for (const auto& [k, v] : r.parameters) s.insert("param:" + k);
  return s;
}

// ---- numbers -----------------------------------------------------------------------------

/// Mean over runs of a per-run value, skipping NaN; NaN when none is finite.
template <class F>
double MeanOver(const std::vector<const RunRecord*>& runs, F value) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const RunRecord* r : runs) {
    const double x = value(*r);
    if (!std::isfinite(x)) continue;
    sum += x;
    ++n;
  }
  return n == 0 ? kNaN : sum / static_cast<double>(n);
}

/// A run's mean time of one event kind (ms), NaN when it had no such event.
double MeanMs(const RunRecord& r, const Kind& k) {
  const EventStats& e = r.*k.stats;
  return e.count == 0 ? kNaN : e.mean_ms;
}

std::string RatioText(double v) { return FormatNumber(std::fabs(v) >= 0.1 ? "%.2f" : "%.3g", v); }

std::string IntervalText(const RatioInterval& r) {
  if (!std::isfinite(r.value)) return kNoValue;
  if (!std::isfinite(r.lo)) return RatioText(r.value);
  return RatioText(r.value) + " [" + RatioText(r.lo) + ", " + RatioText(r.hi) + "]";
}

struct CheckSummary {
  std::size_t checked = 0, failures = 0, ok_runs = 0, runs = 0;
};

CheckSummary ChecksOf(const std::vector<const RunRecord*>& runs) {
  CheckSummary c;
  for (const RunRecord* r : runs) {
    c.checked += r->checks.checked_events;
    c.failures +=
        r->checks.safety_violations + r->checks.graph_mismatches + r->checks.restore_mismatches;
    c.ok_runs += r->checks.ok() ? 1 : 0;
    ++c.runs;
  }
  return c;
}

std::string OkText(const CheckSummary& c) {
  return std::to_string(c.ok_runs) + "/" + std::to_string(c.runs);
}

std::string SeedList(const std::vector<const RunRecord*>& runs) {
  std::set<std::uint64_t> seeds;
  for (const RunRecord* r : runs) seeds.insert(r->seed);
  std::string s;
  for (std::uint64_t x : seeds) s += (s.empty() ? "" : ", ") + std::to_string(x);
  return s;
}

/// Table ids hold letters, digits and '_' only (file names, LaTeX labels).
std::string Ident(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) != 0 ? c : '_';
  return out;
}

std::vector<const RunRecord*> Sorted(const std::vector<RunRecord>& runs) {
  std::vector<const RunRecord*> p;
  p.reserve(runs.size());
  for (const RunRecord& r : runs) p.push_back(&r);
  std::stable_sort(p.begin(), p.end(), RunBefore);
  return p;
}

std::string VariantsText(const RunRecord& r) {
  std::string s;
  for (const std::string& seam : ReportSeams()) {
    const auto it = r.variants.find(seam);
    if (it == r.variants.end()) continue;
    s += (s.empty() ? "" : "; ") + SeamTitle(seam) + " " + it->second;
  }
  return s;
}

// ---- baselines ---------------------------------------------------------------------------

struct Baseline {
  std::string spec;
  std::string note;  ///< Why another spec than the one asked for, if so.
};

Baseline ChooseBaseline(const std::string& seam, const std::vector<const RunRecord*>& runs,
                        const ReportTableOptions& o) {
  std::map<std::string, std::size_t> freq;
  for (const RunRecord* r : runs) {
    const auto it = r->variants.find(seam);
    if (it != r->variants.end()) ++freq[it->second];
  }
  Baseline b;
  const auto asked = o.baseline.find(seam);
  if (asked != o.baseline.end()) {
    if (freq.count(asked->second) > 0) return {asked->second, ""};
    b.note = "baseline " + asked->second + " is not in the selection; ";
  }
  const auto fallback = o.default_baseline.find(seam);
  if (fallback != o.default_baseline.end() && freq.count(fallback->second) > 0) {
    b.spec = fallback->second;
  } else {
    std::size_t best = 0;
    for (const auto& [spec, n] : freq) {
      if (n > best) {  // std::map order: ties keep the smallest spec.
        best = n;
        b.spec = spec;
      }
    }
  }
  if (!b.note.empty()) b.note += "using " + b.spec + ".";
  return b;
}

// ---- sections ----------------------------------------------------------------------------

ReportSection PaperSection(const std::vector<const RunRecord*>& sorted,
                           const ReportTableOptions& o) {
  ReportSection s;
  s.title = "Paper tables";
  s.paragraphs.push_back(
      "The paper's tables per scenario and configuration, for the baseline variants (pooled "
      "over seeds: counts and totals summed, average = total / count, median, p95 and max of "
      "all events), with the paper's figures beside ours.");
  std::map<std::string, std::string> combination;
  for (const std::string& seam : ReportSeams())
    combination[seam] = ChooseBaseline(seam, sorted, o).spec;

  for (const auto& group : GroupBy(sorted, SeamsAndParams(*sorted.front()))) {
    // The baseline combination if it ran here, else the most frequent one; then the most
    // frequent parameter set among those runs (ties: the first in report order).
    std::map<std::string, std::vector<const RunRecord*>> by_key;
    std::vector<std::string> order;
    for (const RunRecord* r : group) {
      const std::string key = KeyOf(*r, {});
      if (by_key[key].empty()) order.push_back(key);
      by_key[key].push_back(r);
    }
    std::string chosen;
    for (const std::string& key : order) {
      const RunRecord& r = *by_key[key].front();
      bool is_baseline = true;
      for (const std::string& seam : ReportSeams()) {
        const auto it = r.variants.find(seam);
        is_baseline = is_baseline && it != r.variants.end() && it->second == combination[seam];
      }
      if (is_baseline && (chosen.empty() || by_key[key].size() > by_key[chosen].size()))
        chosen = key;
    }
    if (chosen.empty()) {
      for (const std::string& key : order)
        if (chosen.empty() || by_key[key].size() > by_key[chosen].size()) chosen = key;
    }
    const std::vector<const RunRecord*>& runs = by_key[chosen];
    std::vector<RunRecord> copies;
    for (const RunRecord* r : runs) copies.push_back(*r);
    const RunRecord pooled = PoolRuns(copies);
    const std::string name = pooled.scenario + " (" + pooled.config + ")";
    const std::string seeds = std::to_string(runs.size()) +
                              (runs.size() == 1 ? " seed (" : " seeds (") + SeedList(runs) + ")";

    Table events = PaperEventTable(pooled);
    events.id = Ident("paper_" + pooled.scenario + "_" + pooled.config + "_events");
    events.caption = name + ": events, " + seeds + "; " + VariantsText(pooled);
    Table map = PaperMapTable(pooled);
    map.id = Ident("paper_" + pooled.scenario + "_" + pooled.config + "_map");
    map.caption = name + ": map statistics (mean over seeds)";
    s.tables.push_back(std::move(events));
    s.notes.push_back("");
    s.tables.push_back(std::move(map));
    s.notes.push_back("Map: " + pooled.map_description + "; " +
                      std::to_string(pooled.dynamic_obstacles) + " dynamic obstacles; " +
                      std::to_string(pooled.ticks) + " ticks. " + ChecksLine(pooled.checks) + ".");
  }
  return s;
}

ReportSection SeamSection(const std::string& seam, const std::vector<const RunRecord*>& sorted,
                          const ReportTableOptions& o) {
  ReportSection s;
  s.title = "Variant comparison: " + SeamTitle(seam);
  const Baseline base = ChooseBaseline(seam, sorted, o);
  s.paragraphs.push_back(
      "Mean per-event times (ms; mean over seeds of each run's mean) per " + SeamTitle(seam) +
      ", and the ratio to the baseline " + base.spec +
      " (ratio of the means over the seeds both ran) with a 95 % percentile-bootstrap interval "
      "(" +
      std::to_string(o.bootstrap_resamples) +
      " paired resamples of the seeds, dfsr::Rng; no interval with one seed). Checks: events "
      "checked by the oracles, failures (safety violations + graph and restore mismatches), "
      "runs whose checks all passed.");
  if (!base.note.empty()) s.paragraphs.push_back("Note: " + base.note);

  // The configuration label is no identity: a matrix names configurations by their variants.
  const std::set<std::string> drop = {seam, "config"};
  std::set<std::string> context_shown;
  for (const std::string& f : Varying(sorted))
    if (drop.count(f) == 0) context_shown.insert(f);

  Table t;
  t.id = Ident("variants_" + seam);
  t.caption = "Variant comparison: " + SeamTitle(seam) + " (baseline " + base.spec + ")";
  t.label_columns = 2;
  t.header = {"Context", "Variant", "Seeds", "Polytopes"};
  t.csv_header = {"context", "variant", "baseline", "seeds", "polytopes"};
  for (const Kind& k : Kinds()) {
    t.header.push_back(std::string(k.title) + " (ms)");
    t.csv_header.push_back(std::string(k.key) + "_ms");
  }
  for (const Kind& k : Kinds()) {
    t.header.push_back(std::string(k.title) + " ratio [95 % CI]");
    for (const char* part : {"_ratio", "_ratio_lo", "_ratio_hi", "_pairs"})
      t.csv_header.push_back(std::string(k.key) + part);
  }
  for (const char* h : {"Checked", "Failures", "OK runs"}) t.header.emplace_back(h);
  for (const char* h : {"checked_events", "failures", "ok_runs", "runs"}) t.csv_header.push_back(h);

  for (const auto& context : GroupBy(sorted, drop)) {
    // Variant -> seed -> run, baseline first.
    std::map<std::string, std::map<std::uint64_t, const RunRecord*>> by_variant;
    for (const RunRecord* r : context) {
      const auto it = r->variants.find(seam);
      by_variant[it == r->variants.end() ? "" : it->second][r->seed] = r;
    }
    std::vector<std::string> variants;
    if (by_variant.count(base.spec) > 0) variants.push_back(base.spec);
    for (const auto& [v, runs] : by_variant)
      if (v != base.spec) variants.push_back(v);
    const std::string label = LabelOf(*context.front(), context_shown);
    for (const std::string& v : variants) {
      std::vector<const RunRecord*> runs;
      for (const auto& [seed, r] : by_variant[v]) runs.push_back(r);
      const bool is_base = v == base.spec;
      std::vector<std::string> row = {label, is_base ? v + " (baseline)" : v,
                                      std::to_string(runs.size())};
      std::vector<std::string> csv = {label, v, is_base ? "1" : "0", std::to_string(runs.size())};
      const double polytopes =
          MeanOver(runs, [](const RunRecord& r) { return double(r.roadmap.polytopes); });
      row.push_back(FormatNumber("%.0f", polytopes));
      csv.push_back(FormatNumber("%.1f", polytopes));
      for (const Kind& k : Kinds()) {
        const double ms = MeanOver(runs, [&](const RunRecord& r) { return MeanMs(r, k); });
        row.push_back(FormatMs(ms));
        csv.push_back(FormatNumber("%.6g", ms));
      }
      for (const Kind& k : Kinds()) {
        if (is_base || by_variant.count(base.spec) == 0) {
          row.emplace_back(is_base ? "1 (baseline)" : kNoValue);
          for (int i = 0; i < 4; ++i) csv.emplace_back(is_base && i == 0 ? "1" : "");
          continue;
        }
        std::vector<double> xv, xb;
        for (const auto& [seed, r] : by_variant[v]) {
          const auto b = by_variant[base.spec].find(seed);
          if (b == by_variant[base.spec].end()) continue;
          const double a = MeanMs(*r, k), c = MeanMs(*b->second, k);
          if (!std::isfinite(a) || !std::isfinite(c)) continue;
          xv.push_back(a);
          xb.push_back(c);
        }
        const RatioInterval ri = BootstrapRatio(
            xv, xb, o.bootstrap_resamples,
            HashCombine(o.bootstrap_seed, Fnv1aOf(seam + '\x1f' + label + '\x1f' + v + k.key)));
        row.push_back(IntervalText(ri));
        for (double x : {ri.value, ri.lo, ri.hi}) csv.push_back(FormatNumber("%.6g", x));
        csv.push_back(std::to_string(ri.pairs));
      }
      const CheckSummary c = ChecksOf(runs);
      row.push_back(std::to_string(c.checked));
      row.push_back(std::to_string(c.failures));
      row.push_back(OkText(c));
      for (std::size_t x : {c.checked, c.failures, c.ok_runs, c.runs})
        csv.push_back(std::to_string(x));
      t.rows.push_back(std::move(row));
      t.csv_rows.push_back(std::move(csv));
    }
  }
  s.tables.push_back(std::move(t));
  s.notes.emplace_back();
  return s;
}

bool IsNumber(const std::string& s, double* out) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0' || !std::isfinite(x)) return false;
  *out = x;
  return true;
}

ReportSection ScalingSection(const std::string& key, const std::vector<const RunRecord*>& sorted) {
  const std::string factor = "param:" + key;
  ReportSection s;
  s.title = "Scaling: " + key;
  s.paragraphs.push_back("Runs by " + key +
                         " (mean over seeds): map size, polyhedronization time and mean "
                         "per-event times (ms); OK runs = runs whose oracle checks all passed.");
  // Only the scenarios in which the parameter takes several values.
  std::map<std::string, std::set<std::string>> values;
  for (const RunRecord* r : sorted) values[r->scenario].insert(r->parameters.at(key));
  std::vector<const RunRecord*> runs;
  for (const RunRecord* r : sorted)
    if (values[r->scenario].size() > 1) runs.push_back(r);
  std::set<std::string> shown = Varying(runs);
  shown.erase(factor);
  shown.erase("config");

  Table t;
  t.id = Ident("scaling_" + key);
  t.caption = "Scaling: time vs " + key;
  t.label_columns = 1;
  // The obstacle count beside any other swept parameter (it is the first suspect of a time).
  const bool obstacles_column = key != "obstacles";
  t.header = {"Context", key, "Runs"};
  if (obstacles_column) t.header.emplace_back("Obstacles");
  for (const char* h : {"Polytopes", "Edges", "Polyhedronization (s)"}) t.header.emplace_back(h);
  for (const Kind& k : Kinds()) t.header.push_back(std::string(k.title) + " (ms)");
  t.header.emplace_back("OK runs");

  for (const auto& group : GroupBy(runs, {factor, "config"})) {
    // Within a group: one row per value of the parameter, in numeric order.
    std::map<double, std::vector<const RunRecord*>> by_value;
    for (const RunRecord* r : group) {
      double x = 0.0;
      IsNumber(r->parameters.at(key), &x);
      by_value[x].push_back(r);
    }
    if (by_value.size() < 2) continue;
    for (const auto& [x, rs] : by_value) {
      std::vector<std::string> row = {LabelOf(*rs.front(), shown), rs.front()->parameters.at(key),
                                      std::to_string(rs.size())};
      if (obstacles_column)
        row.push_back(FormatNumber(
            "%.0f", MeanOver(rs, [](const RunRecord& r) { return double(r.dynamic_obstacles); })));
      row.push_back(FormatNumber(
          "%.0f", MeanOver(rs, [](const RunRecord& r) { return double(r.roadmap.polytopes); })));
      row.push_back(FormatNumber(
          "%.0f", MeanOver(rs, [](const RunRecord& r) { return double(r.roadmap.edges); })));
      row.push_back(
          FormatNumber("%.2f", MeanOver(rs, [](const RunRecord& r) { return r.roadmap.build_s; })));
      for (const Kind& k : Kinds())
        row.push_back(FormatMs(MeanOver(rs, [&](const RunRecord& r) { return MeanMs(r, k); })));
      row.push_back(OkText(ChecksOf(rs)));
      t.rows.push_back(std::move(row));
    }
  }
  if (!t.rows.empty()) {
    s.tables.push_back(std::move(t));
    s.notes.emplace_back();
  }
  return s;
}

// ---- configuration comparison ------------------------------------------------------------

/// Run parameters that come from the scenario (datasets::MakeScenario, a scenario's own
/// roadmap settings), and the run's environment (its clock and memory, bench::RunConfig):
/// runs that agree on them and on the seed ran the same map and motion in the same
/// environment, so their configurations can be paired. The configurations' own keys
/// (root_graph, ...) differ.
const std::set<std::string>& ScenarioParameterKeys() {
  static const std::set<std::string> keys = {
      "scale",    "obstacles", "ticks",     "tick_hz",      "robot_radius",    "obstacle_speed",
      "coverage", "box_half",  "cpu_clock", "prefault_mib", "prefault_applied"};
  return keys;
}

/// Scenario and its scenario parameters, as "key=value" joined by ", " (all of them: the key).
std::string ScenarioContextKey(const RunRecord& r) {
  std::string key = r.scenario;
  for (const auto& [k, v] : r.parameters)
    if (ScenarioParameterKeys().count(k) > 0) key += ", " + k + "=" + v;
  return key;
}

}  // namespace

ReportSection ConfigComparisonSection(const std::vector<RunRecord>& runs,
                                      const ReportTableOptions& o) {
  const std::string& ref = o.reference_config;
  const std::vector<const RunRecord*> sorted = Sorted(runs);
  if (std::none_of(sorted.begin(), sorted.end(),
                   [&](const RunRecord* r) { return r->config == ref; }))
    throw Error("configuration comparison: no run of the reference configuration '" + ref + "'");
  // Scenario parameters that vary within a scenario: what a context label must show.
  std::map<std::string, std::map<std::string, std::set<std::string>>> values;
  for (const RunRecord* r : sorted)
    for (const auto& [k, v] : r->parameters)
      if (ScenarioParameterKeys().count(k) > 0) values[r->scenario][k].insert(v);
  auto label_of = [&](const RunRecord& r) {
    std::string label = r.scenario;
    for (const auto& [k, vs] : values[r.scenario])
      if (vs.size() > 1) label += ", " + k + "=" + r.parameters.at(k);
    return label;
  };
  auto rank = [&](const std::string& config) {
    if (config == ref) return std::size_t{0};
    const auto it = std::find(o.config_order.begin(), o.config_order.end(), config);
    return it == o.config_order.end() ? o.config_order.size() + 1
                                      : static_cast<std::size_t>(it - o.config_order.begin()) + 1;
  };

  ReportSection s;
  s.title = "Configuration comparison: what each idea buys";
  s.paragraphs.push_back(
      "Per scenario and configuration: the mean per-event times t_d (decomposition), t_r "
      "(restoration), t_g (graph update) and the mean tick (ms; the mean over seeds of each "
      "run's mean), and the speed-up over the reference configuration " +
      ref +
      " (reference / configuration: the ratio of the means over the seeds both ran, so 20 "
      "means 20 times faster) with a 95 % percentile-bootstrap interval (" +
      std::to_string(o.bootstrap_resamples) +
      " paired resamples of the seeds, dfsr::Rng seeded from the report's bootstrap seed and "
      "the row; no interval with fewer than two seeds). Runs are paired when they ran the same "
      "scenario, scenario parameters and seed. Checks, summed over seeds: events checked, "
      "safety violations (an inexact stabbing query's misses show here), graph and restore "
      "mismatches.");
  if (o.published_rows)
    s.paragraphs.push_back(
        "The rows \"paper (published)\" are the paper's own averages on its own machine and "
        "maps; their speed-up column is the reference's time over the published one.");

  Table t;
  t.id = Ident("configs_vs_" + ref);
  t.caption = "What each idea buys: speed-up over " + ref + " (mean per event)";
  t.label_columns = 2;
  t.header = {"Scenario", "Configuration", "Seeds", "Polytopes", "Edges"};
  t.csv_header = {"scenario", "config", "reference", "seeds", "polytopes", "edges"};
  const char* short_names[] = {"t_d", "t_r", "t_g", "tick"};
  for (std::size_t i = 0; i < Kinds().size(); ++i) {
    t.header.push_back(std::string(short_names[i]) + " (ms)");
    t.csv_header.push_back(std::string(Kinds()[i].key) + "_ms");
  }
  for (std::size_t i = 0; i < Kinds().size(); ++i) {
    t.header.push_back(std::string(short_names[i]) + " speed-up [95 % CI]");
    for (const char* part : {"_speedup", "_speedup_lo", "_speedup_hi", "_pairs"})
      t.csv_header.push_back(std::string(Kinds()[i].key) + part);
  }
  for (const char* h : {"Checked", "Safety violations", "Graph mismatches", "Restore mismatches"})
    t.header.emplace_back(h);
  for (const char* h :
       {"checked_events", "safety_violations", "graph_mismatches", "restore_mismatches"})
    t.csv_header.emplace_back(h);

  // Contexts in report order; within one, configuration -> seed -> run.
  std::vector<std::string> contexts;
  std::map<std::string, std::map<std::string, std::map<std::uint64_t, const RunRecord*>>> by;
  std::map<std::string, const RunRecord*> first;
  for (const RunRecord* r : sorted) {
    const std::string key = ScenarioContextKey(*r);
    if (by.count(key) == 0) {
      contexts.push_back(key);
      first[key] = r;
    }
    by[key][r->config].emplace(r->seed, r);  // A repeated (config, seed): the first is kept.
  }
  for (const std::string& key : contexts) {
    auto& configs = by[key];
    const RunRecord& front = *first[key];
    const std::string label = label_of(front);
    std::vector<std::string> order;
    for (const auto& [config, seeds] : configs) order.push_back(config);
    std::stable_sort(order.begin(), order.end(),
                     [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
    const auto ref_runs = configs.find(ref);
    std::vector<const RunRecord*> ref_list;
    if (ref_runs != configs.end())
      for (const auto& [seed, r] : ref_runs->second) ref_list.push_back(r);
    for (const std::string& config : order) {
      std::vector<const RunRecord*> list;
      for (const auto& [seed, r] : configs[config]) list.push_back(r);
      const bool is_ref = config == ref;
      std::vector<std::string> row = {label, is_ref ? config + " (reference)" : config,
                                      std::to_string(list.size())};
      std::vector<std::string> csv = {label, config, is_ref ? "1" : "0",
                                      std::to_string(list.size())};
      for (auto count : {+[](const RunRecord& r) { return double(r.roadmap.polytopes); },
                         +[](const RunRecord& r) { return double(r.roadmap.edges); }}) {
        const double x = MeanOver(list, count);
        row.push_back(FormatNumber("%.0f", x));
        csv.push_back(FormatNumber("%.1f", x));
      }
      for (const Kind& k : Kinds()) {
        const double ms = MeanOver(list, [&](const RunRecord& r) { return MeanMs(r, k); });
        row.push_back(FormatMs(ms));
        csv.push_back(FormatNumber("%.6g", ms));
      }
      for (const Kind& k : Kinds()) {
        if (is_ref || ref_runs == configs.end()) {
          row.emplace_back(is_ref ? "1 (reference)" : kNoValue);
          for (int i = 0; i < 4; ++i) csv.emplace_back(is_ref && i == 0 ? "1" : "");
          continue;
        }
        std::vector<double> xr, xc;  // Paired by seed: reference, configuration.
        for (const auto& [seed, r] : configs[config]) {
          const auto b = ref_runs->second.find(seed);
          if (b == ref_runs->second.end()) continue;
          const double c = MeanMs(*r, k), a = MeanMs(*b->second, k);
          if (!std::isfinite(a) || !std::isfinite(c)) continue;
          xr.push_back(a);
          xc.push_back(c);
        }
        const RatioInterval ri = BootstrapRatio(
            xr, xc, o.bootstrap_resamples,
            HashCombine(o.bootstrap_seed, Fnv1aOf(key + '\x1f' + config + '\x1f' + k.key)));
        row.push_back(IntervalText(ri));
        for (double x : {ri.value, ri.lo, ri.hi}) csv.push_back(FormatNumber("%.6g", x));
        csv.push_back(std::to_string(ri.pairs));
      }
      Checks sum;
      for (const RunRecord* r : list) {
        sum.checked_events += r->checks.checked_events;
        sum.safety_violations += r->checks.safety_violations;
        sum.graph_mismatches += r->checks.graph_mismatches;
        sum.restore_mismatches += r->checks.restore_mismatches;
      }
      for (std::size_t x : {sum.checked_events, sum.safety_violations, sum.graph_mismatches,
                            sum.restore_mismatches}) {
        row.push_back(std::to_string(x));
        csv.push_back(std::to_string(x));
      }
      t.rows.push_back(std::move(row));
      t.csv_rows.push_back(std::move(csv));
    }
    const PaperFigures paper = PaperFiguresFor(front.scenario);
    if (o.published_rows && paper.graph_update.mean_ms > 0.0) {
      std::vector<std::string> row = {label, "paper (published)", kNoValue};
      std::vector<std::string> csv = {label, "paper (published)", "0", ""};
      for (std::size_t n : {paper.polytopes, paper.edges}) {
        row.push_back(n == 0 ? kNoValue : std::to_string(n));
        csv.push_back(n == 0 ? "" : std::to_string(n));
      }
      const EventStats* published[] = {&paper.decomposition, &paper.restoration,
                                       &paper.graph_update, nullptr};  // No tick figure.
      for (const EventStats* e : published) {
        row.push_back(e ? FormatMs(e->mean_ms) : kNoValue);
        csv.push_back(e ? FormatNumber("%.6g", e->mean_ms) : "");
      }
      for (std::size_t i = 0; i < Kinds().size(); ++i) {
        const double ref_ms =
            MeanOver(ref_list, [&](const RunRecord& r) { return MeanMs(r, Kinds()[i]); });
        const double x = published[i] ? ref_ms / published[i]->mean_ms : kNaN;
        row.push_back(std::isfinite(x) ? RatioText(x) : kNoValue);
        csv.push_back(FormatNumber("%.6g", x));
        for (int j = 0; j < 3; ++j) csv.emplace_back("");
      }
      for (int j = 0; j < 4; ++j) {
        row.emplace_back(kNoValue);
        csv.emplace_back("");
      }
      t.rows.push_back(std::move(row));
      t.csv_rows.push_back(std::move(csv));
    }
  }
  s.tables.push_back(std::move(t));
  s.notes.emplace_back();
  return s;
}

RatioInterval BootstrapRatio(const std::vector<double>& v, const std::vector<double>& b,
                             int resamples, std::uint64_t seed) {
  if (v.size() != b.size()) throw Error("BootstrapRatio: unpaired samples");
  RatioInterval r{kNaN, kNaN, kNaN, v.size()};
  const std::size_t n = v.size();
  if (n == 0) return r;
  double sv = 0.0, sb = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sv += v[i];
    sb += b[i];
  }
  if (sb <= 0.0) return r;
  r.value = sv / sb;
  if (n < 2 || resamples < 2) return r;
  Rng rng(seed);
  std::vector<double> ratios;
  ratios.reserve(static_cast<std::size_t>(resamples));
  for (int k = 0; k < resamples; ++k) {
    double a = 0.0, c = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = rng.Below(n);
      a += v[j];
      c += b[j];
    }
    if (c > 0.0) ratios.push_back(a / c);
  }
  if (ratios.size() < 2) return r;
  std::sort(ratios.begin(), ratios.end());
  r.lo = Quantile(ratios, 0.025);  // Type 7, as EventStats's median and p95.
  r.hi = Quantile(ratios, 0.975);
  return r;
}

RunRecord PoolRuns(const std::vector<RunRecord>& runs) {
  if (runs.empty()) throw Error("PoolRuns: no runs");
  if (runs.size() == 1) return runs.front();
  RunRecord p = runs.front();
  const double n = static_cast<double>(runs.size());
  for (const Kind& k : Kinds()) {
    const bool sampled = std::all_of(runs.begin(), runs.end(), [&](const RunRecord& r) {
      const auto it = r.samples_ms.find(k.key);
      return it != r.samples_ms.end() && it->second.size() == (r.*k.stats).count;
    });
    EventStats e;
    if (sampled) {
      std::vector<double> seconds;
      for (const RunRecord& r : runs)
        for (double ms : r.samples_ms.at(k.key)) seconds.push_back(ms / 1e3);
      e = EventStats::FromSeconds(std::move(seconds));
    } else {
      e.median_ms = e.p95_ms = kNaN;
      for (const RunRecord& r : runs) {
        const EventStats& x = r.*k.stats;
        e.count += x.count;
        e.total_s += x.total_s;
        e.max_ms = std::max(e.max_ms, x.max_ms);
      }
      e.mean_ms = e.count == 0 ? 0.0 : 1e3 * e.total_s / static_cast<double>(e.count);
    }
    p.*k.stats = e;
  }
  RoadmapStats m;
  double polytopes = 0, edges = 0, samples = 0, rejected = 0;
  p.checks = {};
  p.wall_s = 0.0;
  for (const RunRecord& r : runs) {
    polytopes += static_cast<double>(r.roadmap.polytopes);
    edges += static_cast<double>(r.roadmap.edges);
    samples += static_cast<double>(r.roadmap.samples);
    rejected += static_cast<double>(r.roadmap.rejected);
    m.coverage += r.roadmap.coverage / n;
    m.build_s += r.roadmap.build_s / n;
    m.graph_build_s += r.roadmap.graph_build_s / n;
    p.checks.checked_events += r.checks.checked_events;
    p.checks.safety_violations += r.checks.safety_violations;
    p.checks.known_misses += r.checks.known_misses;
    p.checks.graph_mismatches += r.checks.graph_mismatches;
    p.checks.restore_mismatches += r.checks.restore_mismatches;
    p.wall_s += r.wall_s / n;
  }
  m.polytopes = static_cast<std::size_t>(std::llround(polytopes / n));
  m.edges = static_cast<std::size_t>(std::llround(edges / n));
  m.samples = static_cast<std::size_t>(std::llround(samples / n));
  m.rejected = static_cast<std::size_t>(std::llround(rejected / n));
  p.roadmap = m;
  p.samples_ms.clear();
  p.coverage_trace.clear();
  return p;
}

std::vector<ReportSection> BuildReportTables(const std::vector<RunRecord>& runs,
                                             const ReportTableOptions& options) {
  if (runs.empty()) throw Error("report: no runs to tabulate");
  const std::vector<const RunRecord*> sorted = Sorted(runs);
  std::vector<ReportSection> out;
  out.push_back(PaperSection(sorted, options));
  std::set<std::string> labels;
  for (const RunRecord* r : sorted) labels.insert(r->config);
  if (labels.count(options.reference_config) > 0 && labels.size() > 1)
    out.push_back(ConfigComparisonSection(runs, options));
  const std::set<std::string> varying = Varying(sorted);
  for (const std::string& seam : ReportSeams())
    if (varying.count(seam) > 0) out.push_back(SeamSection(seam, sorted, options));
  // Parameters present in every run that take several numeric values within a scenario.
  std::set<std::string> keys;
  for (const auto& [k, v] : sorted.front()->parameters) keys.insert(k);
  for (const std::string& key : keys) {
    std::map<std::string, std::set<std::string>> values;
    bool numeric = true;
    for (const RunRecord* r : sorted) {
      const auto it = r->parameters.find(key);
      double x = 0.0;
      if (it == r->parameters.end() || !IsNumber(it->second, &x)) {
        numeric = false;
        break;
      }
      values[r->scenario].insert(it->second);
    }
    const bool swept = numeric && std::any_of(values.begin(), values.end(),
                                              [](const auto& kv) { return kv.second.size() > 1; });
    if (!swept) continue;
    ReportSection s = ScalingSection(key, sorted);
    if (!s.tables.empty()) out.push_back(std::move(s));
  }
  return out;
}

}  // namespace dfsr::reports
