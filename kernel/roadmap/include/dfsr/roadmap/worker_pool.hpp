// The kernel's one parallel-for: a fixed set of threads that run loops of independent
// iterations. Used for a graph update's door LPs (short loops, tens to hundreds of
// microseconds, many times a tick) and for polyhedronization rounds (a few milliseconds each).
// Threads per loop would cost more than a short loop; workers therefore stay alive and sleep
// between loops. Chosen over tbb::parallel_for by measurement (docs/DESIGN.md, Threads): as
// fast on this 2-vCPU machine, and no dependency beyond std::thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dfsr {

class WorkerPool {
 public:
  /// `threads` counts the calling thread: 1 runs every loop inline (no thread is started).
  /// 0 = std::thread::hardware_concurrency(). Throws dfsr::Error if negative.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Threads, the caller included.
  int size() const { return static_cast<int>(workers_.size()) + 1; }
  /// How a loop's indices are claimed. kFixed: `grain` at a time (1 for long iterations of
  /// varying cost: the best balance). kGuided: a claim takes an equal share of what is left,
  /// unclaimed / (2 size()), never less than `grain`: a loop of n short iterations costs
  /// ~2 size() log(n) claims, not n / grain, so the threads rarely meet on the shared counters
  /// or on neighbouring output, and each works through long runs of consecutive indices.
  enum class Chunks { kFixed, kGuided };

  /// Calls fn(i, worker) once for every i in [0, n), worker in [0, size()), and returns when
  /// all calls are done; the caller is worker 0. Which worker takes which i is not fixed: fn's
  /// result for i must not depend on the worker (give each worker its own scratch). Workers
  /// claim consecutive indices, `grain` (>= 1) at a time or more (`chunks`): large for short
  /// iterations (less contention), 1 for long ones (balance); a loop of at most `grain`
  /// indices runs on the caller alone. The first exception thrown by fn is rethrown here,
  /// after the loop (the other iterations still run). Throws dfsr::Error, for any thread
  /// count, if called while a loop of this pool is running (from inside fn, or from another
  /// thread).
  void Run(std::size_t n, const std::function<void(std::size_t, int)>& fn,
           std::size_t grain = kDefaultGrain, Chunks chunks = Chunks::kFixed);

  /// Run's default grain: suits loops of LPs of a few microseconds each.
  static constexpr std::size_t kDefaultGrain = 8;

 private:
  void WorkerLoop(int worker);
  void Drain(int worker);
  /// Claims the next indices: false when none is left.
  bool Claim(std::size_t& begin, std::size_t& end);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
  std::atomic<int> busy_{0};          ///< Workers that have not checked in for the last loop.
  std::atomic<std::size_t> next_{0};  ///< The next index to claim.
  std::atomic<std::size_t> done_{0};  ///< Iterations finished.
  std::atomic<bool> running_{false};  ///< A loop is running: Run refuses a second one.
  std::size_t n_ = 0;
  std::size_t grain_ = kDefaultGrain;
  bool guided_ = false;
  const std::function<void(std::size_t, int)>* fn_ = nullptr;
  std::exception_ptr error_;
  std::mutex error_mutex_;
};

}  // namespace dfsr
