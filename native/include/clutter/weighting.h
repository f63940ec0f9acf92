#pragma once
// Region weights (paper 3.3): area over the largest kept area, times visibility when it is
// trusted, times the region's attraction; regions below the area or visibility thresholds, or of
// attraction 0, drop out. Tags weigh again with F_A, then scale by region overrides (applyTags).
#include <string>
#include <vector>

namespace clutter {

enum class VisibilityUse {
  Dismiss,   // few rays: visibility only drops regions below the threshold
  Weight,    // many rays: visibility also scales the weight
  Automatic  // Weight from kWeightingRays rays on, else Dismiss
};
constexpr int kWeightingRays = 64;

struct WeightingSettings {
  double notionalMinArea = 0.01;  // in notional units squared
  double visibilityThreshold = 0.1;
  VisibilityUse use = VisibilityUse::Automatic;
  int visibilityRays = 16;

  bool visibilityWeights() const {
    return use == VisibilityUse::Weight || (use == VisibilityUse::Automatic && visibilityRays >= kWeightingRays);
  }
};

// What the weighting needs of each region, and what it decides.
struct RegionScore {
  double area = 0;
  double visibility = 1;
  double attraction = 1;   // the object's (1 for furniture, 0 for an obstacle), times its tag's F_A
  double weight = 0;       // a region override's weight_scale multiplies it afterwards
  std::string dropReason;  // empty while kept
};

// Drops regions below the minimum area (reason recorded); visibility need not be known yet.
void dropSmallRegions(std::vector<RegionScore>& regions, const WeightingSettings& settings);
// Drops regions below the visibility threshold or with no attraction, and weighs the rest.
void weighRegions(std::vector<RegionScore>& regions, const WeightingSettings& settings);

}  // namespace clutter
