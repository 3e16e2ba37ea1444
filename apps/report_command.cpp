// `dfsr report DB [--where SQL-EXPR] [--baseline SPEC]... [--out DIR] [--no-plots]`: the
// report of a results database (reports/include/dfsr/reports/report.hpp).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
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

constexpr const char* kReportUsage = R"(Usage: dfsr report DB [options]

Writes DIR/report.md (tables and plots), DIR/report.tex (LaTeX, booktabs), DIR/csv/*.csv and
DIR/plots/*.{png,svg} from a results database.

Options:
  --where SQL-EXPR   only the runs satisfying an SQL expression over the columns of the runs
                     table and one column per seam (its matrix key: seed_generator, stabbing,
                     ...), e.g. "scenario = 'cluster' AND stabbing LIKE 'brute%'"; no ';'
  --baseline SPEC    the baseline of a seam's comparison: a variant spec (its seam follows
                     from its name, e.g. rebuild, segment_tree(leaf=16)) or SEAM=SPEC;
                     repeatable; default dfsr's default variant of each seam
  --out DIR          output folder (default: the database's folder /report)
  --title TEXT       the report's title (default "dfsr report")
  --no-plots         tables only (plots need python3-matplotlib)
)";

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

int ReportCommand(const std::vector<std::string>& args) {
  reports::ReportRequest req;
  req.tables.default_baseline = DefaultBaselines();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw Error("report: " + flag + ": needs a value");
      return args[++i];
    };
    if (flag == "--help" || flag == "-h") {
      std::cout << kReportUsage;
      return 0;
    }
    if (flag == "--where") {
      req.where = value();
    } else if (flag == "--baseline") {
      const auto [seam, spec] = CanonicalBaseline(value());
      req.tables.baseline[seam] = spec;
    } else if (flag == "--out") {
      req.out_dir = value();
    } else if (flag == "--title") {
      req.title = value();
    } else if (flag == "--no-plots") {
      req.plots = false;
    } else if (!flag.empty() && flag[0] == '-') {
      throw Error("report: unknown option '" + flag + "'; see dfsr report --help");
    } else if (req.db_path.empty()) {
      req.db_path = flag;
    } else {
      throw Error("report: one database expected, got '" + req.db_path + "' and '" + flag + "'");
    }
  }
  if (req.db_path.empty()) throw Error("report: no database given; usage: dfsr report DB");
  if (req.out_dir.empty())
    req.out_dir = (std::filesystem::path(req.db_path).parent_path() / "report").string();
  const reports::ReportResult r = reports::WriteReport(req);
  std::cerr << "[dfsr] report of " << r.runs << " runs: " << r.markdown << ", " << r.latex << ", "
            << r.csv.size() << " CSV files, " << r.plots.size() << " plots" << std::endl;
  if (!r.plot_message.empty()) std::cerr << "[dfsr] " << r.plot_message << std::endl;
  return 0;
}

}  // namespace dfsr::apps
