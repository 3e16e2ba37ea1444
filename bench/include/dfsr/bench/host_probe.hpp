// The host probe: a fixed workload, timed before and after a run's events, so that runs made
// on different hosts, or on one shared host at different moments, can be read side by side.
// A shared machine's speed for the same instructions drifts (docs/MEASUREMENTS.md, session 27:
// 1.5-2.5x within minutes on this 2-core VM); a run's record says how fast the host was then.
//
// The probe shares no code with dfsr's kernel, so no change to the kernel changes it: its
// time moves with the host only. Its work is the kinds the events do: short dot products
// against rows with an early exit (the certificates' and clip's loops), small dense solves
// (the LPs' pivots) and dependent loads over a few MiB (the graph's lists, cold pieces). Its
// checksum is pinned by a test; a change to the workload must bump kHostProbeVersion.
#pragma once

#include <cstdint>

namespace dfsr::bench {

/// The workload's version: probes of different versions are not comparable.
inline constexpr int kHostProbeVersion = 1;

/// One probe: how long the fixed workload took, and what it computed.
struct HostProbe {
  double ms = 0.0;             ///< Duration of the timed workload, in the run's clock.
  std::uint64_t checksum = 0;  ///< A function of the workload alone (pinned by a test).
};

/// Runs the workload once and times it with `now` (seconds; the run's clock: CPU time under
/// --cpu-clock, else wall time). The data is made before the clock starts and freed after it
/// stops. ~7-17 ms on this 2.6 GHz EPYC VM, more in its slow spells; allocates ~4 MiB.
HostProbe RunHostProbe(double (*now)(bool cpu), bool cpu);

}  // namespace dfsr::bench
