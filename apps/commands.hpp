// Subcommands of `dfsr` that live in their own translation units. Each takes the arguments
// after the subcommand name and returns the process exit code; errors are dfsr::Error.
#pragma once

#include <string>
#include <vector>

namespace dfsr::apps {

/// `dfsr bench MATRIX [--list | --cell I | --shard K/N] [--jobs J] [--db PATH] [--force]
/// [--pin] [--quiet] [--emit-slurm DIR [--shards N]]`: runs the cells of a benchmark matrix
/// into a results database (bench/configs/README.md).
int BenchCommand(const std::vector<std::string>& args);

/// `dfsr bench MATRIX --emit-slurm DIR [--shards N]` (apps/slurm_emit.cpp): writes Slurm
/// scripts into `out_dir` that run the matrix as a job array of `shards` tasks (0 = one task
/// per cell), each into its own shard database, and a dependent job that merges them into
/// `db_path`. Returns the exit code; errors are dfsr::Error.
int EmitSlurm(const std::string& matrix_path, const std::string& out_dir,
              const std::string& db_path, int shards);

/// `dfsr merge OUT.db IN...`: merges shard databases and results.jsonl files into one.
int MergeCommand(const std::vector<std::string>& args);

/// `dfsr report DB [--where ...] [--baseline SPEC] [--out DIR]`: tables and plots.
int ReportCommand(const std::vector<std::string>& args);

}  // namespace dfsr::apps
