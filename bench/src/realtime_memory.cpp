#include "dfsr/bench/realtime_memory.hpp"

#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

// A sanitizer replaces malloc, and another libc has its own: glibc's settings reach neither.
#if !defined(__GLIBC__) || defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define DFSR_GLIBC_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define DFSR_GLIBC_MALLOC 0
#endif
#endif
#if !defined(DFSR_GLIBC_MALLOC)
#define DFSR_GLIBC_MALLOC 1
#endif

namespace dfsr::bench {
namespace {

constexpr double kMib = 1024.0 * 1024.0;

#if DFSR_GLIBC_MALLOC
// glibc's defaults (mallopt(3)), set back when a RealtimeMemory ends: mallopt has no getter.
constexpr int kGlibcTrimThreshold = 128 * 1024;
constexpr int kGlibcMmapMax = 65536;

// Linux 5.14's value; older headers lack the name.
#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23
#endif

/// Backs the pages of every private anonymous writable mapping in use (/proc/self/smaps:
/// "rw-p", inode 0, some page resident; not the main stack, which grows on its own). A mapping
/// with no page resident is a reservation nobody writes yet (here a 128 MiB one): backing it
/// would cost its whole size in memory for nothing. Returns the bytes advised.
std::size_t PopulateAnonymousMappings() {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  unsigned long begin = 0, end = 0;
  bool candidate = false;
  std::size_t bytes = 0;
  while (std::getline(smaps, line)) {
    unsigned long b = 0, e = 0, offset = 0, inode = 0;
    char perms[8] = {}, device[32] = {};
    if (std::sscanf(line.c_str(), "%lx-%lx %7s %lx %31s %lu", &b, &e, perms, &offset, device,
                    &inode) == 6) {  // A mapping's first line; its fields follow.
      begin = b;
      end = e;
      candidate =
          std::string(perms) == "rw-p" && inode == 0 && line.find("[stack]") == std::string::npos;
      continue;
    }
    unsigned long rss_kib = 0;
    if (!candidate || std::sscanf(line.c_str(), "Rss: %lu kB", &rss_kib) != 1) continue;
    candidate = false;
    // A kernel without MADV_POPULATE_WRITE answers EINVAL: nothing backed, nothing changed.
    if (rss_kib > 0 &&
        madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE) == 0)
      bytes += end - begin;
  }
  return bytes;
}
#endif

}  // namespace

long ThreadMinorFaults() {
#if defined(RUSAGE_THREAD)
  rusage u{};
  if (getrusage(RUSAGE_THREAD, &u) == 0) return u.ru_minflt;
#endif
  return 0;
}

std::string RealtimeMemoryReport::Describe() const {
  std::ostringstream s;
  s << "real-time memory: ";
  if (requested_bytes == 0) {
    s << "off";
  } else if (!applied) {
    s << "not applied (not glibc's allocator)";
  } else {
    s << "glibc keeps freed memory (no trim, no mmap); " << populate_faults << " pages of "
      << static_cast<double>(populated_bytes) / kMib << " MiB mapped backed; "
      << static_cast<double>(prefaulted_bytes) / kMib << " MiB of heap pre-faulted ("
      << prefault_faults << " page faults)";
  }
  return s.str();
}

RealtimeMemory::RealtimeMemory(RealtimeMemory&& other) noexcept
    : report(other.report), restore_(std::exchange(other.restore_, false)) {}

RealtimeMemory::~RealtimeMemory() {
#if DFSR_GLIBC_MALLOC
  if (!restore_) return;
  mallopt(M_TRIM_THRESHOLD, kGlibcTrimThreshold);
  mallopt(M_MMAP_MAX, kGlibcMmapMax);
#endif
}

RealtimeMemory PrepareRealtimeMemory(std::size_t prefault_bytes) {
  RealtimeMemory memory;
  RealtimeMemoryReport& r = memory.report;
  r.requested_bytes = prefault_bytes;
#if DFSR_GLIBC_MALLOC
  if (prefault_bytes == 0) return memory;
  r.applied = true;
  mallopt(M_TRIM_THRESHOLD, -1);  // -1: SIZE_MAX, never.
  mallopt(M_MMAP_MAX, 0);
  memory.restore_ = true;
  long faults = ThreadMinorFaults();
  r.populated_bytes = PopulateAnonymousMappings();
  r.populate_faults = ThreadMinorFaults() - faults;
  faults = ThreadMinorFaults();
  auto* block = static_cast<volatile char*>(std::malloc(prefault_bytes));
  if (block == nullptr) return memory;  // No memory for it: the report says 0 bytes.
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  for (std::size_t i = 0; i < prefault_bytes; i += page) block[i] = 1;
  block[prefault_bytes - 1] = 1;
  std::free(const_cast<char*>(block));
  r.prefault_faults = ThreadMinorFaults() - faults;
  r.prefaulted_bytes = prefault_bytes;
#endif
  return memory;
}

}  // namespace dfsr::bench
