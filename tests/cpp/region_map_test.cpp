// RegionMap: a region's 2.5D grid of support, ceiling and what stands there (DESIGN.md data flow
// step 4), kept as items are committed; whether an item still has room, and what a region holds.
#include "region_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clutter/mesh.h"
#include "shapes.h"
#include "visibility.h"

namespace clutter {
namespace {

// The square [0, side]^2 at height z, as a region's outline, and its bounds.
RegionShape square(double side, double z) {
  RegionShape s;
  s.height = z;
  s.loops = {{{0, 0}, {side, 0}, {side, side}, {0, side}}};
  return s;
}
Bounds squareBounds(double side, double z) {
  Bounds b;
  b.extend({0, 0, z});
  b.extend({side, side, z});
  return b;
}
OrientedBox boxAt(double x, double y, double bottom, const Vec3& half) {
  return {{x, y, bottom + half.z}, Quat{}, half};
}
RegionMap::Footprint footprintOf(const OrientedBox& box) {
  const std::array<Vec3, 8> c = box.corners();
  return RegionMap::Footprint::of({c.begin(), c.end()});
}

TEST(RegionMap, CellsUnderACommittedBoxTakeItsTop) {
  RegionMap map(square(1, 0.5), squareBounds(1, 0.5), 0.02, 0, 0.4, 0.5);
  EXPECT_EQ(map.columns(), 50);
  EXPECT_EQ(map.cellAt(0.5, 0.5)->standing, RegionMap::kFurniture);
  EXPECT_DOUBLE_EQ(map.cellAt(0.5, 0.5)->support, 0.5);
  EXPECT_DOUBLE_EQ(map.cellAt(0.5, 0.5)->ceiling, 0.9);  // the clearance, without rays
  map.commit(footprintOf(boxAt(0.5, 0.5, 0.5, {0.1, 0.1, 0.05})), 7, false);
  const RegionMap::Cell* under = map.cellAt(0.55, 0.45);
  EXPECT_EQ(under->standing, 7);
  EXPECT_NEAR(under->support, 0.6, 1e-12);
  EXPECT_FALSE(under->carries);
  EXPECT_EQ(map.cellAt(0.65, 0.5)->standing, RegionMap::kFurniture);  // beside it
  EXPECT_DOUBLE_EQ(map.cellAt(0.65, 0.5)->support, 0.5);
  // A lower item under the first leaves the top as it was; one above the ceiling (on the shelf
  // over this region) leaves the cells alone.
  map.commit(footprintOf(boxAt(0.5, 0.5, 0.5, {0.05, 0.05, 0.02})), 8, true);
  EXPECT_EQ(map.cellAt(0.5, 0.5)->standing, 7);
  map.commit(footprintOf(boxAt(0.3, 0.3, 0.95, {0.05, 0.05, 0.02})), 9, true);
  EXPECT_EQ(map.cellAt(0.3, 0.3)->standing, RegionMap::kFurniture);
}

TEST(RegionMap, TurnedBoxCoversItsFootprintOnly) {
  RegionMap map(square(1, 0), squareBounds(1, 0), 0.01, 0, INFINITY, 0.5);
  OrientedBox b = boxAt(0.5, 0.5, 0, {0.2, 0.02, 0.02});
  b.rotation = Quat::fromAxisAngle(kWorldUp, M_PI / 4);
  map.commit(footprintOf(b), 0, true);
  EXPECT_EQ(map.cellAt(0.6, 0.6)->standing, 0);                      // along its diagonal
  EXPECT_EQ(map.cellAt(0.6, 0.4)->standing, RegionMap::kFurniture);  // across it
}

TEST(RegionMap, NoCellUnderWhatStandsOnTheRegionIsOpen) {
  // A closed box 0.1 high standing on the region's left half: the rays from its cells start inside
  // it, and its top, which they meet, is no ceiling of open room under it.
  const PolygonMesh box = test::box({0, 0, 0}, {0.5, 1, 0.1});
  RayScene scene;
  scene.addMesh(box.vertices, triangulate(box));
  scene.commit();
  RegionMap map(square(1, 0), squareBounds(1, 0), 0.02, 0, INFINITY, 0.5, &scene, 1e-6);
  const RegionMap::Cell* under = map.cellAt(0.25, 0.5);
  EXPECT_LE(under->ceiling - under->support, 1e-9);
  EXPECT_TRUE(std::isinf(map.cellAt(0.75, 0.5)->ceiling));
  // An item whose square (0.57 m) fits on the region but not on its open half has no room.
  EXPECT_TRUE(RegionMap(square(1, 0), squareBounds(1, 0), 0.02, 0, INFINITY, 0.5).roomFor({0.8, 0.8, 0.05}));
  EXPECT_FALSE(map.roomFor({0.8, 0.8, 0.05}));
  EXPECT_TRUE(map.roomFor({0.6, 0.6, 0.05}));
}

TEST(RegionMap, CeilingFollowsTheSceneAboveEachCell) {
  // A shelf board 0.3 above the left half of the region, nothing over the right half.
  RayScene scene;
  scene.addMesh({{0, 0, 0.3}, {0.5, 0, 0.3}, {0.5, 1, 0.3}, {0, 1, 0.3}}, {{0, 1, 2}, {0, 2, 3}});
  scene.commit();
  RegionMap map(square(1, 0), squareBounds(1, 0), 0.05, 0, INFINITY, 0.5, &scene, 1e-6);
  EXPECT_NEAR(map.cellAt(0.2, 0.5)->ceiling, 0.3, 1e-6);
  EXPECT_TRUE(std::isinf(map.cellAt(0.8, 0.5)->ceiling));
  // A region's measured clearance caps every cell's.
  RegionMap capped(square(1, 0), squareBounds(1, 0), 0.05, 0, 0.2, 0.5, &scene, 1e-6);
  EXPECT_NEAR(capped.cellAt(0.8, 0.5)->ceiling, 0.2, 1e-12);
  // Too thick for under the shelf, it still has room on the right; under a lower board, none.
  EXPECT_TRUE(map.roomFor({0.2, 0.2, 0.4}));
  EXPECT_FALSE(capped.roomFor({0.2, 0.2, 0.25}));
  EXPECT_TRUE(capped.roomFor({0.2, 0.2, 0.15}));
}

// A 0.5 m square tiled with 0.1 x 0.1 x 0.05 boxes: full once the last is in, unless they carry
// and a pile may grow on them.
TEST(RegionMap, RegionFilledWithBoxesIsFull) {
  const Vec3 half{0.05, 0.05, 0.025}, size = half * 2;
  for (const bool carries : {false, true}) {
    for (const double pile : {0.5, 0.03}) {
      RegionMap map(square(0.5, 0), squareBounds(0.5, 0), 0.01, 0, INFINITY, pile);
      int id = 0;
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
          EXPECT_TRUE(map.roomFor(size));
          map.commit(footprintOf(boxAt(0.05 + 0.1 * i, 0.05 + 0.1 * j, 0, half)), id++, carries);
        }
      // On boxes that carry, one more layer fits under a 0.5 m pile, not under 3 cm.
      EXPECT_EQ(map.roomFor(size), carries && pile > 0.1) << "carries " << carries << ", pile " << pile;
    }
  }
}

TEST(RegionMap, ANarrowGapIsNoRoom) {
  // Two boxes leave a 4 cm gap: no room for a 10 cm item, room for a 2 cm pencil box.
  RegionMap map(square(0.24, 0), squareBounds(0.24, 0), 0.005, 0, INFINITY, 0.5);
  map.commit(footprintOf(boxAt(0.05, 0.12, 0, {0.05, 0.12, 0.02})), 0, false);
  map.commit(footprintOf(boxAt(0.19, 0.12, 0, {0.05, 0.12, 0.02})), 1, false);
  EXPECT_FALSE(map.roomFor({0.1, 0.1, 0.05}));
  EXPECT_TRUE(map.roomFor({0.02, 0.15, 0.02}));
}

TEST(RegionMap, AnItemMayHangOverTheEdge) {
  // A 0.2 m square is too small for a 0.35 m tray inside it, not for one partly over its edge
  // (the placement allows that), which the margin lets the map see.
  const Vec3 tray{0.35, 0.35, 0.02};
  EXPECT_FALSE(RegionMap(square(0.2, 0), squareBounds(0.2, 0), 0.01, 0, INFINITY, 0.5).roomFor(tray));
  EXPECT_TRUE(RegionMap(square(0.2, 0), squareBounds(0.2, 0), 0.01, 0.3, INFINITY, 0.5).roomFor(tray));
}

TEST(RegionMap, CapacityIsWhatAPackingFits) {
  // A 1 m square fits 100 items of 0.1 x 0.2 x 0.05 standing on their 0.1 x 0.05 side in a square
  // packing; the map's count is within a cell's rounding of it, 2%.
  RegionMap map(square(1, 0), squareBounds(1, 0), 0.01, 0, INFINITY, 0.5);
  const std::int64_t capacity = map.capacity({{0.1, 0.05, 0.2}});
  EXPECT_NEAR(static_cast<double>(capacity), 200, 4);
  // Of two kinds, the smaller's count is the most it holds.
  EXPECT_EQ(map.capacity({{0.3, 0.3, 0.3}, {0.1, 0.05, 0.2}}), capacity);
  // Under a 0.15 m clearance they lie on their largest side: 100. Under 4 cm, none.
  RegionMap low(square(1, 0), squareBounds(1, 0), 0.01, 0, 0.15, 0.5);
  EXPECT_NEAR(static_cast<double>(low.capacity({{0.1, 0.05, 0.2}})), 100, 2);
  EXPECT_EQ(RegionMap(square(1, 0), squareBounds(1, 0), 0.01, 0, 0.04, 0.5).capacity({{0.1, 0.05, 0.2}}), 0);
  // With half of it covered by an item that carries nothing, half as many.
  map.commit(footprintOf(boxAt(0.25, 0.5, 0, {0.25, 0.5, 0.3})), 0, false);
  EXPECT_NEAR(static_cast<double>(map.capacity({{0.1, 0.05, 0.2}})), capacity / 2.0, 2);
}

TEST(RegionMap, CellIsAThirdOfTheMedianSmallestSide) {
  const Bounds small = squareBounds(1, 0);
  EXPECT_DOUBLE_EQ(regionMapCell({{0.03, 0.1, 0.2}, {0.3, 0.06, 0.1}, {0.2, 0.2, 0.09}}, small), 0.02);
  // A large region's grid keeps to kMaxRegionCells.
  const Bounds large = squareBounds(100, 0);
  const double cell = regionMapCell({{0.03, 0.1, 0.2}}, large);
  EXPECT_LE(std::pow(std::ceil(100 / cell), 2), static_cast<double>(kMaxRegionCells) * 1.01);
}

}  // namespace
}  // namespace clutter
