// The benchmark's real-time memory (bench/realtime_memory.hpp): after PrepareRealtimeMemory,
// allocations up to the budget and the untouched pages of memory allocated before take no
// page faults; when its RealtimeMemory ends, glibc maps large blocks and trims again. Each check
// runs in a forked child: its heap pages are the parent's, copy-on-write, so a write to any page
// not backed anew faults there whatever the earlier tests of this process did to the heap (with
// budget 0 every check fails).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <optional>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "dfsr/bench/realtime_memory.hpp"

namespace dfsr::bench {
namespace {

constexpr std::size_t kMib = std::size_t{1} << 20;

/// Runs `child` in a forked process; its return value (clamped to 0-125) is the exit code.
int InChild(const std::function<int()>& child) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) _exit(child());
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -2;
  return WEXITSTATUS(status);
}

/// Whether glibc's allocator is in use (a sanitizer build has its own).
bool Applies() { return PrepareRealtimeMemory(kMib).report.applied; }

/// Faults (up to 125) while writing `total` bytes of small blocks (16-1040 B, a fixed
/// sequence), after preparing `budget` bytes.
int FaultsOfSmallBlocks(std::size_t budget, std::size_t total) {
  // The list of blocks first, written: its own pages are not the question.
  std::vector<void*> blocks(total / 16 + 1, nullptr);
  const RealtimeMemory memory = PrepareRealtimeMemory(budget);
  if (budget > 0 && memory.report.prefaulted_bytes != budget) return 126;
  std::uint64_t x = 88172645463325252ULL;  // xorshift64
  std::size_t count = 0;
  const long f0 = ThreadMinorFaults();
  for (std::size_t used = 0; used < total; ++count) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    const std::size_t n = 16 + x % 1025;
    auto* p = static_cast<volatile char*>(std::malloc(n));
    for (std::size_t k = 0; k < n; k += 64) p[k] = 1;
    blocks[count] = const_cast<char*>(p);
    used += n;
  }
  const long faults = ThreadMinorFaults() - f0;
  for (std::size_t i = 0; i < count; ++i) std::free(blocks[i]);
  return static_cast<int>(std::min<long>(faults, 125));
}

TEST(RealtimeMemory, SmallAllocationsWithinTheBudgetTakeNoFaults) {
  if (!Applies()) GTEST_SKIP() << "not glibc's allocator";
  // 3 MiB of small blocks (~770 pages) in a 4 MiB budget: none faults (a stray page or two
  // elsewhere, e.g. the stack, allowed).
  EXPECT_LE(InChild([] { return FaultsOfSmallBlocks(4 * kMib, 3 * kMib); }), 2);
  // The check itself: without the budget the same blocks fault (fresh or copy-on-write pages).
  EXPECT_GE(InChild([] { return FaultsOfSmallBlocks(0, 3 * kMib); }), 100);
}

/// Faults (up to 125) while writing every page of a 2 MiB block malloc'd, untouched, before
/// preparing `budget` bytes.
int FaultsOfAnEarlierBlock(std::size_t budget) {
  const std::size_t n = 2 * kMib;
  auto* block = static_cast<volatile char*>(std::malloc(n));
  const RealtimeMemory memory = PrepareRealtimeMemory(budget);
  const long f0 = ThreadMinorFaults();
  for (std::size_t k = 0; k < n; k += 4096) block[k] = 1;
  const long faults = ThreadMinorFaults() - f0;
  std::free(const_cast<char*>(block));
  return static_cast<int>(std::min<long>(faults, 125));
}

TEST(RealtimeMemory, PagesAllocatedBeforeAreBacked) {
  if (!Applies()) GTEST_SKIP() << "not glibc's allocator";
  EXPECT_LE(InChild([] { return FaultsOfAnEarlierBlock(kMib); }), 2);
  EXPECT_GE(InChild([] { return FaultsOfAnEarlierBlock(0); }), 100);  // 512 pages untouched.
}

#if defined(__GLIBC__)
/// After preparing 16 MiB (its block freed into the heap's top, which is kept) and, unless
/// `hold`, ending that RealtimeMemory and preparing nothing (a run with prefault_mib 0 after
/// one with 16): bit 0, a 40 MiB block (over any mmap threshold) gets a mapping of its own;
/// bit 1, a 100 KiB block (under any) taken and freed trims the top (glibc trims a top over
/// M_TRIM_THRESHOLD at such a free). 126: the second preparation did not report "off".
int LargeBlocksMappedAndTopTrimmed(bool hold) {
  std::optional<RealtimeMemory> memory(PrepareRealtimeMemory(16 * kMib));
  if (!hold) {
    memory.reset();
    if (PrepareRealtimeMemory(0).report.Describe() != "real-time memory: off") return 126;
  }
  // Each block written once, so that the compiler cannot drop its malloc and free.
  auto touched = [](std::size_t n) {
    auto* p = static_cast<volatile char*>(std::malloc(n));
    p[0] = 1;
    return const_cast<char*>(p);
  };
  const std::size_t heap0 = mallinfo2().arena;
  std::free(touched(100 * 1024));
  const bool trimmed = mallinfo2().arena + 8 * kMib < heap0;
  const std::size_t mapped0 = mallinfo2().hblks;
  char* block = touched(40 * kMib);
  const bool mapped = mallinfo2().hblks > mapped0;
  std::free(block);
  return (mapped ? 1 : 0) | (trimmed ? 2 : 0);
}

TEST(RealtimeMemory, GlibcsDefaultsAreBackWhenItEnds) {
  if (!Applies()) GTEST_SKIP() << "not glibc's allocator";
  // While it lives: no mapping, no trim. Once it has ended: both, as with it off.
  EXPECT_EQ(InChild([] { return LargeBlocksMappedAndTopTrimmed(true); }), 0);
  EXPECT_EQ(InChild([] { return LargeBlocksMappedAndTopTrimmed(false); }), 3);
}
#endif

TEST(RealtimeMemory, ReportSaysWhatWasDone) {
  const RealtimeMemoryReport off = PrepareRealtimeMemory(0).report;
  EXPECT_FALSE(off.applied);
  EXPECT_EQ(off.prefaulted_bytes, 0U);
  EXPECT_EQ(off.Describe(), "real-time memory: off");
  const RealtimeMemoryReport on = PrepareRealtimeMemory(kMib).report;
  if (!on.applied) {
    EXPECT_EQ(on.Describe(), "real-time memory: not applied (not glibc's allocator)");
    return;
  }
  EXPECT_EQ(on.prefaulted_bytes, kMib);
  EXPECT_NE(on.Describe().find("1 MiB of heap pre-faulted"), std::string::npos) << on.Describe();
}

}  // namespace
}  // namespace dfsr::bench
