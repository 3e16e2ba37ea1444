// A table of formatted cells and its renderings: Markdown, aligned text, LaTeX (booktabs) and
// CSV. The paper's tables and the report's tables are built as Tables, so every output format
// shows the same cells.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dfsr::reports {

/// The cell of a value that is absent or not reported.
inline constexpr const char* kNoValue = "—";

/// Display width in code points (cells hold "ρ" and "—", which are multi-byte UTF-8).
std::size_t DisplayWidth(const std::string& s);

/// printf-formatted number; "—" for NaN or infinity.
std::string FormatNumber(const char* fmt, double v);

/// Milliseconds: three decimals from 1 ms up, four significant digits below, so that
/// sub-millisecond restorations (the paper's 0.1414 ms) keep their precision.
std::string FormatMs(double ms);

/// Seconds with four decimals (restoration totals are fractions of a second).
std::string FormatSeconds(double s);

struct Table {
  std::string id;       ///< File stem of its CSV and LaTeX label (letters, digits, '_').
  std::string caption;  ///< One line; empty for none.
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Leading columns that are labels (left-aligned); the others are numbers (right-aligned).
  std::size_t label_columns = 1;
  /// Optional machine-readable form for CSV (e.g. an interval split into two columns); when
  /// csv_header is empty, CSV has the displayed cells.
  std::vector<std::string> csv_header;
  std::vector<std::vector<std::string>> csv_rows;
};

/// GitHub Markdown; '|' in cells is escaped.
std::string RenderMarkdown(const Table& t);

/// Plain text with aligned columns (widths in UTF-8 code points) and a dashed rule.
std::string RenderText(const Table& t);

/// Text with LaTeX's special characters escaped and "—", "ρ", "×", "±" in their LaTeX forms.
std::string LatexEscape(const std::string& s);

/// A booktabs `table` float (\toprule, \midrule, \bottomrule) with caption and label; LaTeX's
/// special characters are escaped and "—", "ρ", "×", "±" become their LaTeX forms.
std::string RenderLatex(const Table& t);

/// RFC 4180 CSV (quoted when needed, CRLF-free: '\n' line ends); "—" (no value) is empty.
std::string RenderCsv(const Table& t);

}  // namespace dfsr::reports
