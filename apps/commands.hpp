// Subcommands of `dfsr` that live in their own translation units. Each takes the arguments
// after the subcommand name and returns the process exit code; errors are dfsr::Error.
#pragma once

#include <string>
#include <vector>

namespace dfsr::apps {

/// `dfsr bench MATRIX [--list | --cell I | --shard K/N] [--jobs J] [--db PATH] [--force]
/// [--emit-slurm DIR]`: runs the cells of a benchmark matrix into a results database.
int BenchCommand(const std::vector<std::string>& args);

/// `dfsr merge OUT.db IN...`: merges shard databases and results.jsonl files into one.
int MergeCommand(const std::vector<std::string>& args);

/// `dfsr report DB [--where ...] [--baseline SPEC] [--out DIR]`: tables and plots.
int ReportCommand(const std::vector<std::string>& args);

}  // namespace dfsr::apps
