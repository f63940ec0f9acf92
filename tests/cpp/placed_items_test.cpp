// The placed-item store (physics_parts.h): its grid's queries answer as a pass over every item in
// id order does, and an item's hull collider is its own whatever was made before it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hull.h"
#include "items.h"
#include "physics_parts.h"

namespace clutter::detail {
namespace {

// The store's batch query asked at one point (test::surfaceAt).
double surfaceBelow(const PlacedItems& store, double x, double y, double top, double bottom, bool* carries) {
  return test::surfaceAt([&](auto&&... a) { store.surfacesBelow(a...); }, x, y, top, bottom, carries);
}

Body boxAt(const Vec3& centre, const Vec3& half, double yaw, bool carries) {
  Body b;
  b.box = {centre, Quat::fromAxisAngle(kWorldUp, yaw), half};
  b.carries.fill(carries);
  return b;
}

TEST(PlacedItems, OfEquallyHighItemsTheFirstPlacedAnswersWhateverOrderItsCellsHoldThem) {
  PlacedItems store;
  store.gridCell = 0.1;
  const Vec3 centre{0, 0, 0.5}, half{0.05, 0.05, 0.01};
  for (int i = 0; i < 3; ++i) {
    const Body b = boxAt(centre, half, 0, i != 0);  // only the first carries nothing
    store.items.push_back(makeItem(b, {centre, {}}, CollisionShape::Box));
    store.index(i);
  }
  store.move(0, {centre, {}});
  store.move(2, {centre, {}});  // its cells list 1, 0, 2: neither the first listed nor the last is 0
  bool carries = true;
  EXPECT_NEAR(surfaceBelow(store, 0, 0, 1.0, 0.0, &carries), 0.51, 1e-12);
  EXPECT_FALSE(carries) << "item 0, the first placed, answers";
  carries = true;
  EXPECT_NEAR(store.highestUnder({{0.02, 0, 0.7}, {}, half}, 1.0, &carries), 0.51, 1e-12);
  EXPECT_FALSE(carries);
}

TEST(PlacedItems, QueriesAnswerAsAPassOverEveryItem) {
  PlacedItems store;
  store.gridCell = 0.05;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> at(-0.5, 0.5), size(0.005, 0.08), yaw(0, 2 * M_PI);
  for (int i = 0; i < 300; ++i) {
    // A third share one level, unturned, so that their tops tie exactly; every 50th is large
    // enough for the oversized list.
    const bool level = i % 3 == 0;
    const double z = level ? 0.3 : 0.1 + 0.4 * (at(rng) + 0.5);
    const Body b = boxAt({at(rng), at(rng), z - 0.01}, {i % 50 == 0 ? 1.0 : size(rng), size(rng), 0.01},
                         level ? 0 : yaw(rng), i % 2 == 0);
    store.items.push_back(makeItem(b, {b.box.centre, b.box.rotation}, CollisionShape::Box));
    store.index(i);
  }
  for (int i = 0; i < 300; i += 7) {  // a moved item goes to the back of its cells' lists
    const PlacedItem& item = store.items[static_cast<std::size_t>(i)];
    store.move(i, {item.box.centre + Vec3{0.01, 0, 0}, item.box.rotation});
  }
  // Each item's own answer, from a store that holds it alone.
  std::vector<PlacedItems> alone(store.items.size());
  for (std::size_t i = 0; i < alone.size(); ++i) {
    alone[i].gridCell = store.gridCell;
    alone[i].items.push_back(store.items[i]);
    alone[i].index(0);
  }
  for (int q = 0; q < 400; ++q) {
    const double x = at(rng), y = at(rng);
    // The highest surface, the first placed of equals.
    double want = -INFINITY;
    bool wantCarries = true;
    for (PlacedItems& one : alone) {
      bool c = true;
      const double h = surfaceBelow(one, x, y, 1.0, 0.0, &c);
      if (h > want) want = h, wantCarries = c;
    }
    bool carries = true;
    ASSERT_EQ(surfaceBelow(store, x, y, 1.0, 0.0, &carries), want) << "at " << x << ", " << y;
    if (std::isfinite(want)) {
      ASSERT_EQ(carries, wantCarries) << "at " << x << ", " << y;
    }
    // At a footprint's samples at once (5 x 5 over 12 cm, as land() asks), each as alone.
    std::vector<std::array<double, 2>> samples;
    for (int u = -2; u <= 2; ++u)
      for (int v = -2; v <= 2; ++v) samples.push_back({x + 0.03 * u, y + 0.03 * v});
    std::vector<double> heights;
    std::vector<char> carried;
    store.surfacesBelow(samples, 1.0, 0.0, heights, carried);
    ASSERT_EQ(heights.size(), samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
      double sampleWant = -INFINITY;
      bool sampleCarries = true;
      for (PlacedItems& one : alone) {
        bool c = true;
        const double h = surfaceBelow(one, samples[k][0], samples[k][1], 1.0, 0.0, &c);
        if (h > sampleWant) sampleWant = h, sampleCarries = c;
      }
      ASSERT_EQ(heights[k], sampleWant) << "at sample " << k << " of " << x << ", " << y;
      if (std::isfinite(sampleWant)) {
        ASSERT_EQ(static_cast<bool>(carried[k]), sampleCarries);
      }
    }
    // The highest item whose footprint overlaps the box's, the first placed of equals.
    const OrientedBox box{{x, y, 0.9}, Quat::fromAxisAngle(kWorldUp, yaw(rng)), {size(rng), size(rng), 0.01}};
    double top = -INFINITY;
    wantCarries = true;
    for (const PlacedItem& item : store.items)
      if (item.bounds.max.z <= 0.95 && item.bounds.max.z > top &&
          convexPolygonsOverlap2D(footprintHull(box), footprintHull(item.box)))
        top = item.bounds.max.z, wantCarries = item.carries;
    carries = true;
    ASSERT_EQ(store.highestUnder(box, 0.95, &carries), top);
    if (std::isfinite(top)) {
      ASSERT_EQ(carries, wantCarries) << "under " << x << ", " << y;
    }
  }
}

TEST(PlacedItems, AnItemsHullColliderIsItsOwnWhateverWasMadeBefore) {
  const std::vector<Vec3> cube{{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {1, 1, -1},
                               {-1, -1, 1},  {1, -1, 1},  {-1, 1, 1},  {1, 1, 1}};
  Body a = boxAt({0, 0, 1}, {1, 1, 1}, 0, true), b = a;
  a.hull = cube;
  b.hull = cube;
  b.hull[7] = {0.5, 0.5, 0.5};  // as many points, so a memo must look at them
  const Pose pose{{0, 0, 1}, {}};
  const PlacedItem first = makeItem(a, pose, CollisionShape::ConvexHull);
  const PlacedItem other = makeItem(b, pose, CollisionShape::ConvexHull);
  const PlacedItem again = makeItem(a, pose, CollisionShape::ConvexHull);
  EXPECT_NE(other.hull.points, first.hull.points);
  EXPECT_EQ(again.hull.points, first.hull.points);
  EXPECT_EQ(again.hull.planes, first.hull.planes);
  EXPECT_EQ(again.hull.polygons, first.hull.polygons);
  const ConvexHull direct = convexHull(b.hull);
  EXPECT_EQ(other.hull.points.size(), 3 * direct.vertices.size());
  EXPECT_EQ(other.hull.polygons.size(), 4 * direct.triangles.size());
}

TEST(PlacedItems, AHullColliderMadeRecentlyIsNotMadeAgain) {
  // Items of a library's few models alternate: each model's hull is made once, not at each turn.
  Body a = boxAt({0, 0, 1}, {1, 1, 1}, 0, true), b = a;
  // Hulls of their own, so that no other test has made them on this thread.
  a.hull = {{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {-1, 1, 1}, {1, 1, 1}};
  for (Vec3& p : a.hull) p = p * 0.37;
  b.hull = a.hull;
  b.hull[7] = {0.2, 0.2, 0.2};
  const std::size_t vertices = convexHull(b.hull).vertices.size();
  const Pose pose{{0, 0, 1}, {}};
  const std::size_t before = hullCollidersMade();
  const PlacedItem first = makeItem(a, pose, CollisionShape::ConvexHull);
  for (int turn = 0; turn < 5; ++turn) {
    EXPECT_EQ(makeItem(b, pose, CollisionShape::ConvexHull).hull.points.size(), 3 * vertices);
    EXPECT_EQ(makeItem(a, pose, CollisionShape::ConvexHull).hull.planes, first.hull.planes);
  }
  EXPECT_EQ(hullCollidersMade() - before, 2u);
}

}  // namespace
}  // namespace clutter::detail
