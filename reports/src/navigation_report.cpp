#include "dfsr/reports/navigation_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "dfsr/reports/quantile.hpp"
#include "dfsr/reports/table.hpp"

namespace dfsr::reports {
namespace {

double QuantileOf(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return Quantile(v, q);
}

std::string Percent(double part, double whole) {
  return whole > 0 ? FormatNumber("%.0f %%", 100.0 * part / whole) : std::string(kNoValue);
}

// What a table row summarises: trials of one cell (or of a cell restricted to some indices).
struct Summary {
  std::size_t trials = 0, success = 0, reached = 0;
  long long collisions = 0, static_collisions = 0, obstacle_collisions = 0, replans = 0,
            failures = 0, stops = 0, fallbacks = 0, navigation_collisions = 0;
  std::map<std::string, long long> causes;  ///< Collision episodes by cause.
  std::size_t unclassified_collisions = 0;  ///< Collisions of records that predate causes.
  /// Obstacle episodes certified unavoidable from >= kCertifiedFromS back, and episodes whose
  /// certificate was not computed (records before session 19).
  long long certified_unavoidable = 0, uncertified_records = 0;
  static constexpr double kCertifiedFromS = 0.5;
  std::vector<double> time_s, ratio, flown, latency;
  double update = 0, search = 0, trajectory = 0;
  void Add(const NavigationTrialRecord& r) {
    ++trials;
    success += r.success;
    reached += r.reached;
    collisions += r.collisions;
    static_collisions += r.static_collisions;
    obstacle_collisions += r.obstacle_collisions;
    for (const NavigationCollision& e : r.collision_episodes) {
      ++causes[e.cause];
      navigation_collisions += CausedByNavigation(e.cause);
      uncertified_records += std::isnan(e.unavoidable_from_s);
      certified_unavoidable += e.obstacle >= 0 && e.unavoidable_from_s >= kCertifiedFromS;
    }
    if (r.collision_episodes.empty()) unclassified_collisions += r.collisions;
    replans += r.replans;
    failures += r.replan_failures;
    stops += r.stops;
    fallbacks += r.fallbacks;
    if (r.reached) {
      time_s.push_back(r.time_s);
      flown.push_back(r.flown_m);
      if (std::isfinite(r.shortest_m) && r.shortest_m > 0)
        ratio.push_back(r.flown_m / r.shortest_m);
    }
    for (const NavigationReplan& p : r.replan_samples) {
      latency.push_back(p.latency_ms());
      update += p.update_ms;
      search += p.search_ms;
      trajectory += p.trajectory_ms;
    }
  }
  // The columns both tables show, after their labels.
  static std::vector<std::string> OutcomeHeader() {
    return {"trials",
            "success",
            "collisions (static/obstacle)",
            "navigation-caused",
            "collisions by cause",
            "certified unavoidable >= 0.5 s",
            "reached",
            "replans"};
  }
  std::vector<std::string> Outcome() const {
    std::string by_cause;
    for (const auto& [cause, n] : causes)
      by_cause += (by_cause.empty() ? "" : ", ") + cause + " " + std::to_string(n);
    // Records written before the causes were recorded: their collisions are not classified.
    if (unclassified_collisions > 0)
      by_cause += (by_cause.empty() ? "" : ", ") + std::string("unclassified ") +
                  std::to_string(unclassified_collisions);
    return {
        std::to_string(trials),
        std::to_string(success) + "/" + std::to_string(trials),
        std::to_string(collisions) + " (" + std::to_string(static_collisions) + "/" +
            std::to_string(obstacle_collisions) + ")",
        unclassified_collisions > 0 ? std::string(kNoValue) : std::to_string(navigation_collisions),
        by_cause.empty() ? std::string(kNoValue) : by_cause,
        uncertified_records > 0 || unclassified_collisions > 0
            ? std::string(kNoValue)
            : std::to_string(certified_unavoidable),
        std::to_string(reached),
        std::to_string(replans)};
  }
};

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

using CellKey = std::tuple<std::string, std::string, std::string, std::string, double, bool,
                           std::string, bool, std::string>;
std::string OnOff(bool on) { return on ? "on" : "off"; }
// The evasion as `dfsr navigate --evade` names it.
std::string EvadeOf(const NavigationTrialRecord& r) {
  return r.evade_sweep ? "sweep" : r.evade_predicted ? "predicted" : OnOff(r.evade);
}
CellKey KeyOf(const NavigationTrialRecord& r) {
  return {r.scenario,   r.experiment,     r.search,      r.linear_solver, r.prediction_s,
          r.warm_start, r.replan_trigger, r.tick_margin, EvadeOf(r)};
}

}  // namespace

Table NavigationCellTable(const std::vector<NavigationTrialRecord>& trials) {
  std::map<CellKey, Summary> cells;
  for (const NavigationTrialRecord& r : trials) cells[KeyOf(r)].Add(r);
  Table t;
  t.id = "navigation";
  t.caption = "Navigation cells";
  t.header = Concat({"scenario", "experiment", "search", "linear solver", "prediction (s)",
                     "warm start", "replan trigger", "tick margin", "evade"},
                    Summary::OutcomeHeader());
  t.header.insert(t.header.end(),
                  {"time to goal median (s)", "flown / shortest median", "replan failures / stops",
                   "polyline fallbacks", "latency median (ms)", "latency p95 (ms)",
                   "update / search / trajectory"});
  t.label_columns = 9;
  for (const auto& [key, s] : cells) {
    const auto& [scenario, experiment, search, solver, prediction, warm, trigger, margin, evade] =
        key;
    const double total = s.update + s.search + s.trajectory;
    t.rows.push_back(Concat(
        Concat({scenario, experiment, search, solver, FormatNumber("%g", prediction), OnOff(warm),
                trigger, OnOff(margin), evade},
               s.Outcome()),
        {FormatNumber("%.2f", QuantileOf(s.time_s, 0.5)),
         FormatNumber("%.3f", QuantileOf(s.ratio, 0.5)),
         std::to_string(s.failures) + " / " + std::to_string(s.stops), std::to_string(s.fallbacks),
         FormatMs(QuantileOf(s.latency, 0.5)), FormatMs(QuantileOf(s.latency, 0.95)),
         Percent(s.update, total) + " / " + Percent(s.search, total) + " / " +
             Percent(s.trajectory, total)}));
  }
  return t;
}

ReportSection NavigationSection(const std::vector<NavigationTrialRecord>& trials) {
  ReportSection sec;
  if (trials.empty()) return sec;
  sec.title = "Navigation";
  sec.paragraphs.push_back(
      "Flights of dfsr navigate: success = reached the goal with no collision (robot sphere "
      "against blocked voxels and uninflated obstacle boxes, checked at the simulation rate); "
      "flown / shortest is the flown length over the voxel-A* free path with the obstacles "
      "frozen at the start (an upper bound of the true shortest path); latency is per replan, "
      "roadmap update of its tick + search + trajectory.");
  sec.tables.push_back(NavigationCellTable(trials));
  sec.notes.emplace_back();

  // Prediction comparison: per scenario, random trials of one search, solver and warm start
  // with prediction off and on, on the indices both flew.
  using Group =
      std::tuple<std::string, std::string, std::string, bool, std::string, bool, std::string>;
  std::map<Group, std::map<double, std::map<int, const NavigationTrialRecord*>>> groups;
  for (const NavigationTrialRecord& r : trials)
    if (r.experiment == "random")
      groups[{r.scenario, r.search, r.linear_solver, r.warm_start, r.replan_trigger, r.tick_margin,
              EvadeOf(r)}][r.prediction_s][r.index] = &r;
  Table p;
  p.id = "navigation_prediction";
  p.caption = "Prediction (swept OBB over the horizon) against none, on the same random trials";
  p.header = Concat({"scenario", "replan trigger", "tick margin", "evade", "prediction (s)"},
                    Summary::OutcomeHeader());
  p.header.insert(p.header.end(),
                  {"flown median (m)", "flown / shortest median", "time to goal median (s)"});
  p.label_columns = 5;
  for (const auto& [group, by_horizon] : groups) {
    if (by_horizon.size() < 2 || by_horizon.count(0.0) == 0) continue;
    std::set<int> common;
    for (const auto& [index, rec] : by_horizon.at(0.0)) common.insert(index);
    for (const auto& [horizon, by_index] : by_horizon) {
      std::set<int> both;
      for (int i : common)
        if (by_index.count(i) > 0) both.insert(i);
      common = both;
    }
    for (const auto& [horizon, by_index] : by_horizon) {
      Summary s;
      for (int i : common) s.Add(*by_index.at(i));
      p.rows.push_back(
          Concat(Concat({std::get<0>(group), std::get<4>(group), OnOff(std::get<5>(group)),
                         std::get<6>(group), FormatNumber("%g", horizon)},
                        s.Outcome()),
                 {FormatNumber("%.2f", QuantileOf(s.flown, 0.5)),
                  FormatNumber("%.3f", QuantileOf(s.ratio, 0.5)),
                  FormatNumber("%.2f", QuantileOf(s.time_s, 0.5))}));
    }
  }
  if (!p.rows.empty()) {
    sec.tables.push_back(std::move(p));
    sec.notes.emplace_back(
        "Medians over the trials that reached the goal; the same start-goal pairs and obstacle "
        "time offsets in every row of a scenario.");
  }
  return sec;
}

}  // namespace dfsr::reports
