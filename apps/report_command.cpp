// `dfsr report DB`: the report of a results database (reports/include/dfsr/reports/report.hpp),
// also written by `dfsr paper` for its own database.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/report.hpp"
#include "dfsr/variants/registry.hpp"

namespace dfsr::apps {
namespace {

/// Canonical spec of a baseline and its seam (RunRecord::variants keys).
std::pair<std::string, std::string> CanonicalBaseline(const std::string& text) {
  variants::RegisterBuiltinVariants();
  std::string seam;
  std::string spec = text;
  const auto eq = text.find('=');
  const auto paren = text.find('(');
  if (eq != std::string::npos && (paren == std::string::npos || eq < paren)) {
    seam = text.substr(0, eq);
    spec = text.substr(eq + 1);
    if (seam == "seed_generator") seam = "seed";
  }
  const std::string name = spec.substr(0, spec.find('('));
  auto known = [&](const auto& registry) {
    const auto names = registry.names();
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  const std::vector<std::pair<std::string, bool>> seams = {
      {"seed", known(variants::SeedGenerators())},
      {"redundancy", known(variants::RedundancyChecks())},
      {"stabbing", known(variants::StabbingIndexes())},
      {"graph_update", known(variants::GraphUpdaters())}};
  if (seam.empty()) {
    for (const auto& [s, k] : seams)
      if (k) seam = s;
    if (seam.empty())
      throw Error("--baseline: '" + text + "' is no variant of any seam; see dfsr list-variants");
  }
  if (seam == "seed") return {seam, variants::SeedGenerators().Canonical(spec)};
  if (seam == "redundancy") return {seam, variants::RedundancyChecks().Canonical(spec)};
  if (seam == "stabbing") return {seam, variants::StabbingIndexes().Canonical(spec)};
  if (seam == "graph_update") return {seam, variants::GraphUpdaters().Canonical(spec)};
  throw Error("--baseline: unknown seam '" + seam +
              "'; seams: seed, redundancy, stabbing, graph_update");
}

/// dfsr's default variants (bench::RunConfig), canonical: the comparison's default baselines.
std::map<std::string, std::string> DefaultBaselines() {
  variants::RegisterBuiltinVariants();
  const bench::RunConfig d;
  return {{"seed", variants::SeedGenerators().Canonical(d.seed_generator)},
          {"redundancy", variants::RedundancyChecks().Canonical(d.redundancy)},
          {"stabbing", variants::StabbingIndexes().Canonical(d.stabbing)},
          {"graph_update", variants::GraphUpdaters().Canonical(d.graph_update)}};
}

}  // namespace

void ReportDatabase(reports::ReportRequest request, const std::vector<std::string>& baselines) {
  request.tables.default_baseline = DefaultBaselines();
  for (const std::string& text : baselines) {
    const auto [seam, spec] = CanonicalBaseline(text);
    request.tables.baseline[seam] = spec;
  }
  if (request.out_dir.empty())
    request.out_dir = (std::filesystem::path(request.db_path).parent_path() / "report").string();
  const reports::ReportResult r = reports::WriteReport(request);
  std::cerr << "[dfsr] report of " << r.runs << " runs: " << r.markdown << ", " << r.latex << ", "
            << r.csv.size() << " CSV files, " << r.plots.size() << " plots" << std::endl;
  if (!r.plot_message.empty()) std::cerr << "[dfsr] " << r.plot_message << std::endl;
}

Command AddReportCommand(CLI::App& dfsr) {
  struct State {
    reports::ReportRequest request;
    std::vector<std::string> baselines;
  };
  auto a = std::make_shared<State>();
  CLI::App* cmd = dfsr.add_subcommand(
      "report", "tables (Markdown, LaTeX, CSV) and plots of a results database");
  cmd->footer(
      "Writes DIR/report.md (tables and plots), DIR/report.tex (LaTeX, booktabs), DIR/csv/*.csv "
      "and DIR/plots/*.{png,svg}.");
  cmd->add_option("DB", a->request.db_path, "the results database")->required();
  cmd->add_option("--where", a->request.where,
                  "only the runs satisfying an SQL expression over the columns of the runs "
                  "table, e.g. \"scenario = 'cluster' AND seed <= 3\"; no ';'")
      ->type_name("SQL-EXPR");
  cmd->add_option("--baseline", a->baselines,
                  "the baseline of a seam's comparison: a variant spec (its seam follows from "
                  "its name, e.g. rebuild, segment_tree(leaf=16)) or SEAM=SPEC; repeatable; "
                  "default: dfsr's default variant of each seam")
      ->type_name("SPEC");
  cmd->add_option("--out", a->request.out_dir,
                  "output folder; default: the database's folder /report")
      ->type_name("DIR");
  cmd->add_option("--title", a->request.title, "the report's title")
      ->type_name("TEXT")
      ->capture_default_str();
  cmd->add_flag_callback(
      "--no-plots", [a] { a->request.plots = false; },
      "tables only (plots need python3-matplotlib)");
  return {cmd, [a] {
            ReportDatabase(a->request, a->baselines);
            return 0;
          }};
}

}  // namespace dfsr::apps
