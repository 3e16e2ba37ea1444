#include "dfsr/roadmap/worker_pool.hpp"

#include <algorithm>

#include "dfsr/geometry/types.hpp"

namespace dfsr {
namespace {

// Waits until done() holds: a short polite spin (the usual wait is a worker's last chunk), then
// yielding, so that on an oversubscribed machine the thread we wait for gets the core.
template <class Pred>
void WaitUntil(const Pred& done) {
  for (int spin = 0; !done(); ++spin) {
    if (spin < 256) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }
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

bool WorkerPool::Claim(std::size_t& begin, std::size_t& end) {
  if (!guided_) {
    begin = next_.fetch_add(grain_, std::memory_order_relaxed);
    if (begin >= n_) return false;
    end = std::min(n_, begin + grain_);
    return true;
  }
  const std::size_t share = 2 * static_cast<std::size_t>(size());
  begin = next_.load(std::memory_order_relaxed);
  do {
    if (begin >= n_) return false;
    end = begin + std::min(n_ - begin, std::max(grain_, (n_ - begin) / share));
  } while (!next_.compare_exchange_weak(begin, end, std::memory_order_relaxed));
  return true;
}

void WorkerPool::Drain(int worker) {
  std::size_t begin = 0, end = 0;
  while (Claim(begin, end)) {
    for (std::size_t i = begin; i < end; ++i) {
      try {
        (*fn_)(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
    done_.fetch_add(end - begin, std::memory_order_acq_rel);  // Publishes the calls' effects.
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

void WorkerPool::Run(std::size_t n, const std::function<void(std::size_t, int)>& fn,
                     std::size_t grain, Chunks chunks) {
  if (grain == 0) throw Error("WorkerPool::Run: grain must be >= 1");
  // Refused on every path, inline ones included, so that code does not work at one thread
  // count and fail at another.
  if (running_.exchange(true, std::memory_order_acq_rel))
    throw Error(
        "WorkerPool::Run: a loop of this pool is already running (nested or concurrent "
        "use); give the inner loop its own pool or run it serially");
  struct Done {
    std::atomic<bool>& running;
    ~Done() { running.store(false, std::memory_order_release); }
  } done{running_};
  if (n == 0) return;
  if (workers_.empty() || n <= grain) {  // As the workers do: every index, then the first error.
    std::exception_ptr error;
    for (std::size_t i = 0; i < n; ++i) {
      try {
        fn(i, 0);
      } catch (...) {
        if (!error) error = std::current_exception();
      }
    }
    if (error) std::rethrow_exception(error);
    return;
  }
  // Workers that woke late for the previous loop (it ended without them: they had nothing left
  // to claim) must check in before its state is replaced. Usually they already have.
  WaitUntil([&] { return busy_.load(std::memory_order_acquire) == 0; });
  n_ = n;
  grain_ = grain;
  guided_ = chunks == Chunks::kGuided;
  fn_ = &fn;
  error_ = nullptr;
  done_.store(0, std::memory_order_relaxed);
  next_.store(0, std::memory_order_relaxed);
  busy_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(mutex_);  // Pairs with the sleeping workers' wait.
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  Drain(0);
  // Wait for the iterations, not for the workers: one that has not woken yet (a loaded
  // machine) finds nothing to claim, and the caller need not wait for its wake-up.
  WaitUntil([&] { return done_.load(std::memory_order_acquire) == n; });
  if (error_) std::rethrow_exception(error_);
}

}  // namespace dfsr
