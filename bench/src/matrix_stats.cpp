#include "dfsr/bench/matrix_stats.hpp"
#include "dfsr/bench/switches.hpp"

#include "dfsr/reports/quantile.hpp"
#include "dfsr/reports/run_record.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace dfsr::bench {
namespace {

using reports::Quantile;

std::string NonDefaultParameters(const MatrixCell& c) {
  const MatrixCell d;
  const datasets::ScenarioOptions& o = c.scenario_options;
  const datasets::ScenarioOptions& od = d.scenario_options;
  std::ostringstream s;
  auto add = [&](const char* key, auto value) {
    s << (s.tellp() > 0 ? " " : "") << key << "=" << value;
  };
  if (o.scale != od.scale) add("scale", o.scale);
  if (o.obstacles != od.obstacles) add("obstacles", o.obstacles);
  if (o.ticks != od.ticks) add("ticks", o.ticks);
  if (o.robot_radius != od.robot_radius) add("robot_radius", o.robot_radius);
  if (o.obstacle_speed != od.obstacle_speed) add("obstacle_speed", o.obstacle_speed);
  if (c.coverage != d.coverage) add("coverage", c.coverage);
  if (c.batch_ticks != d.batch_ticks) add("batch_ticks", 1);
  if (c.cpu_clock != d.cpu_clock) add("cpu_clock", 1);
  if (c.prefault_mib != d.prefault_mib) add("prefault_mib", c.prefault_mib);
  for (const SwitchInfo& sw : Switches())
    if (c.Switch(sw.name) != sw.fallback) add(sw.name, c.Switch(sw.name) ? 1 : 0);
  return s.str();
}

std::string Cell(const SeedSummary& s, int precision) {
  if (s.n == 0) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << s.median << " [" << s.iqr() << "] "
    << std::setprecision(2) << s.cv;
  return o.str();
}

}  // namespace

SeedSummary SeedSummary::Of(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  SeedSummary s;
  s.n = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.median = Quantile(values, 0.5);
  s.q1 = Quantile(values, 0.25);
  s.q3 = Quantile(values, 0.75);
  if (values.size() > 1) {
    double mean = 0.0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double ss = 0.0;
    for (double v : values) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
    s.cv = mean > 0.0 ? sd / mean : 0.0;
  }
  return s;
}

std::vector<GroupStats> MatrixStatistics(const Matrix& matrix,
                                         const std::vector<reports::StoredRun>& stored) {
  std::map<std::string, const reports::RunRecord*> by_key;
  for (const reports::StoredRun& s : stored) by_key[s.cell_key] = &s.record;
  std::vector<std::string> order;
  std::map<std::string, std::vector<const MatrixCell*>> groups;
  for (const MatrixCell& c : matrix.cells) {
    if (groups.count(c.group) == 0) order.push_back(c.group);
    groups[c.group].push_back(&c);
  }
  std::vector<GroupStats> out;
  for (const std::string& g : order) {
    const std::vector<const MatrixCell*>& cells = groups[g];
    GroupStats st;
    st.scenario = cells.front()->scenario;
    st.config = cells.front()->config;
    st.parameters = NonDefaultParameters(*cells.front());
    st.expected = cells.size();
    std::vector<double> td, tr, tg, tt, tb;
    for (const MatrixCell* c : cells) {
      const auto it = by_key.find(c->key);
      if (it == by_key.end()) continue;
      const reports::RunRecord& r = *it->second;
      ++st.seeds;
      // An event kind that never happened has no mean time; it is not a zero.
      if (r.decomposition.count > 0) td.push_back(r.decomposition.mean_ms);
      if (r.restoration.count > 0) tr.push_back(r.restoration.mean_ms);
      if (r.graph_update.count > 0) tg.push_back(r.graph_update.mean_ms);
      if (r.tick.count > 0) tt.push_back(r.tick.mean_ms);
      tb.push_back(r.roadmap.build_s);
      st.checks_passed = st.checks_passed && r.checks.passed();
      st.known_misses += r.checks.known_misses;
    }
    if (st.seeds == 0) continue;
    st.decomposition_ms = SeedSummary::Of(td);
    st.restoration_ms = SeedSummary::Of(tr);
    st.graph_update_ms = SeedSummary::Of(tg);
    st.tick_ms = SeedSummary::Of(tt);
    st.build_s = SeedSummary::Of(tb);
    out.push_back(std::move(st));
  }
  return out;
}

