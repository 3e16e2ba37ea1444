// The tables of `dfsr report` from a selection of runs: the paper's tables (pooled over
// seeds), a variant comparison per seam (ratio to a baseline with a 95 % bootstrap interval
// over seeds, and the oracle checks) and scaling tables over swept run parameters.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dfsr/reports/run_record.hpp"
#include "dfsr/reports/table.hpp"

namespace dfsr::reports {

struct ReportTableOptions {
  /// Baselines asked for (seam -> canonical spec). A seam whose baseline is absent from the
  /// selection falls back (below) with a note.
  std::map<std::string, std::string> baseline;
  /// Fallback baselines (dfsr's defaults), used when present in the selection; otherwise the
  /// seam's most frequent spec (ties: the smallest).
  std::map<std::string, std::string> default_baseline;
  /// Bootstrap of the ratio intervals: resamples and the dfsr::Rng seed (fixed, so a report
  /// is reproducible from its database).
  int bootstrap_resamples = 2000;
  std::uint64_t bootstrap_seed = 0x5EEDULL;
  /// The reference configuration label of the configuration comparison ("what each idea
  /// buys"); the section appears when the selection holds runs of it and of another label.
  std::string reference_config = "faithful";
  /// Order of the configuration rows (labels not listed follow, alphabetically); empty: the
  /// reference first, then alphabetically. WriteReport fills it, when empty, with the
  /// database's matrix order (by cell index).
  std::vector<std::string> config_order;
  /// Add the paper's published per-event averages as a row of each scenario that has them.
  bool published_rows = false;
};

struct ReportSection {
  std::string title;
  std::vector<std::string> paragraphs;  ///< Markdown-safe plain text shown before the tables.
  std::vector<Table> tables;
  std::vector<std::string> notes;  ///< One per table (may be empty): shown after it.
};

/// Every section, in order: "Paper tables" (per scenario and configuration label, the
/// baseline variants' runs, else the most frequent combination's), the configuration
/// comparison (ConfigComparisonSection) when runs of options.reference_config and of another
/// label are selected, one
/// "Variant comparison: <seam>" per seam with more than one spec within a scenario, one
/// "Scaling: <parameter>" per run parameter that takes several numeric values within a
/// scenario. The comparisons and scaling tables pair runs by what determines them (scenario,
/// variants, parameters), not by the configuration label. Sections without content are left
/// out. `runs` must not be empty.
std::vector<ReportSection> BuildReportTables(const std::vector<RunRecord>& runs,
                                             const ReportTableOptions& options);

/// "Configuration comparison: what each idea buys": per scenario (and scenario parameters)
/// and configuration label, the mean over seeds of each run's mean t_d, t_r, t_g and tick
/// (ms), the speed-up over options.reference_config (ratio of the means, reference /
/// configuration, over the seeds both ran) with a 95 % percentile-bootstrap interval over
/// seeds (BootstrapRatio), and the checks (safety violations, graph and restore mismatches).
/// Throws dfsr::Error if `runs` holds no run of the reference.
ReportSection ConfigComparisonSection(const std::vector<RunRecord>& runs,
                                      const ReportTableOptions& options);

/// One record for several runs of the same cell but seed: counts and totals summed, mean =
/// total / count, median/p95/max from the pooled samples when every run has them (else the
/// maximum of the maxima and no median or p95), roadmap statistics averaged, checks summed.
/// A single run is returned unchanged.
RunRecord PoolRuns(const std::vector<RunRecord>& runs);

/// Ratio of means mean(v) / mean(b) over paired seeds with a percentile-bootstrap interval
/// (paired resampling of seeds with dfsr::Rng). lo/hi are NaN for fewer than two pairs; value
/// is NaN without pairs or for a zero baseline mean.
struct RatioInterval {
  double value, lo, hi;
  std::size_t pairs;
};
RatioInterval BootstrapRatio(const std::vector<double>& v, const std::vector<double>& b,
                             int resamples, std::uint64_t seed);

}  // namespace dfsr::reports
