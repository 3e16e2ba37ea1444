#include "dfsr/reports/paper_table.hpp"

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace dfsr::reports {
namespace {

constexpr const char* kNone = kNoValue;

EventStats Paper(std::size_t count, double total_s, double mean_ms) {
  EventStats e;
  e.count = count;
  e.total_s = total_s;
  e.mean_ms = mean_ms;
  return e;
}

std::string Count(std::size_t n) { return std::to_string(n); }

std::string CountOrNone(std::size_t n) { return n == 0 ? kNone : Count(n); }

enum class Style { kMarkdown, kText };

std::string Render(const Table& t, Style style) {
  return style == Style::kMarkdown ? RenderMarkdown(t) : RenderText(t);
}

std::string Code(const std::string& s, Style style) {
  return style == Style::kMarkdown ? "`" + s + "`" : s;
}

// ---- one run -----------------------------------------------------------------------------

std::string Section(const RunRecord& r, Style style) {
  const PaperFigures paper = PaperFiguresFor(r.scenario);
  std::ostringstream out;
  const std::string title = r.scenario + " (" + r.config + ")";
  if (style == Style::kMarkdown) {
    out << "## " << title << "\n\n";
  } else {
    out << title << '\n' << std::string(DisplayWidth(title), '=') << "\n\n";
  }
  out << "Map: " << (r.map_description.empty() ? kNone : r.map_description) << "; "
      << r.dynamic_obstacles << " dynamic obstacles; " << r.ticks << " ticks; seed " << r.seed
      << ".\n\n";

  out << Render(PaperEventTable(r), style) << '\n';
  if (paper.decomposition.count > 0) {
    out << "Paper event counts: " << paper.decomposition.count << " decompositions ("
        << FormatNumber("%g", paper.decomposition.total_s) << " s), " << paper.restoration.count
        << " restorations (" << FormatNumber("%g", paper.restoration.total_s) << " s), "
        << paper.graph_update.count << " graph updates ("
        << FormatNumber("%g", paper.graph_update.total_s) << " s).\n\n";
  }

  out << Render(PaperMapTable(r), style) << '\n';
  out << "Seeds tried " << r.roadmap.samples << " (rejected " << r.roadmap.rejected
      << "); initial graph " << FormatNumber("%.3f", r.roadmap.graph_build_s) << " s; whole run "
      << FormatNumber("%.2f", r.wall_s) << " s.\n\n";

  out << ChecksLine(r.checks, r.parameters.count("inexact_query") == 0) << "\n\n";

  out << "Variants:" << (r.variants.empty() ? " (defaults)\n" : "\n");
  if (style == Style::kMarkdown && !r.variants.empty()) out << '\n';
  for (const auto& [seam, spec] : r.variants) {
    out << (style == Style::kMarkdown ? "- " : "  ") << seam << ": " << Code(spec, style) << '\n';
  }
  out << '\n';

  const RunContext& c = r.context;
  std::string footer = "commit " + Code(c.commit, style) + ", " + c.compiler + ", flags " +
                       Code(c.flags, style) + ", CPU " + c.cpu + ", " + std::to_string(c.threads) +
                       " threads, " + c.date;
  // The run's environment as its parameters record it (bench::RunConfig).
  if (r.parameters.count("cpu_clock") > 0) footer += ", timed by CPU time";
  if (const auto it = r.parameters.find("prefault_mib"); it != r.parameters.end())
    footer += it->second == "0" ? ", real-time memory off"
              : r.parameters.count("prefault_applied") > 0
                  ? ", real-time memory not applied (not glibc's allocator)"
                  : ", real-time memory: " + it->second + " MiB pre-faulted";
  if (r.host_probe.version > 0)  // How fast the host was around the events (host_probe.hpp).
    footer += ", " + r.host_probe.Describe();
  out << (style == Style::kMarkdown ? "_" + footer + "_" : footer) << '\n';
  return out.str();
}

std::string Document(const std::vector<RunRecord>& runs, Style style) {
  if (runs.empty()) return "No runs.\n";
  std::string out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i > 0) out += '\n';
    out += Section(runs[i], style);
  }
  return out;
}

}  // namespace

