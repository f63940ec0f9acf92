// RegionShape: a region's outline on XY, made from its boundary loops; inside tests and the
// nearest edge that containment and boundary alignment measure against.
#include "clutter/region_shape.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clutter/regions.h"

namespace clutter {
namespace {

// The square [-1, 1]^2 at height 0.3 with a square hole [-0.5, 0.5]^2, as a region stores it.
Region squareWithHole() {
  Region region;
  region.centroid = {0, 0, 0.3};
  region.boundaryLoops = {{{-1, -1, 0.3}, {1, -1, 0.3}, {1, 1, 0.3}, {-1, 1, 0.3}},
                          {{-0.5, -0.5, 0.3}, {-0.5, 0.5, 0.3}, {0.5, 0.5, 0.3}, {0.5, -0.5, 0.3}}};
  return region;
}

TEST(RegionShape, IsTheRegionsLoopsOnXYAtItsCentroidsHeight) {
  const RegionShape r = regionShape(squareWithHole());
  EXPECT_EQ(r.height, 0.3);
  ASSERT_EQ(r.loops.size(), 2u);
  ASSERT_EQ(r.loops[0].size(), 4u);
  EXPECT_EQ(r.loops[0][1], (std::array<double, 2>{1, -1}));
  EXPECT_EQ(r.loops[1][2], (std::array<double, 2>{0.5, 0.5}));
}

TEST(RegionShape, ContainsWithHoleAndNearestEdge) {
  const RegionShape r = regionShape(squareWithHole());
  EXPECT_TRUE(r.contains(0.75, 0));
  EXPECT_FALSE(r.contains(0, 0));  // in the hole
  EXPECT_FALSE(r.contains(1.5, 0));
  std::array<double, 2> dir{};
  EXPECT_NEAR(r.nearestEdge(0.8, 0.1, &dir), 0.2, 1e-12);
  EXPECT_NEAR(std::fabs(dir[1]), 1.0, 1e-12);                        // the edge x = 1 runs along y
  EXPECT_NEAR(r.nearestEdge(0.6, 0.0, &dir), 0.1, 1e-12);            // the hole's edge x = 0.5
  EXPECT_NEAR(r.nearestEdge(2, 2, nullptr), std::sqrt(2.0), 1e-12);  // to a corner
  EXPECT_TRUE(std::isinf(RegionShape{}.nearestEdge(0, 0, &dir)));
  EXPECT_FALSE(RegionShape{}.contains(0, 0));
}

}  // namespace
}  // namespace clutter
