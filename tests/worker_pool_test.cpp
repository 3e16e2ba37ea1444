// The kernel's parallel-for (WorkerPool::Run): every index once, errors at the caller, nested
// and concurrent loops refused, thread counts as documented.
#include "dfsr/roadmap/worker_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "dfsr/geometry/types.hpp"

namespace dfsr {
namespace {

TEST(WorkerPool, VisitsEveryIndexOnceForAnyThreadCountAndGrain) {
  for (int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (std::size_t grain : {std::size_t{1}, std::size_t{3}, WorkerPool::kDefaultGrain}) {
      for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
        std::vector<std::atomic<int>> hits(n);
        std::vector<std::atomic<int>> by_worker(static_cast<std::size_t>(threads));
        pool.Run(
            n,
            [&](std::size_t i, int worker) {
              ASSERT_GE(worker, 0);
              ASSERT_LT(worker, threads);
              hits[i].fetch_add(1);
              by_worker[static_cast<std::size_t>(worker)].fetch_add(1);
            },
            grain);
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(hits[i].load(), 1) << threads << " threads, grain " << grain << ", i " << i;
        int total = 0;
        for (const auto& w : by_worker) total += w.load();
        EXPECT_EQ(total, static_cast<int>(n));
      }
    }
  }
}

TEST(WorkerPool, ManyShortLoopsInARow) {
  // Loops shorter than a worker's wake-up: the caller may finish alone, and a late worker must
  // not disturb the next loop.
  WorkerPool pool(2);
  for (int loop = 0; loop < 2000; ++loop) {
    const std::size_t n = 9 + static_cast<std::size_t>(loop % 50);
    std::vector<std::atomic<int>> hits(n);
    pool.Run(n, [&](std::size_t i, int) { hits[i].fetch_add(1); });
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << "loop " << loop;
  }
}

TEST(WorkerPool, RethrowsTheErrorAtTheCallerAfterTheLoop) {
  for (int threads : {1, 2}) {
    WorkerPool pool(threads);
    std::atomic<int> calls{0};
    EXPECT_THROW(pool.Run(100,
                          [&](std::size_t i, int) {
                            calls.fetch_add(1);
                            if (i == 37) throw std::runtime_error("iteration 37");
                          }),
                 std::runtime_error)
        << threads << " threads";
    EXPECT_EQ(calls.load(), 100) << "the other iterations still run";
    // The pool stays usable.
    std::atomic<int> after{0};
    pool.Run(50, [&](std::size_t, int) { after.fetch_add(1); });
    EXPECT_EQ(after.load(), 50);
  }
}

TEST(WorkerPool, RefusesANestedLoopForAnyThreadCount) {
  for (int threads : {1, 2}) {
    WorkerPool pool(threads);
    EXPECT_THROW(pool.Run(20, [&](std::size_t, int) { pool.Run(4, [](std::size_t, int) {}); }),
                 Error)
        << threads << " threads";
    std::atomic<int> after{0};
    pool.Run(20, [&](std::size_t, int) { after.fetch_add(1); });
    EXPECT_EQ(after.load(), 20);
  }
}

TEST(WorkerPool, RefusesAConcurrentLoop) {
  WorkerPool pool(2);
  std::atomic<bool> inside{false}, release{false};
  std::thread first([&] {
    pool.Run(1, [&](std::size_t, int) {
      inside = true;
      while (!release) std::this_thread::yield();
    });
  });
  while (!inside) std::this_thread::yield();
  EXPECT_THROW(pool.Run(10, [](std::size_t, int) {}), Error);
  release = true;
  first.join();
}

TEST(WorkerPool, ZeroMeansAllCoresAndNegativeOrZeroGrainIsRefused) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(WorkerPool(0).size(), cores);
  EXPECT_THROW(WorkerPool(-1), Error);
  WorkerPool pool(2);
  EXPECT_THROW(pool.Run(
                   10, [](std::size_t, int) {}, 0),
               Error);
}

}  // namespace
}  // namespace dfsr
