#include "detail/parallel.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace clutter::detail {
namespace {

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
  EXPECT_THROW(pool.run(50, [](std::size_t i) {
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
