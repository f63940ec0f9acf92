#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "clutter/analysis.h"
#include "clutter/errors.h"
#include "job.h"
#include "scenes.h"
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
  s.floorRegions = true;  // the ground plane is a room shell: weigh it too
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
  s.sceneScale = 0;
  EXPECT_THROW(analyseScene(room(), s), InvalidInput);
  EXPECT_THROW(analyseScene({}, AnalysisSettings{}), InvalidInput);
  auto objects = room();
  objects[1].attraction = -1;
  EXPECT_THROW(analyseScene(objects, AnalysisSettings{}), InvalidInput);
  s = AnalysisSettings{};
  s.minHeightAboveFloor = -0.1;
  EXPECT_THROW(analyseScene(room(), s), InvalidInput);
  s.minHeightAboveFloor = NAN;
  EXPECT_THROW(analyseScene(room(), s), InvalidInput);
}

// ---- Room shells (issue 8) ----

std::vector<SceneObject> operator+(std::vector<SceneObject> a, const std::vector<SceneObject>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The region of object `name` whose centroid lies at height z, kept or dropped.
const AnalysedRegion* regionAt(const SceneAnalysis& a, const std::string& name, double z,
                               const std::vector<SceneObject>& objects) {
  for (const auto* list : {&a.regions, &a.dropped})
    for (const AnalysedRegion& r : *list)
      if (objects[r.region.objectIndex].name == name && std::fabs(r.region.centroid.z - z) < 0.005) return &r;
  return nullptr;
}

std::vector<std::string> shellNames(const SceneAnalysis& a, const std::vector<SceneObject>& objects) {
  std::vector<std::string> names;
  for (Index i : a.shells) names.push_back(objects[i].name);
  return names;
}

std::vector<std::string> names(const std::vector<SceneObject>& objects) {
  std::vector<std::string> out;
  for (const SceneObject& o : objects) out.push_back(o.name);
  return out;
}

const std::vector<double> kBoards{0.33, 0.60, 0.87, 1.14};

TEST(RoomShells, BookcaseAgainstTheWallsOfAClosedRoomKeepsItsOpenShelves) {
  for (const auto& shell : {std::vector<SceneObject>{test::roomShell()}, test::roomSlabs()}) {
    const auto objects = test::roomFurniture() + shell;
    const SceneAnalysis a = analyseScene(objects, AnalysisSettings{});
    EXPECT_EQ(shellNames(a, objects), names(shell));
    for (double z : kBoards) {
      const AnalysedRegion* r = regionAt(a, "bookcase", z, objects);
      ASSERT_NE(r, nullptr) << "board at " << z;
      EXPECT_TRUE(r->score.dropReason.empty()) << "board at " << z << ": " << r->score.dropReason;
      EXPECT_GE(r->visibility, 0.25) << "board at " << z;
    }
  }
}

TEST(RoomShells, ClosedCabinetWithSeparateDoorAndDrawersHidesItsInsides) {
  const std::vector<std::vector<SceneObject>> scenes{
      test::closedCabinet(0.5, 1.0),                                   // open space
      test::closedCabinet(0.5, 1.0) + std::vector{test::roomShell()},  // a room with a ceiling
      test::closedCabinet(0.5, 1.0) + test::roomSlabs(),
      test::closedCabinet(0.5, 1.0, 0.0) + std::vector{test::roomShell()},  // the door an obstacle
      test::roomFurniture() + std::vector{test::roomShell()}};
  for (const auto& objects : scenes) {
    const SceneAnalysis a = analyseScene(objects, AnalysisSettings{});
    const std::string scene = std::to_string(objects.size()) + " objects";
    const auto hidden = [&](const std::string& name, double z) {
      const AnalysedRegion* r = regionAt(a, name, z, objects);
      ASSERT_NE(r, nullptr) << name << " at " << z << ", " << scene;
      EXPECT_NE(r->score.dropReason.find("visibility"), std::string::npos)
          << name << " at " << z << ", " << scene << ": '" << r->score.dropReason << "'";
    };
    hidden("cabinet_drawer_1", 0.21);
    hidden("cabinet_drawer_2", 0.41);
    hidden("cabinet", 0.17);  // the carcass bottom
    hidden("cabinet", 0.60);  // above the drawers
    hidden("cabinet", 0.84);  // the shelf behind the door
    const AnalysedRegion* top = regionAt(a, "cabinet", 1.05, objects);
    ASSERT_NE(top, nullptr);
    EXPECT_TRUE(top->score.dropReason.empty()) << scene << ": " << top->score.dropReason;
  }
}

TEST(RoomShells, VerdictsAreTheSameWithTheRoomRemoved) {
  const auto furniture = test::roomFurniture();
  const SceneAnalysis open = analyseScene(furniture, AnalysisSettings{});
  EXPECT_TRUE(open.shells.empty());
  for (const auto& shell : {std::vector<SceneObject>{test::roomShell()}, test::roomSlabs()}) {
    // The shell goes last, so that each furniture region keeps its index and its ray stream.
    const SceneAnalysis inRoom = analyseScene(furniture + shell, AnalysisSettings{});
    EXPECT_DOUBLE_EQ(inRoom.floorLevel, open.floorLevel);
    ASSERT_EQ(inRoom.regions.size(), open.regions.size());
    for (std::size_t i = 0; i < open.regions.size(); ++i) {
      EXPECT_EQ(inRoom.regions[i].region.polygons, open.regions[i].region.polygons);
      EXPECT_EQ(inRoom.regions[i].visibility, open.regions[i].visibility);
    }
    std::size_t furnitureDropped = 0;
    for (const AnalysedRegion& d : inRoom.dropped) {
      if (d.region.objectIndex >= furniture.size()) continue;
      ASSERT_LT(furnitureDropped, open.dropped.size());
      const AnalysedRegion& o = open.dropped[furnitureDropped++];
      EXPECT_EQ(d.region.polygons, o.region.polygons);
      EXPECT_EQ(d.score.dropReason, o.score.dropReason);
    }
    EXPECT_EQ(furnitureDropped, open.dropped.size());
  }
}

TEST(RoomShells, TheFloorIsNotARegionUnlessAsked) {
  const auto inRoom = test::roomFurniture() + std::vector{test::roomShell()};
  const auto inSlabs = test::roomFurniture() + test::roomSlabs();
  AnalysisSettings s;
  for (bool asked : {false, true}) {
    s.floorRegions = asked;
    const SceneAnalysis a = analyseScene(inRoom, s);
    const AnalysedRegion* floor = regionAt(a, "room", 0.0, inRoom);
    ASSERT_NE(floor, nullptr);
    EXPECT_EQ(floor->score.dropReason.empty(), asked) << floor->score.dropReason;
    if (!asked) {
      EXPECT_NE(floor->score.dropReason.find("floor_regions"), std::string::npos);
    }
    const SceneAnalysis b = analyseScene(inSlabs, s);
    const AnalysedRegion* slab = regionAt(b, "floor", 0.0, inSlabs);
    ASSERT_NE(slab, nullptr);
    EXPECT_EQ(slab->score.dropReason.empty(), asked) << slab->score.dropReason;
    for (const char* wall : {"wall_n", "wall_s", "wall_e", "wall_w", "ceiling"}) {
      const AnalysedRegion* top = regionAt(b, wall, wall[0] == 'c' ? 2.8 : 2.7, inSlabs);
      ASSERT_NE(top, nullptr) << wall;
      EXPECT_NE(top->score.dropReason.find("room shell"), std::string::npos) << wall << ": " << top->score.dropReason;
    }
  }
  // A plain ground plane under a table.
  const std::vector<SceneObject> ground{{"ground", test::grid(8, 4.0, 0.0, true), 1.0}, test::deskWithFootBar(1, 1)};
  const SceneAnalysis g = analyseScene(ground, AnalysisSettings{});
  EXPECT_EQ(shellNames(g, ground), std::vector<std::string>{"ground"});
  ASSERT_EQ(g.regions.size(), 1u);
  EXPECT_NEAR(g.regions[0].region.centroid.z, 0.75, 1e-9);
}

TEST(RoomShells, AFootBarJustAboveTheFloorIsDroppedUnlessAsked) {
  const std::vector<SceneObject> alone{test::deskWithFootBar(-1.5, -1.5)};
  const auto inRoom = alone + std::vector{test::roomShell()};
  for (const auto* objects : {&alone, &inRoom}) {
    AnalysisSettings s;
    const SceneAnalysis a = analyseScene(*objects, s);
    EXPECT_DOUBLE_EQ(a.floorLevel, 0.0);
    const AnalysedRegion* bar = regionAt(a, "desk", 0.03, *objects);
    ASSERT_NE(bar, nullptr);
    EXPECT_NE(bar->score.dropReason.find("min_height_above_floor"), std::string::npos) << bar->score.dropReason;
    EXPECT_TRUE(regionAt(a, "desk", 0.75, *objects)->score.dropReason.empty());
    s.minHeightAboveFloor = 0;
    const SceneAnalysis kept = analyseScene(*objects, s);  // named: bar points into it
    bar = regionAt(kept, "desk", 0.03, *objects);
    EXPECT_TRUE(bar->score.dropReason.empty()) << bar->score.dropReason;
    s.minHeightAboveFloor = 0.1;
    s.sceneScale = 0.2;  // the threshold is 2 cm in scene units
    std::vector<std::string> warnings;
    const SceneAnalysis scaled = analyseForClutter(*objects, TagSet{}, nullptr, s, warnings);
    bar = regionAt(scaled, "desk", 0.03, *objects);
    EXPECT_TRUE(bar->score.dropReason.empty()) << bar->score.dropReason;
  }
  // A flat object's own top is no foot bar: a lone plane, or a tray under a lid, keeps it.
  EXPECT_EQ(analyseScene({{"plane", test::grid(4, 1.0, 0.0, false), 1.0}}, AnalysisSettings{}).regions.size(), 1u);
  const std::vector<SceneObject> tray{{"tray", test::box({0, 0, 0}, {0.6, 0.4, 0.02}), 1.0},
                                      {"lid", test::box({-0.02, -0.02, 0.08}, {0.62, 0.42, 0.1}), 1.0}};
  EXPECT_TRUE(regionAt(analyseScene(tray, AnalysisSettings{}), "tray", 0.02, tray)->score.dropReason.empty());
}

// A wardrobe 2 x 0.65 x 2.4 m holding four drawers (or four loose boards) and two doors.
std::vector<SceneObject> wardrobe(bool boards) {
  PolygonMesh carcass;
  test::addBox(carcass, {0, 0, 0}, {0.02, 0.65, 2.4});
  test::addBox(carcass, {1.98, 0, 0}, {2.0, 0.65, 2.4});
  test::addBox(carcass, {0, 0.63, 0}, {2.0, 0.65, 2.4});
  test::addBox(carcass, {0, 0, 2.38}, {2.0, 0.65, 2.4});
  test::addBox(carcass, {0, 0, 0.05}, {2.0, 0.65, 0.07});
  std::vector<SceneObject> out{{"wardrobe", carcass, 1.0}};
  for (int k = 0; k < 4; ++k) {
    const double z = 0.1 + 0.25 * k;
    out.push_back(
        {"part_" + std::to_string(k),
         boards ? test::box({0.02, 0.02, z}, {1.98, 0.63, z + 0.02}) : test::box({0.03, 0, z}, {1.97, 0.6, z + 0.22}),
         1.0});
  }
  for (int k = 0; k < 2; ++k)
    out.push_back({"door_" + std::to_string(k), test::box({k * 1.0, -0.02, 1.1}, {k * 1.0 + 1.0, 0, 2.38}), 1.0});
  return out;
}

TEST(RoomShells, AHugeWardrobeOrBookcaseIsNotMistakenForAShell) {
  for (bool boards : {false, true}) {
    EXPECT_TRUE(analyseScene(wardrobe(boards), AnalysisSettings{}).shells.empty());
    const auto inRoom = wardrobe(boards) + std::vector{test::roomShell()};
    EXPECT_EQ(shellNames(analyseScene(inRoom, AnalysisSettings{}), inRoom), std::vector<std::string>{"room"});
    // Its back panel as its own object is no wall, though thin and as tall as the scene.
    auto parts = wardrobe(boards);
    parts.push_back({"back", test::box({0, 0.65, 0}, {2.0, 0.67, 2.4}), 1.0});
    EXPECT_TRUE(analyseScene(parts, AnalysisSettings{}).shells.empty());
  }
  const std::vector<SceneObject> bookcase{test::bookcase(0)};
  EXPECT_TRUE(analyseScene(bookcase, AnalysisSettings{}).shells.empty());
}

}  // namespace
}  // namespace clutter
