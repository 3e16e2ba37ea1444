#include "dfsr/worker_pool.hpp"

#include <algorithm>
#include <chrono>

#include "dfsr/types.hpp"

namespace dfsr {
namespace {

// Indices per claim: large enough that the shared counter is not contended, small enough to
// balance loops of a few hundred LPs.
constexpr std::size_t kChunk = 8;
// How long an idle worker polls before it sleeps: longer than the gap between two events'
// loops (a decomposition, ~0.2 ms), much shorter than the gap between ticks (100 ms).
constexpr std::chrono::microseconds kSpin{500};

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
  std::uint64_t seen = 0;
  while (true) {
    const auto idle = std::chrono::steady_clock::now();
    while (generation_.load(std::memory_order_acquire) == seen && !stop_.load()) {
      if (std::chrono::steady_clock::now() - idle < kSpin) {
        std::this_thread::yield();
        continue;
      }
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
  while (busy_.load(std::memory_order_acquire) > 0) std::this_thread::yield();
  fn_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

}  // namespace dfsr
