#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "clutter/analysis.h"
#include "shapes.h"
#include "visibility.h"

namespace clutter {
namespace {

double nearestNeighbourSpread(const std::vector<Vec3>& p) {
  // Coefficient of variation of each point's nearest-neighbour distance.
  std::vector<double> d(p.size(), INFINITY);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j)
      if (i != j) d[i] = std::min(d[i], length(p[i] - p[j]));
  double mean = 0, var = 0;
  for (double x : d) mean += x / d.size();
  for (double x : d) var += (x - mean) * (x - mean) / d.size();
  return std::sqrt(var) / mean;
}

TEST(Visibility, SpiralPointsLieOnTheHemisphereAndSpreadEvenly) {
  for (int n : {10, 100, 400}) {
    const auto s = hemisphereSpiral(n);
    ASSERT_EQ(s.size(), static_cast<std::size_t>(n));
    double meanZ = 0;
    for (const Vec3& p : s) {
      EXPECT_NEAR(length(p), 1.0, 1e-12);
      EXPECT_GE(p.z, 0.0);
      meanZ += p.z / n;
    }
    EXPECT_NEAR(meanZ, 0.5, 0.02) << "uniform on a hemisphere has mean height 1/2";
    Random random(n);
    std::vector<Vec3> uniform;
    while (uniform.size() < s.size()) {
      const Vec3 q{random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(0, 1)};
      if (length(q) > 0.1 && length(q) <= 1) uniform.push_back(normalized(q));
    }
    const double spiral = nearestNeighbourSpread(s), random_ = nearestNeighbourSpread(uniform);
    EXPECT_LT(spiral, 0.2) << "n=" << n;
    EXPECT_LT(spiral, 0.5 * random_) << "n=" << n;
  }
}

// A closed cabinet (outer shell) with a shelf inside it, as one or two objects.
std::vector<SceneObject> cabinet(bool shelfSeparate) {
  SceneObject shell{"cabinet", test::box({0, 0, 0}, {1, 1, 1}), 1.0};
  PolygonMesh shelf;
  shelf.vertices = {{0.05, 0.05, 0.5}, {0.95, 0.05, 0.5}, {0.95, 0.95, 0.5}, {0.05, 0.95, 0.5}};
  test::addPolygon(shelf, {0, 1, 2, 3});
  if (!shelfSeparate) {
    const Index base = static_cast<Index>(shell.mesh.vertices.size());
    shell.mesh.vertices.insert(shell.mesh.vertices.end(), shelf.vertices.begin(), shelf.vertices.end());
    test::addPolygon(shell.mesh, {base, base + 1, base + 2, base + 3});
    return {shell};
  }
  return {shell, SceneObject{"shelf", shelf, 1.0}};
}

TEST(Visibility, ARaySaysWhetherItLeavesAClosedObject) {
  const PolygonMesh box = test::box({0, 0, 0}, {1, 1, 1});
  RayScene scene;
  scene.addMesh(box.vertices, triangulate(box));
  scene.commit();
  bool leaving = true;
  EXPECT_NEAR(scene.firstHit({0.5, 0.5, 2}, {0, 0, -1}, &leaving), 1, 1e-6);
  EXPECT_FALSE(leaving) << "onto its top from above";
  EXPECT_NEAR(scene.firstHit({0.5, 0.5, 0.5}, {0, 0, -1}, &leaving), 0.5, 1e-6);
  EXPECT_TRUE(leaving) << "onto its bottom from inside";
  EXPECT_NEAR(scene.firstHit({0.5, 0.5, 0.5}, {0, 0, 1}, &leaving), 0.5, 1e-6);
  EXPECT_TRUE(leaving) << "onto its top from inside";
}

TEST(Visibility, ARayWithAReachFindsTheSameHitWithinIt) {
  const PolygonMesh box = test::box({0, 0, 0}, {1, 1, 1});
  RayScene scene;
  scene.addMesh(box.vertices, triangulate(box));
  scene.commit();
  const Vec3 origin{0.3, 0.7, 1.37}, down{0, 0, -1};
  const double far = scene.firstHit(origin, down);
  ASSERT_NEAR(far, 0.37, 1e-6);
  // Bit for bit, up to a reach exactly at the hit (a caller's rounding of it), and missed short of it.
  EXPECT_EQ(scene.firstHit(origin, down, nullptr, 10.0), far);
  EXPECT_EQ(scene.firstHit(origin, down, nullptr, far), far);
  EXPECT_EQ(scene.firstHit(origin, {0, 0, -2}, nullptr, far), far) << "the reach is a distance, not a ray parameter";
  EXPECT_EQ(scene.firstHit(origin, down, nullptr, 0.3), INFINITY);
}

TEST(Visibility, ShelfInsideClosedBoxIsHiddenAndTopIsSeen) {
  // As one object, and as a separate shelf object that only the carcass around it hides.
  for (bool separate : {false, true})
    for (HemisphereMode mode : {HemisphereMode::Furniture, HemisphereMode::Scene}) {
      AnalysisSettings s;
      s.weighting.visibilityRays = 100;
      s.weighting.use = VisibilityUse::Weight;
      s.hemisphere = mode;
      const SceneAnalysis a = analyseScene(cabinet(separate), s);
      ASSERT_EQ(a.regions.size(), 1u);
      EXPECT_NEAR(a.regions[0].region.centroid.z, 1.0, 1e-12);
      EXPECT_GE(a.regions[0].visibility, 0.95);
      ASSERT_EQ(a.dropped.size(), 1u);
      EXPECT_NEAR(a.dropped[0].region.centroid.z, 0.5, 1e-12);
      EXPECT_LE(a.dropped[0].visibility, 0.02);
      EXPECT_NE(a.dropped[0].score.dropReason.find("visibility"), std::string::npos);
      EXPECT_NEAR(a.dropped[0].clearance, 0.5, 1e-4);
    }
}

TEST(Visibility, RoomShellDoesNotBecomeTheFurniture) {
  // A closed room around a table is a room shell: it hides nothing, so the table top stays
  // visible in furniture and in scene mode (whose hemisphere leaves the room out).
  std::vector<SceneObject> objects{{"room", test::box({-3, -3, -0.1}, {4, 4, 2.6}), 0.0},
                                   {"table", test::box({0, 0, 0}, {1, 0.6, 0.7}), 1.0}};
  AnalysisSettings s;
  s.weighting.visibilityRays = 64;
  EXPECT_EQ(analyseScene(objects, s).regions.size(), 1u);
  s.hemisphere = HemisphereMode::Scene;
  EXPECT_EQ(analyseScene(objects, s).regions.size(), 1u);
}

TEST(Visibility, LocalHemisphereSeesTheShelfFromInside) {
  // Local mode only tests the space just above the region, which is open inside the cabinet.
  AnalysisSettings s;
  s.weighting.visibilityRays = 100;
  s.hemisphere = HemisphereMode::Local;
  const SceneAnalysis a = analyseScene(cabinet(false), s);
  EXPECT_EQ(a.regions.size(), 2u);
}

TEST(Visibility, AShelfIsSeenFromTheRoomNotFromBehindItsWall) {
  // Boards against a wall at +y, in a room shell (which the visibility leaves out, but which
  // blocks the view from outside it), and a table in the open: the boards are seen from -y, the
  // table alike from all round, so it names no side. The lower board of the cubby, 12 cm under
  // the upper one, is seen by few rays, but from the room alone: its side is as clear.
  PolygonMesh room, cubby;
  test::addBox(room, {-3, -3, -0.1}, {3, 3, 2.6}, true);
  test::addBox(cubby, {1.5, 2.7, 0.40}, {2.7, 3.0, 0.42});
  test::addBox(cubby, {1.5, 2.7, 0.54}, {2.7, 3.0, 0.56});
  const std::vector<SceneObject> objects{{"room", room, 0.0},
                                         {"shelf", test::box({0, 2.7, 0.98}, {1.2, 3.0, 1.0}), 1.0},
                                         {"cubby", cubby, 1.0},
                                         {"table", test::box({-0.5, -0.5, 0}, {0.5, 0.5, 0.7}), 1.0}};
  AnalysisSettings s;
  s.weighting.visibilityRays = 64;
  s.weighting.visibilityThreshold = 0.01;
  const SceneAnalysis a = analyseScene(objects, s);
  ASSERT_EQ(a.regions.size(), 4u);
  for (const AnalysedRegion& r : a.regions) {
    const Vec3 side{r.seenFrom.x, r.seenFrom.y, 0};
    const std::string& name = objects[r.region.objectIndex].name;
    if (name == "table") {
      EXPECT_LT(length(side), 0.1) << "seen alike from all round";
      continue;
    }
    const bool under = r.region.centroid.z < 0.5;
    EXPECT_GT(length(side), under ? 0.5 : 0.2) << name;
    EXPECT_LT(normalized(side).y, -0.9) << name << " seen from the room";
    EXPECT_GT(r.seenFrom.z, 0.1) << name << " and from above";
  }
}

TEST(Visibility, ClearanceIsTheGapToTheNextSurfaceAbove) {
  RayScene scene;
  PolygonMesh floor = test::grid(2, 1.0, 0.0, false);
  PolygonMesh lid = test::grid(2, 1.0, 0.3, false);
  scene.addMesh(floor.vertices, triangulate(floor));
  scene.addMesh(lid.vertices, triangulate(lid));
  scene.commit();
  const EdgeMesh e(floor, 1e-6);
  const auto r = findRegions(floor, e, 0, 0.2);
  ASSERT_EQ(r.size(), 1u);
  const RegionSampler sampler(floor, r[0]);
  Random random(1);
  EXPECT_NEAR(regionClearance(scene, sampler, 16, 1e-6, random), 0.3, 1e-5);

  RayScene open;
  open.addMesh(floor.vertices, triangulate(floor));
  open.commit();
  EXPECT_TRUE(std::isinf(regionClearance(open, sampler, 16, 1e-6, random)));
}

}  // namespace
}  // namespace clutter
