// The subcommands of `dfsr`. Each Add...Command adds its subcommand to the `dfsr` app, with
// options bound to state that the returned Command's `run` owns; main() parses the command
// line and calls the chosen command's `run`. Errors are dfsr::Error (runtime) or CLI::Error
// (usage).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "dfsr/reports/report.hpp"

namespace dfsr::apps {

/// A subcommand: its CLI11 app and what it does once its options are parsed (the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// `dfsr paper`: the paper's timing tables on the built-in scenarios (apps/scenario_commands.cpp).
Command AddPaperCommand(CLI::App& dfsr);
/// `dfsr run --scenario NAME`: one scenario.
Command AddRunCommand(CLI::App& dfsr);
/// `dfsr compare-seeds`: every seed generator on the same seeds.
Command AddCompareSeedsCommand(CLI::App& dfsr);

/// `dfsr roadmap --map FILE --out ROADMAP`: a map's static roadmap, its statistics and file
/// (apps/roadmap_command.cpp).
Command AddRoadmapCommand(CLI::App& dfsr);
/// `dfsr render --map FILE --figure NAME --out X.png|DIR|X.html`: figures of a map's static
/// roadmap and the HTML viewer (apps/render_command.cpp).
Command AddRenderCommand(CLI::App& dfsr);

/// `dfsr bench MATRIX`: runs the cells of a benchmark matrix into a results database
/// (bench/configs/README.md; apps/bench_command.cpp).
Command AddBenchCommand(CLI::App& dfsr);
/// `dfsr merge OUT.db IN...`: merges shard databases and results.jsonl files into one.
Command AddMergeCommand(CLI::App& dfsr);

/// `dfsr navigate`: the navigation experiments (apps/navigate_command.cpp).
Command AddNavigateCommand(CLI::App& dfsr);

/// `dfsr report DB`: tables and plots of a results database (apps/report_command.cpp).
Command AddReportCommand(CLI::App& dfsr);

/// Writes the report of `request.db_path` (`dfsr report`, and `dfsr paper` for its own
/// database): `baselines` are --baseline texts (SPEC or SEAM=SPEC), the seams not named keep
/// dfsr's default baselines; an empty `request.out_dir` is the database's folder /report.
/// Prints what it wrote to stderr. Errors are dfsr::Error.
void ReportDatabase(reports::ReportRequest request, const std::vector<std::string>& baselines);

/// `dfsr bench MATRIX --emit-slurm DIR [--shards N]` (apps/slurm_emit.cpp): writes Slurm
/// scripts into `out_dir` that run the matrix as a job array of `shards` tasks (0 = one task
/// per cell), each into its own shard database, and a dependent job that merges them into
/// `db_path`. Returns the exit code; errors are dfsr::Error.
int EmitSlurm(const std::string& matrix_path, const std::string& out_dir,
              const std::string& db_path, int shards);

}  // namespace dfsr::apps
