// The navigation part of `dfsr report`: the results database's navigation trials
// (navigation_record.hpp) as tables, one row per cell, and the prediction comparison.
#pragma once

#include <vector>

#include "dfsr/reports/navigation_record.hpp"
#include "dfsr/reports/report_tables.hpp"

namespace dfsr::reports {

/// One row per cell (scenario, experiment, search, linear solver, prediction, warm start):
/// trials, success, reached, collisions, replans, time to goal, flown / shortest free path,
/// replan failures / stops, polyline fallbacks and the replanning latency. `dfsr navigate`'s
/// navigation.md and the report's section both show it.
Table NavigationCellTable(const std::vector<NavigationTrialRecord>& trials);

/// "Navigation": one row per cell (scenario, experiment, search, linear solver, prediction,
/// warm start) with success, collisions, time to goal, flown / shortest free path, replans and
/// the replanning latency (median, p95, share of roadmap update / search / trajectory); and,
/// when a scenario's random trials ran with and without prediction on the same pairs (same
/// indices), one comparison table of both on the trials both flew. Empty input: no section
/// (title empty).
ReportSection NavigationSection(const std::vector<NavigationTrialRecord>& trials);

}  // namespace dfsr::reports