std::string ChecksLine(const Checks& c, bool exact_query) {
  std::ostringstream out;
  out << "Checks: " << c.checked_events << " events checked, safety violations "
      << c.safety_violations;
  if (!exact_query)
    out << " (" << c.known_misses << " known misses of the inexact query, "
        << c.unexplained_violations() << " unexplained)";
  out << ", graph mismatches " << c.graph_mismatches << ", restore mismatches "
      << c.restore_mismatches << " — ";
  if (!c.ok() && c.passed())
    out << "graph and restoration OK; every safety violation is a checked miss of the inexact "
           "query";
  else
    out << (c.ok() ? "OK" : "FAILED");
  return out.str();
}

PaperFigures PaperFiguresFor(const std::string& name) {
  // The paper-scale variants stand for the same two maps of the paper.
  const std::string scenario = name == "cluster_paper"  ? "cluster"
                               : name == "sparse_paper" ? "sparse"
                                                        : name;
  PaperFigures f;
  if (scenario == "cluster") {
    f.polytopes = 2613;
    f.edges = 37753;
    f.decomposition = Paper(853, 2.375, 2.784);
    f.restoration = Paper(809, 0.390, 0.482);
    f.graph_update = Paper(801, 20.039, 25.017);
  } else if (scenario == "sparse") {
    f.polytopes = 651;
    f.edges = 5468;
    f.decomposition = Paper(1140, 3.166, 2.777);
    f.restoration = Paper(1527, 0.55458, 0.3632);
    f.graph_update = Paper(1115, 18.763, 16.823);
  } else if (scenario == "real" || scenario == "real-world") {
    // The paper reports no polytope or edge counts for its real-world map.
    f.decomposition = Paper(1070, 1.6806, 1.569);
    f.restoration = Paper(1069, 0.151254, 0.1414);
    f.graph_update = Paper(1070, 3.735, 3.491);
  }
  return f;
}

Table PaperEventTable(const RunRecord& r) {
  const PaperFigures paper = PaperFiguresFor(r.scenario);
  Table t;
  t.header = {"Event",    "Times",    "Total Time (s)", "Average (ms)",      "Median (ms)",
              "p95 (ms)", "Max (ms)", "Paper avg (ms)", "Ratio (ours/paper)"};
  auto row = [&](const char* name, const EventStats& ours, const EventStats& theirs) {
    const bool comparable = ours.count > 0 && theirs.mean_ms > 0.0;
    t.rows.push_back({name, Count(ours.count), FormatSeconds(ours.total_s), FormatMs(ours.mean_ms),
                      FormatMs(ours.median_ms), FormatMs(ours.p95_ms), FormatMs(ours.max_ms),
                      theirs.mean_ms > 0.0 ? FormatNumber("%g", theirs.mean_ms) : kNone,
                      comparable ? FormatNumber("%.2f", ours.mean_ms / theirs.mean_ms) : kNone});
  };
  row("Decomposition", r.decomposition, paper.decomposition);
  row("Restoration", r.restoration, paper.restoration);
  row("Graph Update", r.graph_update, paper.graph_update);
  return t;
}

Table PaperMapTable(const RunRecord& r) {
  const PaperFigures paper = PaperFiguresFor(r.scenario);
  Table t;
  t.label_columns = 0;
  t.header = {"Polytopes",       "Edges",      "Coverage ρ", "Polyhedronization (s)",
              "Paper polytopes", "Paper edges"};
  t.rows.push_back({Count(r.roadmap.polytopes), Count(r.roadmap.edges),
                    FormatNumber("%.4f", r.roadmap.coverage),
                    FormatNumber("%.2f", r.roadmap.build_s), CountOrNone(paper.polytopes),
                    CountOrNone(paper.edges)});
  return t;
}

std::string PaperMarkdown(const std::vector<RunRecord>& runs) {
  return Document(runs, Style::kMarkdown);
}

std::string PaperText(const std::vector<RunRecord>& runs) { return Document(runs, Style::kText); }

}  // namespace dfsr::reports
