#include "clutter/weighting.h"

#include <algorithm>

#include "detail/format.h"

namespace clutter {

using detail::format;

void dropSmallRegions(std::vector<RegionScore>& regions, const WeightingSettings& settings) {
  const double minimum = settings.notionalMinArea;
  for (RegionScore& r : regions)
    if (r.dropReason.empty() && r.area < minimum)
      r.dropReason = format("area %.9g is below the minimum area %.9g", r.area, minimum);
}

void weighRegions(std::vector<RegionScore>& regions, const WeightingSettings& settings) {
  for (RegionScore& r : regions) {
    if (!r.dropReason.empty()) continue;
    if (r.visibility < settings.visibilityThreshold)
      r.dropReason = format("visibility %.3g is below the threshold %.3g", r.visibility, settings.visibilityThreshold);
    else if (!(r.attraction > 0))
      r.dropReason = "attraction is 0";
  }
  double largest = 0;
  for (const RegionScore& r : regions)
    if (r.dropReason.empty()) largest = std::max(largest, r.area);
  const bool byVisibility = settings.visibilityWeights();
  for (RegionScore& r : regions) {
    // largest is 0 only when every kept region has no area (min_area 0 allows it): weight 0, not NaN.
    const double share = largest > 0 ? r.area / largest : 0.0;
    r.weight = r.dropReason.empty() ? share * (byVisibility ? r.visibility : 1.0) * r.attraction : 0.0;
  }
}

}  // namespace clutter
