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

// Volume shares proportional to weights whose sum equals `total` (the rounding residue goes to
// the share with the largest weight).
std::vector<double> allocateVolume(const std::vector<double>& weights, double total);

}  // namespace clutter
