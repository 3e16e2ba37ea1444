// Statistics of a matrix's stored cells over their repeated seeds (median, IQR, coefficient
// of variation) and warnings when the machine looks too noisy for timings.
#pragma once

#include <string>
#include <vector>

#include "dfsr/bench/matrix.hpp"
#include "dfsr/reports/results_db.hpp"

namespace dfsr::bench {

/// A coefficient of variation above this over the seeds of one cell (tick mean time) is
/// reported as noisy. Seeds differ in their maps and obstacle paths, so some spread is real;
/// 0.25 is well above what the built-in scenarios show on a quiet machine.
inline constexpr double kNoisyCv = 0.25;

/// Summary of one metric over seeds: quartiles by linear interpolation (type 7, as NumPy and
/// EventStats), CV = sample standard deviation / mean (0 for one value or a zero mean).
struct SeedSummary {
  std::size_t n = 0;
  double median = 0.0;
  double q1 = 0.0;
  double q3 = 0.0;
  double cv = 0.0;
  double iqr() const { return q3 - q1; }
  static SeedSummary Of(std::vector<double> values);
};

/// One cell over its seeds (a MatrixCell::group).
struct GroupStats {
  std::string scenario, config;
  std::string parameters;  ///< Non-default parameters, "scale=0.25 ticks=20".
  std::size_t seeds = 0;   ///< Stored seeds of the group.
  std::size_t expected = 0;
  /// Per-seed mean times (ms) of the events and whole ticks, and the polyhedronization (s).
  SeedSummary decomposition_ms, restoration_ms, graph_update_ms, tick_ms, build_s;
  /// Nothing but known misses of an inexact query (Checks::passed) in every stored seed: a
  /// finding, not a failure (dfsr bench and dfsr paper exit 0).
  bool checks_passed = true;
  std::size_t known_misses = 0;  ///< Summed over the stored seeds.
  /// "ok", "ok, N known misses" or "FAILED": the statistics table's checks column.
  std::string ChecksText() const;
};

/// Groups the stored runs of the matrix's cells by seed group, in matrix order; groups without
/// any stored run are left out.
std::vector<GroupStats> MatrixStatistics(const Matrix& matrix,
                                         const std::vector<reports::StoredRun>& stored);

/// A plain-text table of the groups and, below it, one warning line when the tick CV of any
/// group exceeds kNoisyCv (how many, and the highest).
std::string StatisticsText(const std::vector<GroupStats>& groups);

/// Warnings about timing noise this machine shows now: CPU frequency scaling governors other
/// than "performance" (read from /sys/devices/system/cpu/cpu*/cpufreq/scaling_governor; none
/// when the files do not exist, as in most VMs). `sysfs_cpu` is the directory to read.
std::vector<std::string> MachineNoiseWarnings(
    const std::string& sysfs_cpu = "/sys/devices/system/cpu");

/// Timing noise measured directly: `repeats` timings of the same fixed arithmetic (about
/// `ms` each, after one calibration run), summarised. Unlike the CV over seeds, nothing but
/// the machine varies; above kNoisyMachineCv, other load or frequency changes are likely.
SeedSummary MeasureTimingNoise(int repeats = 10, double ms = 10.0);

/// A CV of identical work above this (5 %) makes timings of a few per cent meaningless.
inline constexpr double kNoisyMachineCv = 0.05;

}  // namespace dfsr::bench
