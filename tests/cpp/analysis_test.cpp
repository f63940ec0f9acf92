#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>

#include "clutter/analysis.h"
#include "clutter/errors.h"
#include "shapes.h"

namespace clutter {
namespace {

std::vector<SceneObject> room() {
  std::vector<SceneObject> objects;
  PolygonMesh table;
  test::addBox(table, {0, 0, 0.7}, {1.2, 0.6, 0.75});
  for (double x : {0.0, 1.15})
    for (double y : {0.0, 0.55}) test::addBox(table, {x, y, 0}, {x + 0.05, y + 0.05, 0.7});
  objects.push_back({"table", table, 1.0});
  objects.push_back({"crate", test::box({2, 0, 0}, {2.5, 0.5, 0.4}), 0.5});
  objects.push_back({"floor", test::grid(8, 4.0, 0.0, true), 1.0});
  return objects;
}

void expectSame(const SceneAnalysis& a, const SceneAnalysis& b) {
  ASSERT_EQ(a.regions.size(), b.regions.size());
  ASSERT_EQ(a.dropped.size(), b.dropped.size());
  for (std::size_t i = 0; i < a.regions.size(); ++i) {
    EXPECT_EQ(a.regions[i].region.polygons, b.regions[i].region.polygons);
    EXPECT_EQ(std::memcmp(&a.regions[i].visibility, &b.regions[i].visibility, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.regions[i].clearance, &b.regions[i].clearance, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.regions[i].score.weight, &b.regions[i].score.weight, sizeof(double)), 0);
  }
}

TEST(Analysis, TableWithClosedLegsKeepsOnlyItsTop) {
  AnalysisSettings s;
  const SceneAnalysis a = analyseScene(room(), s);
  ASSERT_EQ(a.regions.size(), 3u);  // table top, crate top, floor
  EXPECT_NEAR(a.regions[0].region.centroid.z, 0.75, 1e-12);
  EXPECT_TRUE(std::isinf(a.regions[0].clearance));
  // The floor region is the largest, so weight 1; the crate has attraction 0.5.
  EXPECT_DOUBLE_EQ(a.regions[2].score.weight, 1.0);
  EXPECT_NEAR(a.regions[0].score.weight, 0.72 / 16.0, 1e-12);
  EXPECT_NEAR(a.regions[1].score.weight, 0.5 * 0.25 / 16.0, 1e-12);
  // Four leg tops, too small (and hidden under the top).
  ASSERT_EQ(a.dropped.size(), 4u);
  for (const auto& d : a.dropped) EXPECT_NE(d.score.dropReason.find("area"), std::string::npos);
}

TEST(Analysis, DeterministicForASeedWhateverTheThreads) {
  AnalysisSettings s;
  s.weighting.visibilityRays = 100;
  s.seed = 42;
  s.threads = 1;
  const SceneAnalysis one = analyseScene(room(), s);
  s.threads = 2;
  const SceneAnalysis two = analyseScene(room(), s);
  expectSame(one, two);
  expectSame(one, analyseScene(room(), s));
}

TEST(Analysis, CancelledContextThrowsAndProgressCompletes) {
  Context done;
  analyseScene(room(), AnalysisSettings{}, &done);
  EXPECT_DOUBLE_EQ(done.progress(), 1.0);
  Context cancelled;
  cancelled.cancel();
  EXPECT_THROW(analyseScene(room(), AnalysisSettings{}, &cancelled), Cancelled);
}

TEST(Analysis, BadSettingsAndObjectsAreInvalidInput) {
  AnalysisSettings s;
  s.phiDegrees = 90;
  EXPECT_THROW(analyseScene(room(), s), InvalidInput);
  s = AnalysisSettings{};
  s.weighting.sceneScale = 0;
  EXPECT_THROW(analyseScene(room(), s), InvalidInput);
  EXPECT_THROW(analyseScene({}, AnalysisSettings{}), InvalidInput);
  auto objects = room();
  objects[1].attraction = -1;
  EXPECT_THROW(analyseScene(objects, AnalysisSettings{}), InvalidInput);
}

}  // namespace
}  // namespace clutter
