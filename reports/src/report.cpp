#include "dfsr/reports/report.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "dfsr/reports/report_plots.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/table.hpp"
#include "dfsr/geometry/types.hpp"

namespace fs = std::filesystem;

namespace dfsr::reports {
namespace {

/// cell_key of every run satisfying `where` (a separate read-only connection: the selection
/// is the one thing ResultsDb does not offer).
std::set<std::string> SelectedCellKeys(const std::string& db_path, const std::string& where) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw Error("report: cannot open " + db_path + ": " + msg);
  }
  // The newlines keep a trailing "--" comment in the expression from eating the parenthesis.
  const std::string sql =
      "SELECT cell_key FROM runs WHERE (\n" + (where.empty() ? "1" : where) + "\n)";
  sqlite3_stmt* stmt = nullptr;
  const char* tail = nullptr;
  const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, &tail);
  if (rc != SQLITE_OK || stmt == nullptr) {
    const std::string msg = sqlite3_errmsg(db);
    sqlite3_close(db);
    throw Error("report: --where '" + where +
                "' is not a valid SQL expression over the runs "
                "table: " +
                msg);
  }
  const bool one_statement =
      tail == nullptr || std::string(tail).find_first_not_of(" \t\r\n") == std::string::npos;
  if (!one_statement || sqlite3_stmt_readonly(stmt) == 0) {
    sqlite3_finalize(stmt);
    sqlite3_close(db);
    throw Error("report: --where must be one read-only SQL expression");
  }
  std::set<std::string> keys;
  int step = 0;
  while ((step = sqlite3_step(stmt)) == SQLITE_ROW) {
    const auto* text = sqlite3_column_text(stmt, 0);
    if (text != nullptr) keys.insert(reinterpret_cast<const char*>(text));
  }
  const std::string msg = sqlite3_errmsg(db);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  if (step != SQLITE_DONE) throw Error("report: --where '" + where + "': " + msg);
  return keys;
}

std::string Relative(const fs::path& p, const fs::path& base) {
  return fs::relative(p, base).generic_string();
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw Error("report: cannot write " + path.string());
}

/// The distinct build and machine contexts of the runs, one line each.
std::vector<std::string> ContextLines(const std::vector<RunRecord>& runs) {
  std::set<std::tuple<std::string, std::string, std::string, std::string, std::string>> seen;
  for (const RunRecord& r : runs) {
    const RunContext& c = r.context;
    seen.emplace(c.commit, c.compiler, c.flags, c.cpu, c.host);
  }
  std::vector<std::string> lines;
  for (const auto& [commit, compiler, flags, cpu, host] : seen) {
    lines.push_back("commit `" + commit + "`, " + compiler + ", flags `" + flags + "`, CPU " + cpu +
                    ", host " + host);
  }
  return lines;
}

std::string MarkdownText(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '*' || c == '_' || c == '`' || c == '[' || c == ']' || c == '<' || c == '>')
      out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::vector<RunRecord> SelectRuns(const std::string& db_path, const std::string& where) {
  if (where.find(';') != std::string::npos)
    throw Error(
        "report: --where must be one SQL expression over the runs table; ';' is not "
        "allowed");
  std::error_code ec;
  if (!fs::is_regular_file(db_path, ec)) throw Error("report: no such database file: " + db_path);
  ResultsDbOptions o;
  o.read_only = true;
  const ResultsDb db(db_path, o);  // Checks that it is a dfsr results database.
  const std::vector<StoredRun> all = db.ReadRuns();
  if (all.empty()) throw Error("report: " + db_path + " holds no runs");
  const std::set<std::string> keys = SelectedCellKeys(db_path, where);
  std::vector<RunRecord> runs;
  for (const StoredRun& s : all)
    if (keys.count(s.cell_key) > 0) runs.push_back(s.record);
  if (runs.empty())
    throw Error("report: no run of " + db_path + " matches --where '" + where + "' (" +
                std::to_string(all.size()) + " runs in the database)");
  return runs;
}

