#include "dfsr/reports/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/navigation_pictures.hpp"
#include "dfsr/reports/navigation_report.hpp"
#include "dfsr/reports/quantile.hpp"
#include "dfsr/reports/report_plots.hpp"
#include "dfsr/reports/results_db.hpp"
#include "dfsr/reports/table.hpp"

namespace fs = std::filesystem;

namespace dfsr::reports {
namespace {

std::string Relative(const fs::path& p, const fs::path& base) {
  return fs::relative(p, base).generic_string();
}

void WriteFile(const fs::path& path, const std::string& text) {
  WriteFileAtomically(path.string(), text);
}

/// The distinct build and machine contexts of the runs, one line each, with the range of the
/// host probe's times in that context's runs (before and after the events, per version): how
/// much the host's speed moved while they ran.
std::vector<std::string> ContextLines(const std::vector<RunRecord>& runs) {
  using Context = std::tuple<std::string, std::string, std::string, std::string, std::string>;
  std::map<Context, std::map<int, std::vector<double>>> seen;  // Context -> version -> ms.
  for (const RunRecord& r : runs) {
    const RunContext& c = r.context;
    auto& probes = seen[{c.commit, c.compiler, c.flags, c.cpu, c.host}];
    if (r.host_probe.version > 0)
      for (double ms : {r.host_probe.before_ms, r.host_probe.after_ms})
        if (std::isfinite(ms)) probes[r.host_probe.version].push_back(ms);
  }
  std::vector<std::string> lines;
  for (auto& [context, probes] : seen) {
    const auto& [commit, compiler, flags, cpu, host] = context;
    std::ostringstream line;
    line << "commit `" << commit << "`, " << compiler << ", flags `" << flags << "`, CPU " << cpu
         << ", host " << host;
    for (auto& [version, ms] : probes) {
      if (ms.empty()) continue;
      std::sort(ms.begin(), ms.end());
      line << "; host probe v" << version << " " << FormatNumber("%.2f", ms.front()) << "-"
           << FormatNumber("%.2f", ms.back()) << " ms, median "
           << FormatNumber("%.2f", Quantile(ms, 0.5)) << " (" << ms.size() << " probes)";
    }
    lines.push_back(line.str());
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

namespace {

/// The stored runs SelectRuns selects (with their cells), in the database's order.
std::vector<StoredRun> SelectStoredRuns(const std::string& db_path, const std::string& where) {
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
  const std::set<std::string> keys = db.CellKeysWhere(where);
  std::vector<StoredRun> runs;
  for (const StoredRun& s : all)
    if (keys.count(s.cell_key) > 0) runs.push_back(s);
  if (runs.empty())
    throw Error("report: no run of " + db_path + " matches --where '" + where + "' (" +
                std::to_string(all.size()) + " runs in the database)");
  return runs;
}

/// Configuration labels in their matrix's order (by cell index; single runs, index -1, after
/// the matrix cells in storage order): a matrix lists its configurations as the experiment
/// reads them (an ablation's steps), which alphabetical order would scramble.
std::vector<std::string> MatrixConfigOrder(std::vector<StoredRun> runs) {
  std::stable_sort(runs.begin(), runs.end(), [](const StoredRun& a, const StoredRun& b) {
    const auto index = [](const StoredRun& r) {
      return r.cell_index < 0 ? std::numeric_limits<long long>::max() : r.cell_index;
    };
    return index(a) < index(b);
  });
  std::vector<std::string> order;
  for (const StoredRun& r : runs)
    if (std::find(order.begin(), order.end(), r.record.config) == order.end())
      order.push_back(r.record.config);
  return order;
}

}  // namespace

std::vector<RunRecord> SelectRuns(const std::string& db_path, const std::string& where) {
  std::vector<RunRecord> runs;
  for (StoredRun& s : SelectStoredRuns(db_path, where)) runs.push_back(std::move(s.record));
  return runs;
}

ReportResult WriteReport(const ReportRequest& request) {
  ReportResult result;
  // Navigation trials (dfsr navigate) are reported whole; a database that holds only them has
  // no runs to select.
  std::vector<NavigationTrialRecord> navigation;
  bool has_runs = true;
  {
    std::error_code ec;
    if (fs::is_regular_file(request.db_path, ec)) {
      ResultsDbOptions o;
      o.read_only = true;
      const ResultsDb db(request.db_path, o);
      navigation = db.ReadNavigation();
      has_runs = !db.CellKeys().empty();
    }
  }
  std::vector<StoredRun> stored;
  if (has_runs || navigation.empty()) stored = SelectStoredRuns(request.db_path, request.where);
  std::vector<RunRecord> runs;
  for (const StoredRun& s : stored) runs.push_back(s.record);
  result.runs = runs.size();
  result.navigation_trials = navigation.size();
  ReportTableOptions tables = request.tables;
  if (tables.config_order.empty()) tables.config_order = MatrixConfigOrder(stored);
  std::vector<ReportSection> sections;
  if (!runs.empty()) sections = BuildReportTables(runs, tables);
  if (!navigation.empty()) sections.push_back(NavigationSection(navigation));

  const fs::path out(request.out_dir);
  fs::create_directories(out / "csv");
  PlotRun plots;
  if (request.plots && !runs.empty()) {
    plots = RunPlots(request.db_path, request.where, (out / "plots").string());
  } else {
    plots.message =
        request.plots ? "no plots: the database holds no runs" : "plots disabled (--no-plots)";
  }

  std::ostringstream md;
  std::ostringstream tex;
  md << "# " << request.title << "\n\n";
  md << "Database `" << request.db_path << "`: " << runs.size() << " runs"
     << (request.where.empty() ? "" : " where `" + request.where + "`") << ", " << navigation.size()
     << " navigation trials.\n\n";
  std::vector<RunRecord> contexts = runs;
  for (const NavigationTrialRecord& n : navigation)
    contexts.push_back({}), contexts.back().context = n.context;
  for (const std::string& line : ContextLines(contexts)) md << "- " << line << "\n";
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

  const std::vector<NavigationPicture> pictures =
      WriteNavigationPictures(navigation, (out / "navigation").string());
  if (!pictures.empty()) {
    md << "## Navigation pictures\n\n";
    tex << "\\subsection*{Navigation pictures}\n";
    for (const NavigationPicture& p : pictures) {
      result.navigation_pictures.push_back(p.path);
      const std::string rel = Relative(p.path, out);
      md << "![" << MarkdownText(fs::path(p.path).stem().string()) << "](" << rel << ")\n\n"
         << MarkdownText(p.caption) << "\n\n";
      tex << "\\begin{figure}[htbp]\n\\centering\n\\includegraphics[width=0.9\\linewidth]{" << rel
          << "}\n\\caption{" << LatexEscape(p.caption) << "}\n\\end{figure}\n";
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
