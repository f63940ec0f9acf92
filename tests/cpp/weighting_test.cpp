#include <gtest/gtest.h>

#include "clutter/weighting.h"

namespace clutter {
namespace {

std::vector<RegionScore> scores() {
  // area, visibility, attraction
  return {{2.0, 1.0, 1.0, 0, ""},   {1.0, 0.5, 1.0, 0, ""}, {1.0, 0.05, 1.0, 0, ""},
          {0.001, 1.0, 1.0, 0, ""}, {1.0, 1.0, 0.5, 0, ""}, {1.0, 1.0, 0.0, 0, ""}};
}

TEST(Weighting, DismissModeIgnoresVisibilityInWeight) {
  WeightingSettings s;
  s.use = VisibilityUse::Dismiss;
  auto r = scores();
  dropSmallRegions(r, s);
  weighRegions(r, s);
  EXPECT_DOUBLE_EQ(r[0].weight, 1.0);
  EXPECT_DOUBLE_EQ(r[1].weight, 0.5);
  EXPECT_NE(r[2].dropReason.find("visibility"), std::string::npos);
  EXPECT_NE(r[3].dropReason.find("area"), std::string::npos);
  EXPECT_DOUBLE_EQ(r[4].weight, 0.25);
  EXPECT_NE(r[5].dropReason.find("attraction"), std::string::npos);
}

TEST(Weighting, RegionsWithNoAreaWeighNothingRatherThanNaN) {
  // min_area 0 and visibility_threshold 0 keep a region of no area; alone, it must weigh 0.
  WeightingSettings s;
  s.notionalMinArea = 0;
  s.visibilityThreshold = 0;
  std::vector<RegionScore> r = {{0.0, 0.0, 1.0, 0, ""}};
  dropSmallRegions(r, s);
  weighRegions(r, s);
  EXPECT_EQ(r[0].weight, 0.0);
}

TEST(Weighting, WeightModeScalesByVisibility) {
  WeightingSettings s;
  s.use = VisibilityUse::Weight;
  auto r = scores();
  dropSmallRegions(r, s);
  weighRegions(r, s);
  EXPECT_DOUBLE_EQ(r[1].weight, 0.25);
}

TEST(Weighting, AutomaticTrustsVisibilityOnlyWithManyRays) {
  WeightingSettings s;
  s.visibilityRays = 10;
  EXPECT_FALSE(s.visibilityWeights());
  s.visibilityRays = 100;
  EXPECT_TRUE(s.visibilityWeights());
}

TEST(Weighting, RegionsBelowTheMinimumAreaDrop) {
  WeightingSettings s;
  s.notionalMinArea = 1;
  std::vector<RegionScore> r{{0.99, 1, 1, 0, ""}, {1.01, 1, 1, 0, ""}};
  dropSmallRegions(r, s);
  EXPECT_FALSE(r[0].dropReason.empty());
  EXPECT_TRUE(r[1].dropReason.empty());
}

}  // namespace
}  // namespace clutter
