// `dfsr report`: a results database (or a selection of its runs) to a report folder:
//   DIR/report.md    Markdown: every table and the plots (PNG) embedded
//   DIR/report.tex   LaTeX (booktabs): the same tables, plots included as PNG
//   DIR/csv/*.csv    one CSV per table
//   DIR/plots/*.png, *.svg   reports/plots/plot.py (python3-matplotlib), unless disabled
//   DIR/navigation/*.png     flights through their corridors before and after a replan
//                            (navigation_pictures.hpp), when the database holds snapshots
// `dfsr paper` writes its report with the same function, so both outputs are the same kind.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dfsr/reports/report_tables.hpp"
#include "dfsr/reports/run_record.hpp"

namespace dfsr::reports {

/// The runs of the database at `db_path` that satisfy `where`, an SQL expression over the
/// columns of the `runs` table (e.g. "scenario = 'cluster' AND seed < 3"; subqueries over the
/// other tables work: "id IN (SELECT run_id FROM run_parameters WHERE key='scale' AND
/// value='2')"). Empty = every run. The database is opened read-only and the expression may
/// hold no ';', so it cannot change anything. Throws dfsr::Error for a missing file, a file
/// that is not a dfsr results database, an invalid expression (with SQLite's message) or an
/// empty selection.
std::vector<RunRecord> SelectRuns(const std::string& db_path, const std::string& where);

struct ReportRequest {
  std::string db_path;
  std::string where;    ///< See SelectRuns.
  std::string out_dir;  ///< Created if missing.
  std::string title = "dfsr report";
  bool plots = true;  ///< Run reports/plots/plot.py.
  ReportTableOptions tables;
};

struct ReportResult {
  std::size_t runs = 0;
  std::size_t navigation_trials = 0;  ///< Navigation trials reported (every one stored).
  std::string markdown;               ///< Path of report.md.
  std::string latex;                  ///< Path of report.tex.
  std::vector<std::string> csv;       ///< Paths of the CSV files.
  std::vector<std::string> plots;     ///< Paths of the PNG files embedded.
  /// Paths of the navigation pictures (DIR/navigation/*.png, navigation_pictures.hpp).
  std::vector<std::string> navigation_pictures;
  std::string plot_message;  ///< Why there are no plots, if so.
};

/// Writes the report folder for the request. Plotting problems (no python3-matplotlib, a
/// failing script) are not errors: they give a message in the result and in report.md.
ReportResult WriteReport(const ReportRequest& request);

}  // namespace dfsr::reports
