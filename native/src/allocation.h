#pragma once
// Splitting a total among regions in proportion to their weights.
#include <cstdint>
#include <vector>

namespace clutter {

// The most items one call may ask for: more is a mistake (units, a typo), not a night's work.
constexpr std::int64_t kMaxItemCount = 1000000;

// Integer shares that sum exactly to `total` (largest remainder; ties go to the lower index).
// Weights must be finite and >= 0, with a positive sum unless total is 0; total is at most 2^53.
std::vector<std::int64_t> allocateCounts(const std::vector<double>& weights, std::int64_t total);

// As allocateCounts, but no share passes its cap: a share that would is set at its cap, and the
// rest is split again among the others. The total must be at most the sum of the caps of the
// shares of positive weight.
std::vector<std::int64_t> allocateCountsCapped(const std::vector<double>& weights, std::int64_t total,
                                               const std::vector<std::int64_t>& caps);

// Volume shares proportional to weights whose sum equals `total` (the rounding residue goes to
// the share with the largest weight).
std::vector<double> allocateVolume(const std::vector<double>& weights, double total);

}  // namespace clutter
