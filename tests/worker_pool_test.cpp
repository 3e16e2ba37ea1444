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

TEST(WorkerPool, VisitsEveryIndexOnceForAnyThreadCountGrainAndChunks) {
  for (int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (const WorkerPool::Chunks chunks :
         {WorkerPool::Chunks::kFixed, WorkerPool::Chunks::kGuided})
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
              grain, chunks);
          for (std::size_t i = 0; i < n; ++i)
            ASSERT_EQ(hits[i].load(), 1) << threads << " threads, grain " << grain << ", i " << i;
          int total = 0;
          for (const auto& w : by_worker) total += w.load();
          EXPECT_EQ(total, static_cast<int>(n));
        }
      }
  }
}

TEST(WorkerPool, GuidedChunksAreFewLongRunsOfConsecutiveIndices) {
  // 100 000 indices, grain 8, two threads: fixed chunks are 12 500 claims; guided ones take a
  // quarter of what is left each (~32 claims). A worker's run of consecutive indices is one
  // claim or more, so there are at most as many runs as claims.
  constexpr std::size_t kN = 100000;
  WorkerPool pool(2);
  std::vector<int> owner(kN, -1);
  // Bit w set once thread w ran an index.
  std::atomic<unsigned> came{0};
  pool.Run(
      kN,
      [&](std::size_t i, int worker) {
        owner[i] = worker;
        came.fetch_or(1U << worker);
        // Both threads claim (fixed chunks would then give thousands of runs): whichever
        // thread runs index 0 waits until the other has run one too (under load the other
        // might otherwise take every index while the first is descheduled), and every index
        // takes a while (~10 ms in all).
        if (i == 0)
          while (came.load() != 3U) std::this_thread::yield();
        volatile int spin = 0;
        for (int k = 0; k < 100; ++k) spin = spin + k;
      },
      WorkerPool::kDefaultGrain, WorkerPool::Chunks::kGuided);
  std::size_t runs = 1, shortest = kN, run = 1;
  for (std::size_t i = 1; i < kN; ++i) {
    if (owner[i] == owner[i - 1]) {
      ++run;
      continue;
    }
    shortest = std::min(shortest, run);
    run = 1;
    ++runs;
  }
  EXPECT_GE(runs, 2U);
  EXPECT_LE(runs, 64U);
  // Every claim but those at the very end holds more than the grain.
  EXPECT_GE(shortest, WorkerPool::kDefaultGrain);
}

TEST(WorkerPool, ManyShortLoopsInARow) {
  // Loops shorter than a worker's wake-up: the caller may finish alone, and a late worker must
  // not disturb the next loop.
  WorkerPool pool(2);
  for (int loop = 0; loop < 2000; ++loop) {
    const std::size_t n = 9 + static_cast<std::size_t>(loop % 50);
    std::vector<std::atomic<int>> hits(n);
    pool.Run(
        n, [&](std::size_t i, int) { hits[i].fetch_add(1); }, WorkerPool::kDefaultGrain,
        loop % 2 == 0 ? WorkerPool::Chunks::kFixed : WorkerPool::Chunks::kGuided);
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
