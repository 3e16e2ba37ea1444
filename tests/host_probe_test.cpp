// The host probe (bench/host_probe.hpp): a fixed workload whose time follows the host alone.
#include "dfsr/bench/host_probe.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dfsr/bench/scenario_runner.hpp"

namespace dfsr::bench {
namespace {

// The workload of version 1, pinned: a change to it must bump kHostProbeVersion (probes of
// different workloads are not comparable) and this value.
constexpr std::uint64_t kVersion1Checksum = 10967806580923516757ULL;

TEST(HostProbe, TheWorkloadIsFixed) {
  ASSERT_EQ(kHostProbeVersion, 1);
  const HostProbe a = RunHostProbe(&TimedRegionNow, true);
  const HostProbe b = RunHostProbe(&TimedRegionNow, false);
  EXPECT_EQ(a.checksum, kVersion1Checksum);
  EXPECT_EQ(b.checksum, a.checksum);
}

TEST(HostProbe, TimesTheWorkInTheGivenClock) {
  for (const bool cpu : {true, false}) {
    const HostProbe p = RunHostProbe(&TimedRegionNow, cpu);
    EXPECT_TRUE(std::isfinite(p.ms)) << cpu;
    EXPECT_GT(p.ms, 0.0) << cpu;
    EXPECT_LT(p.ms, 10000.0) << cpu;  // Milliseconds, not seconds or microseconds.
  }
}

}  // namespace
}  // namespace dfsr::bench
