#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "clutter/analysis.h"
#include "scenes.h"
#include "shapes.h"
#include "shells.h"

// Room trim (issue 21, item 4): baseboards, door frames, sills and rails belong to the room.
namespace clutter {
namespace {

std::vector<SceneObject> operator+(std::vector<SceneObject> a, const std::vector<SceneObject>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A baseboard along the wall face at `axis` = `face`, the room on the side of `inward`, from `lo`
// to `hi` along the wall: 12 mm thick, 10 cm tall, with a 6 mm step so its top is two up-facing
// strips of 0.03 m² per 5 m, regions in their own right.
PolygonMesh baseboard(int axis, double face, double inward, double lo, double hi) {
  PolygonMesh m;
  auto add = [&](double depth, double height) {
    const double near = std::min(face, face + inward * depth), far = std::max(face, face + inward * depth);
    if (axis == 0)
      test::addBox(m, {near, lo, 0}, {far, hi, height});
    else
      test::addBox(m, {lo, near, 0}, {hi, far, height});
  };
  add(0.012, 0.08);
  add(0.006, 0.1);
  return m;
}

// A door frame (two jambs and a head, 6 cm wide, 2.1 m tall) from x = `across0` to `across1`,
// for a door 0.9 m wide from y = y0.
PolygonMesh doorFrame(double across0, double across1, double y0) {
  PolygonMesh m;
  test::addBox(m, {across0, y0 - 0.06, 0}, {across1, y0, 2.1});
  test::addBox(m, {across0, y0 + 0.9, 0}, {across1, y0 + 0.96, 2.1});
  test::addBox(m, {across0, y0, 2.04}, {across1, y0 + 0.9, 2.1});
  return m;
}

// Trim for the 5 x 5 x 2.7 m room of scenes.h whose wall faces are at +-2.5: baseboards on the
// four walls (the east one broken by a door), a door frame and its door in the east wall, a
// window sill and a picture rail on the south wall. `wall` is the walls' thickness (0: one face).
std::vector<SceneObject> trim(double wall) {
  std::vector<SceneObject> out{
      {"baseboard_n", baseboard(1, 2.5, -1, -2.5, 2.5), 1.0},
      {"baseboard_s", baseboard(1, -2.5, 1, -2.5, 2.5), 1.0},
      {"baseboard_w", baseboard(0, -2.5, 1, -2.5, 2.5), 1.0},
      {"baseboard_e1", baseboard(0, 2.5, -1, -2.5, -0.06), 1.0},
      {"baseboard_e2", baseboard(0, 2.5, -1, 0.96, 2.0), 1.0},  // a short length: skirting, no strip
      {"picture_rail", test::box({-2.5, -2.5, 2.3}, {2.5, -2.48, 2.34}), 1.0},
  };
  // Set into the wall, standing 3 cm out of it into the room (and out of its far side).
  out.push_back({"door_frame", doorFrame(2.47, 2.5 + wall + 0.03, 0.0), 1.0});
  out.push_back({"door", test::box({2.5, 0.0, 0}, {2.54, 0.9, 2.04}), 1.0});
  // A sill 1.2 m long: through the wall's thickness and 5 cm into the room.
  out.push_back({"sill", test::box({-0.6, -2.55 - wall, 0.9}, {0.6, -2.45, 0.93}), 1.0});
  return out;
}

std::set<std::string> shellNames(const SceneAnalysis& a, const std::vector<SceneObject>& objects) {
  std::set<std::string> out;
  for (Index i : a.shells) out.insert(objects[i].name);
  return out;
}

TEST(RoomTrim, BaseboardsDoorFramesSillsAndRailsBelongToTheRoomAndCarryNothing) {
  const auto furniture = test::roomFurniture();
  const SceneAnalysis bare = analyseScene(furniture, AnalysisSettings{});
  for (double wall : {0.0, 0.1}) {
    const auto room = wall == 0 ? std::vector{test::roomShell()} : test::roomSlabs();
    const auto parts = trim(wall);
    const auto objects = furniture + room + parts;  // furniture first keeps its ray streams
    const SceneAnalysis a = analyseScene(objects, AnalysisSettings{});
    const auto shells = shellNames(a, objects);
    for (const SceneObject& o : room + parts) EXPECT_TRUE(shells.count(o.name)) << o.name << ", walls " << wall;
    for (const AnalysedRegion& r : a.regions)
      EXPECT_LT(r.region.objectIndex, furniture.size())
          << objects[r.region.objectIndex].name << " carries a region at " << r.region.centroid.z << ", walls " << wall;
    // Every baseboard top was a region to drop, and the furniture's verdicts stay as without a room.
    std::size_t onTrim = 0;
    for (const AnalysedRegion& d : a.dropped)
      if (d.region.objectIndex >= furniture.size() + room.size() && d.score.area >= 0.01) {
        ++onTrim;
        EXPECT_NE(d.score.dropReason.find("room shell"), std::string::npos) << d.score.dropReason;
      }
    EXPECT_GE(onTrim, 10u) << "walls " << wall;
    ASSERT_EQ(a.regions.size(), bare.regions.size()) << "walls " << wall;
    for (std::size_t i = 0; i < bare.regions.size(); ++i) {
      EXPECT_EQ(a.regions[i].region.polygons, bare.regions[i].region.polygons);
      EXPECT_EQ(a.regions[i].visibility, bare.regions[i].visibility);
    }
  }
}

// Furniture against a wall that is thin, long or tall, and must stay furniture.
TEST(RoomTrim, WallShelvesShallowBookcasesCountersAndBackPanelsStayFurniture) {
  PolygonMesh shallowBookcase;  // 20 cm deep, 2 m tall, from the floor
  test::addBox(shallowBookcase, {-2.0, 2.3, 0}, {-1.98, 2.5, 2.0});
  test::addBox(shallowBookcase, {-1.22, 2.3, 0}, {-1.2, 2.5, 2.0});
  for (double z : {0.4, 0.8, 1.2, 1.6}) test::addBox(shallowBookcase, {-1.98, 2.3, z - 0.02}, {-1.22, 2.5, z});
  PolygonMesh wardrobe;  // backed onto the west wall, its back panel a separate object
  test::addBox(wardrobe, {-2.485, -2.0, 0}, {-1.85, -1.98, 2.2});
  test::addBox(wardrobe, {-2.485, -1.02, 0}, {-1.85, -1.0, 2.2});
  test::addBox(wardrobe, {-2.485, -2.0, 2.18}, {-1.85, -1.0, 2.2});
  const std::vector<SceneObject> furniture{
      // honeycomb_shelving's size: 0.8 x 0.09 x 0.79, hung at 1.2 m
      {"wall_shelf", test::box({0.0, 2.41, 1.2}, {0.8, 2.5, 1.99}), 1.0},
      {"long_shelf", test::box({-1.0, -2.5, 1.5}, {0.9, -2.24, 1.53}), 1.0},  // 1.9 x 0.26 m
      {"bookcase", shallowBookcase, 1.0},
      {"counter", test::box({2.5 - 0.6, -2.5, 0}, {2.5, 0.5, 0.9}), 1.0},  // 3 m of kitchen counter
      {"wardrobe", wardrobe, 1.0},
      {"wardrobe_back", test::box({-2.5, -2.0, 0}, {-2.485, -1.0, 2.2}), 1.0},
  };
  for (double wall : {0.0, 0.1}) {
    const auto room = wall == 0 ? std::vector{test::roomShell()} : test::roomSlabs();
    const auto objects = furniture + room;
    const SceneAnalysis a = analyseScene(objects, AnalysisSettings{});
    const auto shells = shellNames(a, objects);
    for (const SceneObject& o : furniture) EXPECT_FALSE(shells.count(o.name)) << o.name << ", walls " << wall;
    for (const SceneObject& o : room) EXPECT_TRUE(shells.count(o.name)) << o.name << ", walls " << wall;
  }
}

// A floor is thin: a lone table in a room, with a lamp and a bowl standing on it, holds most
// others on its top within its extent as a floor does, and was taken for one (its top dropped as
// "the room's floor").
TEST(RoomShells, ALoneTableWithThingsOnItIsNoFloor) {
  Bounds room, floor, table, lamp, bowl;
  room.extend({-2.5, -2.5, 0}), room.extend({2.5, 2.5, 2.7});
  floor.extend({-2.5, -2.5, -0.02}), floor.extend({2.5, 2.5, 0});
  table.extend({-0.45, -0.45, 0}), table.extend({0.45, 0.45, 0.72});
  lamp.extend({-0.3, 0.05, 0.72}), lamp.extend({-0.1, 0.25, 1.2});
  bowl.extend({0.05, -0.3, 0.72}), bowl.extend({0.35, 0, 0.84});
  EXPECT_EQ(findRoomShells({room, table, lamp, bowl}, 1e-3), (std::vector<bool>{true, false, false, false}));
  // A floor slab under them is still the floor.
  EXPECT_EQ(findRoomShells({floor, table, lamp, bowl}, 1e-3), (std::vector<bool>{true, false, false, false}));
}

}  // namespace
}  // namespace clutter
