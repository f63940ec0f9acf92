#include <gtest/gtest.h>

#include <numeric>

#include "allocation.h"
#include "clutter/errors.h"
#include "clutter/random.h"

namespace clutter {
namespace {

TEST(Allocation, LargestRemainderGoesToTheBiggestFraction) {
  EXPECT_EQ(allocateCounts({0.5, 0.3, 0.2}, 7), (std::vector<std::int64_t>{4, 2, 1}));
  EXPECT_EQ(allocateCounts({1, 1, 1}, 10), (std::vector<std::int64_t>{4, 3, 3}));
  EXPECT_EQ(allocateCounts({1, 1, 1}, 2), (std::vector<std::int64_t>{1, 1, 0}));
  EXPECT_EQ(allocateCounts({0, 3, 0, 1}, 4), (std::vector<std::int64_t>{0, 3, 0, 1}));
  EXPECT_EQ(allocateCounts({2, 5}, 0), (std::vector<std::int64_t>{0, 0}));
}

TEST(Allocation, TotalsAreExactForManyRandomWeights) {
  Random random(3);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> w(1 + random.below(400));
    for (double& x : w) x = random.uniform() < 0.1 ? 0.0 : random.uniform() * 1e3;
    w[0] = 1e-3;
    const std::int64_t total = static_cast<std::int64_t>(random.below(100000));
    const auto shares = allocateCounts(w, total);
    EXPECT_EQ(std::accumulate(shares.begin(), shares.end(), std::int64_t{0}), total);
    const double sum = std::accumulate(w.begin(), w.end(), 0.0);
    for (std::size_t i = 0; i < w.size(); ++i) {
      EXPECT_LE(std::abs(static_cast<double>(shares[i]) - total * w[i] / sum), 1.0 + 1e-9);
      if (w[i] == 0) {
        EXPECT_EQ(shares[i], 0);
      }
    }
  }
}

TEST(Allocation, CappedSharesPassTheirExcessOn) {
  // The first region holds 1: the other two split the rest by weight.
  EXPECT_EQ(allocateCountsCapped({1, 1, 1}, 9, {1, 10, 10}), (std::vector<std::int64_t>{1, 4, 4}));
  // Caps far above the shares change nothing.
  EXPECT_EQ(allocateCountsCapped({0.5, 0.3, 0.2}, 7, {100, 100, 100}), allocateCounts({0.5, 0.3, 0.2}, 7));
  // Excess passed on can fill a second region to its cap.
  EXPECT_EQ(allocateCountsCapped({4, 2, 1}, 12, {2, 3, 100}), (std::vector<std::int64_t>{2, 3, 7}));
  EXPECT_EQ(allocateCountsCapped({1, 1}, 5, {2, 3}), (std::vector<std::int64_t>{2, 3}));
  EXPECT_THROW(allocateCountsCapped({1, 1}, 6, {2, 3}), InvalidInput);
  EXPECT_THROW(allocateCountsCapped({1, 0}, 3, {2, 3}), InvalidInput);  // a weightless share takes nothing
}

TEST(Allocation, VolumeSharesSumToTotal) {
  const auto v = allocateVolume({0.1, 0.7, 0.2}, 0.3);
  EXPECT_DOUBLE_EQ(v[0] + v[1] + v[2], 0.3);
  EXPECT_NEAR(v[1], 0.21, 1e-15);
}

TEST(Allocation, BadWeightsAreRejected) {
  EXPECT_THROW(allocateCounts({1, -1}, 3), InvalidInput);
  EXPECT_THROW(allocateCounts({1, std::nan("")}, 3), InvalidInput);
  EXPECT_THROW(allocateCounts({0, 0}, 3), InvalidInput);
  EXPECT_THROW(allocateCounts({1}, -1), InvalidInput);
  EXPECT_THROW(allocateVolume({1}, -1.0), InvalidInput);
}

}  // namespace
}  // namespace clutter

namespace clutter {
namespace {

TEST(Allocation, HugeWeightsDoNotOverflowTheirSum) {
  EXPECT_EQ(allocateCounts({1e308, 1e308, 1e307}, 10), (std::vector<std::int64_t>{5, 5, 0}));
  const auto v = allocateVolume({1e308, 1e308}, 1.0);
  EXPECT_DOUBLE_EQ(v[0], 0.5);
  EXPECT_DOUBLE_EQ(v[1], 0.5);
}

TEST(Allocation, TotalsBeyondExactDoublesAreRejected) {
  const std::int64_t limit = std::int64_t{1} << 53;
  const auto shares = allocateCounts({1, 1, 2}, limit);
  EXPECT_EQ(shares[0] + shares[1] + shares[2], limit);
  EXPECT_THROW(allocateCounts({1, 1, 2}, limit + 1), InvalidInput);
}

}  // namespace
}  // namespace clutter
