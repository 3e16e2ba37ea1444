// The paper's timing tables (DESIGN.md section 9) with the paper's own figures beside ours.
#pragma once

#include <string>
#include <vector>

#include "dfsr/reports/run_record.hpp"
#include "dfsr/reports/table.hpp"

namespace dfsr::reports {

/// The paper's figures (DESIGN.md section 10) for "cluster" or "cluster_paper", "sparse" or
/// "sparse_paper", or "real" (the real-world row; "real-world" is accepted too). Any other scenario
/// gets all zeros, which the tables print as "—" (not reported).
PaperFigures PaperFiguresFor(const std::string& scenario);

/// The event table of one run: Decomposition, Restoration, Graph Update × Times, Total,
/// Average, Median, p95, Max, the paper's average and the ratio ours/paper.
Table PaperEventTable(const RunRecord& r);

/// The map statistics of one run beside the paper's polytope and edge counts.
Table PaperMapTable(const RunRecord& r);

/// "Checks: N events checked, safety violations …, … — OK" (or FAILED).
/// With an inexact stabbing query (exact_query false) the safety violations are split into the
/// query's known misses (checked claims) and unexplained ones; a run whose only violations
/// are known misses is reported as such rather than as FAILED.
std::string ChecksLine(const Checks& c, bool exact_query = true);

/// Per run: a "## <scenario> (<config>)" heading, the event table (Decomposition,
/// Restoration, Graph Update × Times, Total, Average, Median, p95, Max, paper average, ratio),
/// the map statistics table with the paper's polytope and edge counts, the checks line, the
/// variants and a context footer.
std::string PaperMarkdown(const std::vector<RunRecord>& runs);

/// The same content for a terminal: aligned plain-text columns.
std::string PaperText(const std::vector<RunRecord>& runs);

}  // namespace dfsr::reports