ReportResult WriteReport(const ReportRequest& request) {
  ReportResult result;
  const std::vector<RunRecord> runs = SelectRuns(request.db_path, request.where);
  result.runs = runs.size();
  const std::vector<ReportSection> sections = BuildReportTables(runs, request.tables);

  const fs::path out(request.out_dir);
  fs::create_directories(out / "csv");
  PlotRun plots;
  if (request.plots) {
    plots = RunPlots(request.db_path, request.where, (out / "plots").string());
  } else {
    plots.message = "plots disabled (--no-plots)";
  }

  std::ostringstream md;
  std::ostringstream tex;
  md << "# " << request.title << "\n\n";
  md << "Database `" << request.db_path << "`: " << runs.size() << " runs"
     << (request.where.empty() ? "" : " where `" + request.where + "`") << ".\n\n";
  for (const std::string& line : ContextLines(runs)) md << "- " << line << "\n";
  md << "\n";
  tex << "% Generated by dfsr report from " << request.db_path << ".\n"
      << "\\documentclass{article}\n\\usepackage[utf8]{inputenc}\n\\usepackage{booktabs}\n"
      << "\\usepackage{graphicx}\n\\usepackage[landscape,margin=1.5cm]{geometry}\n"
      << "\\begin{document}\n\\section*{" << LatexEscape(request.title) << "}\n"
      << LatexEscape(std::to_string(runs.size()) + " runs" +
                     (request.where.empty() ? "" : " where " + request.where))
      << ".\n\n";

  std::set<std::string> ids;
  for (const ReportSection& s : sections) {
    md << "## " << s.title << "\n\n";
    tex << "\\subsection*{" << LatexEscape(s.title) << "}\n";
    for (const std::string& p : s.paragraphs) {
      md << MarkdownText(p) << "\n\n";
      tex << LatexEscape(p) << "\n\n";
    }
    for (std::size_t ti = 0; ti < s.tables.size(); ++ti) {
      const Table& t = s.tables[ti];
      const std::string note = ti < s.notes.size() ? s.notes[ti] : "";
      std::string id = t.id.empty() ? "table" : t.id;
      for (int k = 2; !ids.insert(id).second; ++k) id = t.id + "_" + std::to_string(k);
      const fs::path csv = out / "csv" / (id + ".csv");
      WriteFile(csv, RenderCsv(t));
      result.csv.push_back(csv.string());
      Table labelled = t;
      labelled.id = id;
      md << "**" << MarkdownText(t.caption) << "** ([CSV](" << Relative(csv, out) << "))\n\n"
         << RenderMarkdown(t) << "\n";
      tex << RenderLatex(labelled) << "\n";
      if (!note.empty()) {
        md << MarkdownText(note) << "\n\n";
        tex << LatexEscape(note) << "\n\n";
      }
    }
  }

  md << "## Plots\n\n";
  tex << "\\subsection*{Plots}\n";
  if (plots.ok && plots.plots.empty())
    plots.message = "no plots: the selection has nothing to plot";
  if (!plots.message.empty()) {
    result.plot_message = plots.message;
    md << MarkdownText(plots.message) << "\n";
    tex << LatexEscape(plots.message) << "\n";
  }
  for (const Plot& p : plots.plots) {
    const fs::path png = out / "plots" / (p.name + ".png");
    const fs::path svg = out / "plots" / (p.name + ".svg");
    result.plots.push_back(png.string());
    md << "### " << MarkdownText(p.caption) << "\n\n![" << MarkdownText(p.caption) << "]("
       << Relative(png, out) << ")\n\n[SVG](" << Relative(svg, out) << ")\n\n";
    tex << "\\begin{figure}[htbp]\n\\centering\n\\includegraphics[width=0.9\\linewidth]{"
        << Relative(png, out) << "}\n\\caption{" << LatexEscape(p.caption) << "}\n\\end{figure}\n";
  }
  tex << "\\end{document}\n";

  result.markdown = (out / "report.md").string();
  result.latex = (out / "report.tex").string();
  WriteFile(result.markdown, md.str());
  WriteFile(result.latex, tex.str());
  return result;
}

}  // namespace dfsr::reports
