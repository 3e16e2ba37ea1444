// A fixed set of threads for short, frequent parallel loops (a graph update's door LPs: tens
// to hundreds of microseconds of work, many times a tick). Threads per loop would cost more
// than the loop; workers therefore stay alive and sleep between loops.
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
  /// Calls fn(i, worker) once for every i in [0, n), worker in [0, size()), and returns when
  /// all calls are done. Which worker takes which i is not fixed: fn's result for i must not
  /// depend on the worker (give each worker its own scratch). The first exception thrown by
  /// fn is rethrown here, after the loop.
  void Run(std::size_t n, const std::function<void(std::size_t, int)>& fn);

 private:
  void WorkerLoop(int worker);
  void Drain(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
  std::atomic<int> busy_{0};  ///< Workers still in the current loop.
  std::atomic<std::size_t> next_{0};
  std::size_t n_ = 0;
  const std::function<void(std::size_t, int)>* fn_ = nullptr;
  std::exception_ptr error_;
  std::mutex error_mutex_;
};

}  // namespace dfsr
