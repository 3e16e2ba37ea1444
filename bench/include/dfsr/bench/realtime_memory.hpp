// The benchmark's real-time memory setup, after the Linux RT wiki's "HOWTO build a simple RT
// application": before the timed events, keep freed memory in the process, back the pages of
// the memory already mapped, and pre-fault a heap budget, so that the events' allocations land
// on pages already backed instead of taking a first-touch page fault each (~9-10 us per page
// in this Firecracker VM). The run's environment, done for every configuration alike (the
// paper says nothing about it); no answer depends on it.
#pragma once

#include <cstddef>
#include <string>

namespace dfsr::bench {

/// The largest pre-fault budget accepted (MiB): RunConfig::prefault_mib, `--prefault-mib` and
/// a matrix's `prefault_mib` refuse more. A budget is a few MiB (docs/MEASUREMENTS.md,
/// session 24); a GiB is a typo's size.
inline constexpr int kMaxPrefaultMib = 1024;

/// What PrepareRealtimeMemory did.
struct RealtimeMemoryReport {
  std::size_t requested_bytes = 0;
  /// glibc's allocator was set to keep freed memory and the memory was prepared; false: asked
  /// for nothing, or not glibc's allocator (a sanitizer's, another libc's): nothing done.
  bool applied = false;
  /// Bytes of the process's private anonymous mappings in use whose pages were backed in
  /// place (madvise MADV_POPULATE_WRITE; 0 on a kernel before Linux 5.14, which lacks it).
  std::size_t populated_bytes = 0;
  long populate_faults = 0;          ///< Page faults that took (this thread).
  std::size_t prefaulted_bytes = 0;  ///< Heap allocated, written page by page and freed.
  long prefault_faults = 0;          ///< Page faults that took (this thread).
  /// One line: what was done, or why nothing was.
  std::string Describe() const;
};

/// PrepareRealtimeMemory's settings while it lives: what was done (`report`), and glibc's
/// allocator keeping freed memory; when it ends, glibc's default settings are set back. Not the
/// settings before, which mallopt cannot read: M_TRIM_THRESHOLD 128 KiB and M_MMAP_MAX 65536,
/// glibc's defaults. What stays: glibc's dynamic mmap threshold, which raises M_MMAP_THRESHOLD
/// (and M_TRIM_THRESHOLD to twice it) as large blocks are freed, is off for the rest of the
/// process (any of these mallopt calls turns it off), the threshold fixed where it was. One at
/// a time: the first to end restores the defaults.
class [[nodiscard]] RealtimeMemory {
 public:
  RealtimeMemory() = default;
  RealtimeMemory(RealtimeMemory&& other) noexcept;
  RealtimeMemory& operator=(RealtimeMemory&&) = delete;
  ~RealtimeMemory();

  RealtimeMemoryReport report;

 private:
  friend RealtimeMemory PrepareRealtimeMemory(std::size_t prefault_bytes);
  bool restore_ = false;  ///< Set glibc's defaults back at the end (the settings were changed).
};

/// With `prefault_bytes` > 0 and glibc's allocator, prepares this process's memory for the
/// timed events:
/// 1. glibc keeps freed memory (process-wide, until the returned RealtimeMemory ends):
///    M_TRIM_THRESHOLD never trims the heap's top, M_MMAP_MAX 0 takes every block from the
///    heap (a block of its own mmap would be fresh pages each time, unmapped when freed);
/// 2. the pages of the memory already in use (the process's private anonymous writable
///    mappings with some page resident: the heap, large blocks allocated before) are backed
///    without changing their contents (MADV_POPULATE_WRITE), e.g. a vector's reserved tail;
///    a mapping with no page resident (a reservation) is left alone;
/// 3. `prefault_bytes` of heap are malloc'd in one block from the heap's top, one byte written
///    per page, and freed back into the top, from which this thread's later allocations are
///    carved (worker threads' arenas are not pre-faulted).
/// Otherwise nothing is done, and the report says so.
RealtimeMemory PrepareRealtimeMemory(std::size_t prefault_bytes);

/// Minor page faults this thread has taken so far (getrusage(RUSAGE_THREAD); 0 where it is
/// not available).
long ThreadMinorFaults();

}  // namespace dfsr::bench
