#include "allocation.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "clutter/errors.h"

namespace clutter {

namespace {

// Checks the weights and returns them divided by the largest, so that their sum cannot
// overflow however large they are.
std::vector<double> normalisedWeights(const std::vector<double>& weights, bool needPositive) {
  double largest = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0)
      throw InvalidInput("weight " + std::to_string(i) + " is " + std::to_string(weights[i]) +
                         "; weights must be finite and >= 0");
    largest = std::max(largest, weights[i]);
  }
  if (needPositive && !(largest > 0)) throw InvalidInput("the weights sum to 0, so nothing can be allocated");
  std::vector<double> out(weights.size(), 0.0);
  if (largest > 0)
    for (std::size_t i = 0; i < weights.size(); ++i) out[i] = weights[i] / largest;
  return out;
}

}  // namespace

std::vector<std::int64_t> allocateCounts(const std::vector<double>& rawWeights, std::int64_t total) {
  if (total < 0) throw InvalidInput("the total to allocate is negative");
  // Beyond 2^53 a double no longer holds every count, so shares could not be exact.
  if (total > (std::int64_t{1} << 53)) throw InvalidInput("the total to allocate must be at most 2^53");
  const std::vector<double> weights = normalisedWeights(rawWeights, total > 0);
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  std::vector<std::int64_t> shares(weights.size(), 0);
  if (total == 0) return shares;
  std::vector<double> remainder(weights.size());
  std::int64_t given = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const double exact = static_cast<double>(total) * (weights[i] / sum);
    shares[i] = static_cast<std::int64_t>(std::floor(exact));
    remainder[i] = exact - static_cast<double>(shares[i]);
    given += shares[i];
  }
  std::vector<std::size_t> order(weights.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return remainder[a] > remainder[b]; });
  // Floating error can leave `given` a unit off either way; the loop below settles it exactly.
  for (std::size_t k = 0; given < total; k = (k + 1) % order.size()) {
    if (weights[order[k]] > 0) {
      ++shares[order[k]];
      ++given;
    }
  }
  for (std::size_t k = order.size(); given > total;) {
    k = (k + order.size() - 1) % order.size();
    if (shares[order[k]] > 0) {
      --shares[order[k]];
      --given;
    }
  }
  return shares;
}

std::vector<std::int64_t> allocateCountsCapped(const std::vector<double>& weights, std::int64_t total,
                                               const std::vector<std::int64_t>& caps) {
  if (caps.size() != weights.size()) throw InvalidInput("one cap per weight is needed");
  std::int64_t room = 0;
  for (std::size_t i = 0; i < caps.size(); ++i)
    if (weights[i] > 0) room += std::max<std::int64_t>(0, caps[i]);
  if (total > room)
    throw InvalidInput("the total " + std::to_string(total) + " is more than the caps hold (" + std::to_string(room) +
                       ")");
  std::vector<double> open = weights;  // the weights of the shares not yet at their caps
  std::vector<std::int64_t> shares(weights.size(), 0);
  for (std::int64_t left = total;;) {
    const std::vector<std::int64_t> split = allocateCounts(open, left);
    bool capped = false;
    for (std::size_t i = 0; i < split.size(); ++i)
      if (open[i] > 0 && split[i] >= caps[i]) {
        shares[i] = std::max<std::int64_t>(0, caps[i]);
        left -= shares[i];
        open[i] = 0;
        capped = true;
      }
    if (!capped) {
      for (std::size_t i = 0; i < split.size(); ++i)
        if (open[i] > 0) shares[i] = split[i];
      return shares;
    }
    if (left == 0) return shares;
  }
}

std::vector<double> allocateVolume(const std::vector<double>& rawWeights, double total) {
  if (!std::isfinite(total) || total < 0) throw InvalidInput("the volume to allocate must be finite and >= 0");
  const std::vector<double> weights = normalisedWeights(rawWeights, total > 0);
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  std::vector<double> shares(weights.size(), 0.0);
  if (total == 0) return shares;
  double given = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    shares[i] = total * (weights[i] / sum);
    given += shares[i];
  }
  const std::size_t largest =
      static_cast<std::size_t>(std::max_element(weights.begin(), weights.end()) - weights.begin());
  shares[largest] += total - given;
  return shares;
}

}  // namespace clutter
