#include "detail/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace clutter::detail {
namespace {

TEST(ParallelFor, EveryIndexRunsExactlyOnceWhateverTheThreads) {
  for (int threads : {0, 1, 2, 3, 8})
    for (std::size_t n : {0u, 1u, 2u, 7u, 100u, 1000u}) {
      std::vector<std::atomic<int>> runs(n);
      parallelFor(n, threads, [&](std::size_t i) { ++runs[i]; });
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(runs[i].load(), 1) << threads << " threads, n " << n << ", index " << i;
    }
}

TEST(ParallelFor, ResultsWrittenByIndexAreTheSameOnOneThreadOrMany) {
  auto squares = [](int threads) {
    std::vector<std::uint64_t> out(5000);
    parallelFor(out.size(), threads, [&](std::size_t i) { out[i] = i * i + 7; });
    return out;
  };
  const std::vector<std::uint64_t> one = squares(1);
  EXPECT_EQ(one[4999], 4999u * 4999u + 7);
  EXPECT_EQ(squares(2), one);
  EXPECT_EQ(squares(4), one);
}

TEST(ParallelFor, OneThreadRunsOnTheCallerInOrder) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::size_t> order;
  parallelFor(6, 1, [&](std::size_t i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
}

TEST(ParallelFor, TwoThreadsRunTwoBodiesAtOnceAndNoMoreThreadsThanAsked) {
  // Each body waits for the other to start: only a second thread lets both finish in time.
  std::atomic<int> started{0};
  std::atomic<int> metInTime{0};
  parallelFor(2, 2, [&](std::size_t) {
    ++started;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (started.load() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    if (started.load() == 2) ++metInTime;
  });
  EXPECT_EQ(metInTime.load(), 2);

  std::mutex mutex;
  std::set<std::thread::id> seen;
  parallelFor(400, 3, [&](std::size_t) {
    std::lock_guard<std::mutex> lock(mutex);
    seen.insert(std::this_thread::get_id());
  });
  EXPECT_GE(seen.size(), 1u);
  EXPECT_LE(seen.size(), 3u);
}

TEST(ParallelFor, RethrowsTheErrorOnTheCallerAndStopsClaimingWork) {
  for (int threads : {1, 2}) {
    std::atomic<int> runs{0};
    try {
      parallelFor(2000, threads, [&](std::size_t i) {
        ++runs;
        if (i == 0) throw std::invalid_argument("index zero");
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      });
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), "index zero");
    }
    // Sequentially nothing after index 0 runs; in parallel each other thread finishes the body
    // it holds, then claims no more (2000 bodies would take two seconds).
    EXPECT_LE(runs.load(), threads == 1 ? 1 : 20) << threads << " threads";
  }
}

TEST(ParallelFor, DefaultThreadsIsWhatWasAskedOrOnePerCore) {
  EXPECT_EQ(defaultThreads(3), 3);
  EXPECT_GE(defaultThreads(0), 1);
  EXPECT_EQ(defaultThreads(-2), defaultThreads(0));
}

TEST(WorkerPool, EveryIndexRunsOnceInEveryRound) {
  WorkerPool pool(2);
  for (std::size_t round = 0; round < 200; ++round) {
    const std::size_t n = round % 17;
    std::vector<std::atomic<int>> runs(n);
    pool.run(n, [&](std::size_t i) { ++runs[i]; });
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "round " << round << ", index " << i;
  }
}

TEST(WorkerPool, RethrowsTheFirstErrorAndStaysUsable) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run(50,
                        [](std::size_t i) {
                          if (i == 7) throw std::runtime_error("seven");
                        }),
               std::runtime_error);
  std::atomic<int> sum{0};
  pool.run(10, [&](std::size_t i) { sum += static_cast<int>(i); });
  EXPECT_EQ(sum.load(), 45);
}

TEST(WorkerPool, OneThreadRunsOnTheCaller) {
  WorkerPool pool(1);
  const std::thread::id caller = std::this_thread::get_id();
  pool.run(5, [&](std::size_t) { EXPECT_EQ(std::this_thread::get_id(), caller); });
}

}  // namespace
}  // namespace clutter::detail
