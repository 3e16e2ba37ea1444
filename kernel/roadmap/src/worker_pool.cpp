#include "dfsr/roadmap/worker_pool.hpp"

#include <algorithm>

#include "dfsr/geometry/types.hpp"

namespace dfsr {
namespace {

// Indices per claim: large enough that the shared counter is not contended, small enough to
// balance loops of a few hundred LPs.
constexpr std::size_t kChunk = 8;
// A polite busy-wait step for the caller's short wait at the end of a loop.
inline void Relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

WorkerPool::WorkerPool(int threads) {
  if (threads < 0) throw Error("WorkerPool: threads must be >= 0 (0 = all cores)");
  const int total =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  for (int w = 1; w < total; ++w) workers_.emplace_back([this, w] { WorkerLoop(w); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::Drain(int worker) {
  while (true) {
    const std::size_t begin = next_.fetch_add(kChunk, std::memory_order_relaxed);
    if (begin >= n_) return;
    const std::size_t end = std::min(n_, begin + kChunk);
    for (std::size_t i = begin; i < end; ++i) {
      try {
        (*fn_)(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }
}

void WorkerPool::WorkerLoop(int worker) {
  // Idle workers sleep: a graph update runs one loop, and polling between updates (a
  // decomposition, ~0.1 ms) measurably slowed the caller's own work (2 vCPUs).
  std::uint64_t seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load() != seen || stop_.load(); });
    }
    if (stop_.load()) return;
    seen = generation_.load(std::memory_order_acquire);
    Drain(worker);
    busy_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

void WorkerPool::Run(std::size_t n, const std::function<void(std::size_t, int)>& fn) {
  if (n == 0) return;
  if (workers_.empty() || n <= kChunk) {
    for (std::size_t i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  n_ = n;
  fn_ = &fn;
  error_ = nullptr;
  next_.store(0, std::memory_order_relaxed);
  busy_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(mutex_);  // Pairs with the sleeping workers' wait.
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  Drain(0);
  while (busy_.load(std::memory_order_acquire) > 0) Relax();
  fn_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

}  // namespace dfsr
