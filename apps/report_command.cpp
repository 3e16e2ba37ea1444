// `dfsr report DB`: the report of a results database (reports/include/dfsr/reports/report.hpp),
// also written by `dfsr paper` for its own database.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dfsr/bench/scenario_runner.hpp"
#include "dfsr/geometry/types.hpp"
#include "dfsr/reports/report.hpp"
#include "dfsr/variants/seams.hpp"

namespace dfsr::apps {
namespace {

/// Canonical spec of a baseline and its seam's record name (RunRecord::variants keys). SEAM=
/// may be a seam's record name or matrix key; without it the seam is the one whose registry
/// knows the name.
std::pair<std::string, std::string> CanonicalBaseline(const std::string& text) {
  std::string seam;
  std::string spec = text;
  const auto eq = text.find('=');
  const auto paren = text.find('(');
  if (eq != std::string::npos && (paren == std::string::npos || eq < paren)) {
    seam = text.substr(0, eq);
    spec = text.substr(eq + 1);
  }
  const std::string name = spec.substr(0, spec.find('('));
  std::optional<variants::Seam> found;
  std::string seams;
  for (const variants::SeamInfo& info : variants::Seams()) {
    seams += (seams.empty() ? "" : ", ") + std::string(info.record);
    const auto names = variants::VariantNames(info.seam);
    const bool known = std::find(names.begin(), names.end(), name) != names.end();
    if (seam.empty() ? known : seam == info.record || seam == info.key) found = info.seam;
  }
  if (!found && seam.empty())
    throw Error("--baseline: '" + text + "' is no variant of any seam; see dfsr list-variants");
  if (!found) throw Error("--baseline: unknown seam '" + seam + "'; seams: " + seams);
  return {variants::InfoOf(*found).record, variants::CanonicalSpec(*found, spec)};
}

/// dfsr's default variants (the named `default` configuration): the comparison's default
/// baselines.
std::map<std::string, std::string> DefaultBaselines() {
  return bench::DefaultVariants().ToRecordMap();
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
            << r.csv.size() << " CSV files, " << r.plots.size() << " plots, "
            << r.navigation_pictures.size() << " navigation pictures" << std::endl;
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
                  "table and one column per seam (its matrix key: seed_generator, stabbing, "
                  "...), e.g. \"scenario = 'cluster' AND stabbing LIKE 'brute%'\"; no ';'")
      ->type_name("SQL-EXPR");
  cmd->add_option("--baseline", a->baselines,
                  "the baseline of a seam's comparison: a variant spec (its seam follows from "
                  "its name, e.g. rebuild, segment_tree(leaf=16)) or SEAM=SPEC; repeatable; "
                  "default: dfsr's default variant of each seam")
      ->type_name("SPEC");
  cmd->add_option("--reference", a->request.tables.reference_config,
                  "the reference configuration label of the table \"what each idea buys\" "
                  "(speed-ups over it with bootstrap intervals over seeds); the table appears "
                  "when the selection holds runs of it and of another label")
      ->type_name("CONFIG")
      ->capture_default_str();
  cmd->add_option("--out", a->request.out_dir,
                  "output folder; default: the database's folder /report")
      ->type_name("DIR");
  cmd->add_option("--title", a->request.title, "the report's title")
      ->type_name("TEXT")
      ->capture_default_str();
  cmd->add_flag_callback(
      "--no-plots", [a] { a->request.plots = false; },
      "no plots (they need python3-matplotlib); the navigation pictures are still drawn");
  return {cmd, [a] {
            ReportDatabase(a->request, a->baselines);
            return 0;
          }};
}

}  // namespace dfsr::apps
