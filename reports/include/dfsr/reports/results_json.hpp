// results.jsonl: one JSON object per run, one run per line, so files from many processes
// (a local matrix, GNU parallel, a Slurm array) can be concatenated and merged.
#pragma once

#include <string>
#include <vector>

#include "dfsr/reports/run_record.hpp"

namespace dfsr::reports {

/// One line of JSON (no trailing newline) with the keys
///   scenario, config, seed, variants{seam: spec}, map{description, dynamic_obstacles, ticks},
///   roadmap{polytopes, edges, coverage, build_s, samples, rejected, graph_build_s},
///   events{decomposition, restoration, graph_update:
///          tick: {count, total_s, mean_ms, median_ms, p95_ms, max_ms}},
///   checks{checked_events, safety_violations, known_misses (optional), graph_mismatches,
///          restore_mismatches},
///   context{commit, compiler, flags, cpu, threads, date, host}, wall_s,
///   samples_ms{kind: [ms...]}, coverage_trace[[polytopes, s, rho]...], parameters{key: value},
///   counters{name: count}.
/// events.tick, samples_ms, coverage_trace, parameters and counters are optional when read (older
/// files). A non-finite number is written as null (JSON has no NaN) and read back as NaN.
std::string ToJsonLine(const RunRecord& record);

/// Inverse of ToJsonLine. Every key above is required and type-checked; keys it does not know
/// are ignored (files written by newer versions stay readable). Throws dfsr::Error naming the
/// problem (parse position, or the dotted path of the missing or mistyped key).
RunRecord FromJsonLine(const std::string& line);

/// Appends ToJsonLine(record) and a newline to `path`, creating parent directories. The line
/// goes out in one write(2) on an O_APPEND descriptor, so concurrent appenders on a local file
/// system do not interleave. Throws dfsr::Error naming the file on failure.
void AppendJsonLine(const std::string& path, const RunRecord& record);

/// Reads every non-blank line of a results file. Throws dfsr::Error naming file and line.
std::vector<RunRecord> ReadJsonLines(const std::string& path);

}  // namespace dfsr::reports