std::string GroupStats::ChecksText() const {
  if (!checks_passed) return "FAILED";
  if (known_misses == 0) return "ok";  // Passed with no known miss: every check zero.
  return "ok, " + std::to_string(known_misses) + " known miss" + (known_misses == 1 ? "" : "es");
}

std::string StatisticsText(const std::vector<GroupStats>& groups) {
  const std::vector<std::string> head = {"scenario", "config", "parameters", "seeds",   "t_d ms",
                                         "t_r ms",   "t_g ms", "tick ms",    "build s", "checks"};
  std::vector<std::vector<std::string>> rows;
  for (const GroupStats& g : groups) {
    rows.push_back({g.scenario, g.config, g.parameters.empty() ? "-" : g.parameters,
                    std::to_string(g.seeds) + "/" + std::to_string(g.expected),
                    Cell(g.decomposition_ms, 3), Cell(g.restoration_ms, 3),
                    Cell(g.graph_update_ms, 3), Cell(g.tick_ms, 3), Cell(g.build_s, 2),
                    g.ChecksText()});
  }
  std::vector<std::size_t> width(head.size());
  for (std::size_t i = 0; i < head.size(); ++i) {
    width[i] = head[i].size();
    for (const auto& r : rows) width[i] = std::max(width[i], r[i].size());
  }
  std::ostringstream out;
  out << "Per cell over seeds: median [IQR] CV\n";
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i + 1 < r.size(); ++i)
      out << std::left << std::setw(static_cast<int>(width[i])) << r[i] << "  ";
    out << r.back() << "\n";
  };
  line(head);
  for (const auto& r : rows) line(r);
  std::size_t noisy = 0, with_cv = 0;
  const GroupStats* worst = nullptr;
  for (const GroupStats& g : groups) {
    if (g.tick_ms.n < 2) continue;
    ++with_cv;
    if (g.tick_ms.cv <= kNoisyCv) continue;
    ++noisy;
    if (worst == nullptr || g.tick_ms.cv > worst->tick_ms.cv) worst = &g;
  }
  if (worst != nullptr) {
    out << "warning: tick time CV over seeds > " << kNoisyCv << " in " << noisy << " of " << with_cv
        << " cells (highest " << std::setprecision(2) << worst->tick_ms.cv << ": "
        << worst->scenario << " " << worst->config
        << (worst->parameters.empty() ? "" : " " + worst->parameters)
        << "); seeds differ in map and paths, so a noisy machine is one possible cause\n";
  }
  return out.str();
}

std::vector<std::string> MachineNoiseWarnings(const std::string& sysfs_cpu) {
  namespace fs = std::filesystem;
  std::map<std::string, std::size_t> governors;  // governor -> CPUs
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(sysfs_cpu, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("cpu", 0) != 0 || name.size() == 3 ||
        name.find_first_not_of("0123456789", 3) != std::string::npos)
      continue;
    std::ifstream in(entry.path() / "cpufreq" / "scaling_governor");
    std::string g;
    if (in >> g) ++governors[g];
  }
  std::vector<std::string> out;
  for (const auto& [g, n] : governors) {
    if (g == "performance") continue;
    out.push_back("CPU frequency scaling: " + std::to_string(n) + " CPU(s) use the '" + g +
                  "' governor, not 'performance'; timings may vary (e.g. `cpupower "
                  "frequency-set -g performance`)");
  }
  return out;
}

SeedSummary MeasureTimingNoise(int repeats, double ms) {
  using Clock = std::chrono::steady_clock;
  // A dependent chain of multiply-adds through a volatile, which the optimiser must keep.
  auto work = [](std::size_t n) {
    volatile double x = 1.0;
    for (std::size_t i = 0; i < n; ++i) x = x * 0.9999999 + 1e-7;
  };
  auto seconds = [&](std::size_t n) {
    const auto t0 = Clock::now();
    work(n);
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  // The fastest of three runs of at least 1 ms: a preempted calibration would shrink the work.
  std::size_t n = 1 << 16;
  double t = seconds(n);
  while (t < 1e-3) t = seconds(n *= 4);
  t = std::min({t, seconds(n), seconds(n)});
  n = static_cast<std::size_t>(static_cast<double>(n) * (ms * 1e-3) / t) + 1;
  std::vector<double> times;
  for (int i = 0; i < std::max(2, repeats); ++i) times.push_back(seconds(n));
  return SeedSummary::Of(times);
}

}  // namespace dfsr::bench
