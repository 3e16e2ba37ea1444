#include "dfsr/reports/table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace dfsr::reports {
namespace {

bool IsLabel(const Table& t, std::size_t column) { return column < t.label_columns; }

std::string MarkdownCell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string LatexEscape(const std::string& s) {
  // Multi-byte symbols first, then one byte at a time.
  static const std::vector<std::pair<std::string, std::string>> kSymbols = {
      {"—", "---"},       {"–", "--"},     {"ρ", "$\\rho$"},
      {"×", "$\\times$"}, {"±", "$\\pm$"}, {"·", "$\\cdot$"}};
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    bool matched = false;
    for (const auto& [from, to] : kSymbols) {
      if (s.compare(i, from.size(), from) == 0) {
        out += to;
        i += from.size();
        matched = true;
        break;
      }
    }
    if (matched) continue;
    const char c = s[i++];
    switch (c) {
      case '&':
      case '%':
      case '$':
      case '#':
      case '_':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

std::string CsvCell(const std::string& s) {
  if (s == kNoValue) return "";
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::size_t DisplayWidth(const std::string& s) {
  return static_cast<std::size_t>(std::count_if(
      s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0U) != 0x80U; }));
}

std::string FormatNumber(const char* fmt, double v) {
  if (!std::isfinite(v)) return kNoValue;
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), fmt, v);
  return buf.data();
}

std::string FormatMs(double ms) {
  return FormatNumber(std::fabs(ms) >= 1.0 ? "%.3f" : "%#.4g", ms);
}

std::string FormatSeconds(double s) { return FormatNumber("%.4f", s); }

std::string RenderMarkdown(const Table& t) {
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& cells) {
    out << '|';
    for (const auto& c : cells) out << ' ' << MarkdownCell(c) << " |";
    out << '\n';
  };
  line(t.header);
  out << '|';
  for (std::size_t i = 0; i < t.header.size(); ++i) out << (IsLabel(t, i) ? "---|" : "---:|");
  out << '\n';
  for (const auto& row : t.rows) line(row);
  return out.str();
}

std::string RenderText(const Table& t) {
  std::ostringstream out;
  std::vector<std::size_t> width(t.header.size(), 0);
  for (std::size_t i = 0; i < t.header.size(); ++i) width[i] = DisplayWidth(t.header[i]);
  for (const auto& row : t.rows) {
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i) {
      width[i] = std::max(width[i], DisplayWidth(row[i]));
    }
  }
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size() && i < width.size(); ++i) {
      const std::string pad(width[i] - DisplayWidth(cells[i]), ' ');
      out << (i == 0 ? "" : "  ") << (IsLabel(t, i) ? cells[i] + pad : pad + cells[i]);
    }
    out << '\n';
  };
  line(t.header);
  std::size_t total = 0;
  for (std::size_t w : width) total += w;
  out << std::string(total + 2 * (width.size() - 1), '-') << '\n';
  for (const auto& row : t.rows) line(row);
  return out.str();
}

std::string RenderLatex(const Table& t) {
  std::ostringstream out;
  out << "\\begin{table}[htbp]\n\\centering\n\\small\n";
  if (!t.caption.empty()) out << "\\caption{" << LatexEscape(t.caption) << "}\n";
  if (!t.id.empty()) out << "\\label{tab:" << t.id << "}\n";
  out << "\\begin{tabular}{";
  for (std::size_t i = 0; i < t.header.size(); ++i) out << (IsLabel(t, i) ? 'l' : 'r');
  out << "}\n\\toprule\n";
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? " & " : "") << LatexEscape(cells[i]);
    out << " \\\\\n";
  };
  line(t.header);
  out << "\\midrule\n";
  for (const auto& row : t.rows) line(row);
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return out.str();
}

std::string RenderCsv(const Table& t) {
  const bool raw = !t.csv_header.empty();
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << CsvCell(cells[i]);
    out << '\n';
  };
  line(raw ? t.csv_header : t.header);
  for (const auto& row : raw ? t.csv_rows : t.rows) line(row);
  return out.str();
}

}  // namespace dfsr::reports
