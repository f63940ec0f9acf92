// What may rest where: carrying, perching, pile height, containment and balance (Placer), and
// the job's region-full rule. The physics behind them (mass centres, cylinders, the grid, remove)
// is tested in physics_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "items.h"
#include "placement.h"
#include "scenes.h"

namespace clutter {
namespace {

using test::addBox;
using test::boxBody;
using test::freeze;
using test::kBook;
using test::kCarriesNothing;
using test::surfaceBelow;

ItemBody boxItem(Vec3 half) {
  ItemBody item;
  item.halfExtents = half;
  return item;
}

// The desk of figure 8 (top 1.2 x 0.6 at 0.75), its top as a site, and a world and rays for it.
class PlacementRules : public ::testing::Test {
 protected:
  void SetUp() override {
    AnalysisSettings a;
    a.weighting.visibilityThreshold = 0;
    analysis = analyseScene(scene, a);
    const auto top = std::max_element(
        analysis.regions.begin(), analysis.regions.end(),
        [](const AnalysedRegion& x, const AnalysedRegion& y) { return x.region.area < y.region.area; });
    ASSERT_NE(top, analysis.regions.end());
    ASSERT_NEAR(top->region.centroid.z, 0.75, 1e-9);
    site = {&top->region, top->sampler.get(), regionShape(top->region), top->clearance};
    world = std::make_unique<PhysicsWorld>(scene, PhysicsSettings{});
  }
  // Settles `spawn` (as Placer::place would, bypassing land) and scores it, with the desk's rays
  // unless given others.
  Evaluation score(const ItemBody& item, const Body& spawn, PlacementSettings settings = {},
                   const RayScene* rays = nullptr) {
    settings.threads = 1;
    Placer placer(*world, rays ? *rays : *analysis.rays, settings);
    SettleResult settled;
    return placer.settleAndScore(item, site, BatchState{}, spawn, settled);
  }
  std::optional<Placer::Landing> land(const ItemBody& item, const Genome& g, PlacementSettings settings = {}) {
    settings.threads = 1;
    Placer placer(*world, *analysis.rays, settings);
    return placer.land(item, site, g);
  }
  std::optional<Placer::Prediction> predict(const ItemBody& item, const Genome& g) {
    PlacementSettings settings;
    settings.threads = 1;
    Placer placer(*world, *analysis.rays, settings);
    return placer.predictBestFace(item, site, BatchState{}, g);
  }
  std::vector<SceneObject> scene = test::deskScene();
  SceneAnalysis analysis;
  RegionSite site;
  std::unique_ptr<PhysicsWorld> world;
};

// A settle can end with an item through a thin wall and no deep contact (the shared room's
// walls, seeds 2 and 5): the rays measure how far it reaches into the furniture.
TEST_F(PlacementRules, HowFarAPoseReachesIntoTheFurnitureIsMeasuredAlongItsFaces) {
  PlacementSettings settings;
  settings.threads = 1;
  const Placer placer(*world, *analysis.rays, settings);
  const auto at = [](double x, double y, double z) { return Pose{{x, y, z}, Quat{}}; };
  const ItemBody box = boxItem({0.04, 0.04, 0.03});  // 6 cm tall: its centre stays over the top
  EXPECT_EQ(placer.furnitureDepth(box, at(0.6, 0.3, 0.75 + 0.03 + 0.001)), 0) << "over the desk";
  EXPECT_NEAR(placer.furnitureDepth(box, at(0.6, 0.3, 0.75 + 0.03 - 0.001)), 0.001, 1e-6) << "sunk 1 mm";
  EXPECT_NEAR(placer.furnitureDepth(box, at(0.6, 0.3, 0.75 + 0.03 - 0.02)), 0.02, 1e-6) << "sunk 2 cm";
  // A book's side 3 cm into the desk's end, beside its top: measured along the end's normal.
  EXPECT_NEAR(placer.furnitureDepth(boxItem(kBook), at(1.2 + kBook.x - 0.03, 0.3, 0.735)), 0.03, 1e-6);
  // A hull is measured by its points: one whose lowest point is half the box's low reaches less.
  ItemBody round = box;
  round.hull = {{0, 0, -0.015}, {0.04, 0, 0}, {-0.04, 0, 0}, {0, 0.04, 0}, {0, -0.04, 0}, {0, 0, 0.03}};
  const Pose low = at(0.6, 0.3, 0.75 + 0.015 - 0.001);
  EXPECT_NEAR(placer.furnitureDepth(round, low), 0.001, 1e-6);
  EXPECT_NEAR(placer.furnitureDepth(box, low), 0.016, 1e-6);
}

// The settle's world lacks a thin wall that the rays see: what rests through it
// is refused, as the judge's BVH would find it cutting in.
TEST_F(PlacementRules, ASettleThatEndsThroughTheFurnitureIsRefused) {
  std::vector<SceneObject> walled = scene;
  PolygonMesh wall;
  addBox(wall, {0.62, 0.0, 0.75}, {0.622, 0.6, 1.0});  // 2 cm inside the book at x 0.6
  walled.push_back({"wall", wall, 1.0});
  const SceneAnalysis seen = analyseScene(walled, AnalysisSettings{});
  EXPECT_EQ(score(boxItem(kBook), boxBody({0.6, 0.3, 0.762}, kBook), {}, seen.rays.get()).problem,
            "cuts into the furniture");
  const Evaluation beside = score(boxItem(kBook), boxBody({0.3, 0.3, 0.762}, kBook), {}, seen.rays.get());
  EXPECT_TRUE(beside.acceptable) << beside.problem;
}

// The judge's Bullet collides hulls: furniture within 2 mm of an item's hull from above (a 42 cm
// globe's shoulder under a shelf's beam, on the shop) squeezes it out sideways in the first frame.
TEST_F(PlacementRules, AnItemIsNotWedgedUnderTheFurnitureAbove) {
  // A dome on a box base, 20 cm tall, its hull a vertex at every 22.5 degrees up and 30 round.
  const double r = 0.1;
  ItemBody dome = boxItem({r, r, r});
  dome.collider.kind = ColliderKind::Hull;
  dome.carries.fill(false);  // no tall carrier's mesh-edge rule
  for (double x : {-r, r})
    for (double y : {-r, r}) dome.hull.push_back({x, y, -r});
  for (int up = 0; up <= 4; ++up)
    for (int round = 0; round < (up == 4 ? 1 : 12); ++round) {
      const double a = up * M_PI / 8, b = round * M_PI / 6;
      dome.hull.push_back({r * std::cos(a) * std::cos(b), r * std::cos(a) * std::sin(b), r * std::sin(a)});
    }
  const Vec3 at{0.4, 0.3, 0.75 + r + 0.0005};
  const double top = 0.75 + 2 * r;
  const auto under = [&](const Vec3& low, const Vec3& high) {
    std::vector<SceneObject> beamed = scene;
    PolygonMesh beam;
    addBox(beam, low, high);
    beamed.push_back({"beam", beam, 0.0});
    world = std::make_unique<PhysicsWorld>(beamed, PhysicsSettings{});
    const SceneAnalysis seen = analyseScene(beamed, AnalysisSettings{});
    return score(dome, Body{{at, {}, dome.halfExtents}, dome.hull, dome.collider, dome.carries}, {}, seen.rays.get());
  };
  const std::string wedged = "wedged under the furniture above";
  EXPECT_EQ(under({0.2, 0, top + 0.001}, {0.6, 0.6, top + 0.03}).problem, wedged) << "1 mm over its top";
  const Evaluation clear = under({0.2, 0, top + 0.003}, {0.6, 0.6, top + 0.03});
  EXPECT_TRUE(clear.acceptable) << "3 mm over its top: " << clear.problem;
  // A beam's lower edge 1 mm off its shoulder (the vertex 45 degrees up), as the globe's was.
  const double edge = (r + 0.001) * std::sqrt(0.5);
  EXPECT_EQ(under({at.x + edge, 0, at.z - 0.0005 + edge}, {at.x + 0.3, 0.6, top + 0.05}).problem, wedged);
  const double far = (r + 0.004) * std::sqrt(0.5);
  const Evaluation beside = under({at.x + far, 0, at.z - 0.0005 + far}, {at.x + 0.3, 0.6, top + 0.05});
  EXPECT_TRUE(beside.acceptable) << "4 mm off its shoulder: " << beside.problem;
  // A wall it touches presses it sideways, not down: a box against it is not pressed from above.
  std::vector<SceneObject> walled = scene;
  PolygonMesh wall;
  addBox(wall, {0.5, 0, 0.75}, {0.52, 0.6, 1.2});
  walled.push_back({"wall", wall, 0.0});
  PhysicsWorld inWall(walled, PhysicsSettings{});
  const Vec3 half{0.05, 0.05, 0.05};
  std::vector<Vec3> corners;
  for (const Vec3& c : OrientedBox{{}, {}, half}.corners()) corners.push_back(c);
  const auto pressed = [&](double x) {
    return inWall.pressedFromAbove(Body{{{x, 0.3, 0.8}, {}, half}, corners, {}, {}}, {{x, 0.3, 0.8}, {}}, 0.002);
  };
  EXPECT_FALSE(pressed(0.5 - 0.05 + 0.0005)) << "0.5 mm into the wall beside it";
  EXPECT_FALSE(pressed(0.5 - 0.05 - 0.001)) << "1 mm off it";
}

TEST_F(PlacementRules, LandRefusesToLandOnAnItemThatCarriesNothing) {
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.05, 0.05, 0.02}, kCarriesNothing));
  EXPECT_FALSE(land(boxItem(kBook), {0.6, 0.3, 0, 0}).has_value());
  // Beside it, on the desk, it lands.
  const auto beside = land(boxItem(kBook), {0.3, 0.3, 0, 0});
  ASSERT_TRUE(beside.has_value());
  EXPECT_NEAR(beside->body.box.centre.z, 0.75 + 0.01 + 0.001, 1e-6);
}

// The map alone refuses a landing, before any ray: here it holds what the world does not (a
// glass, then a tall box, committed to it only), so only the map can refuse.
TEST_F(PlacementRules, LandRefusesWhereTheMapShowsNoRoomBeforeCastingRays) {
  RegionMap map(site.shape, site.region->bounds, 0.01, 0, site.clearance, PlacementSettings{}.maxPileHeight);
  RegionSite mapped = site;
  mapped.map = &map;
  PlacementSettings settings;
  settings.threads = 1;
  Placer placer(*world, *analysis.rays, settings);
  const ItemBody book = boxItem(kBook);
  ASSERT_TRUE(placer.land(book, mapped, {0.6, 0.3, 0, 0}).has_value()) << "the desk is bare";
  const auto put = [&](const Vec3& centre, const Vec3& half, bool carries) {
    const std::array<Vec3, 8> corners = OrientedBox{centre, Quat{}, half}.corners();
    map.commit(RegionMap::Footprint::of({corners.begin(), corners.end()}), 0, carries);
  };
  put({0.6, 0.3, 0.79}, {0.04, 0.04, 0.04}, false);  // a glass under the book's footprint
  EXPECT_FALSE(placer.land(book, mapped, {0.6, 0.3, 0, 0}).has_value());
  // A box whose top, 0.49 over the desk, leaves no room for the book (2 cm) under the pile limit.
  put({0.3, 0.3, 0.995}, {0.04, 0.04, 0.245}, true);
  EXPECT_FALSE(placer.land(book, mapped, {0.3, 0.3, 0, 0}).has_value());
  EXPECT_TRUE(placer.land(book, mapped, {1.0, 0.3, 0, 0}).has_value()) << "beside them the map shows the desk";
}

TEST_F(PlacementRules, LandLandsOnACarrier) {
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.05, 0.05, 0.02}));
  const auto on = land(boxItem(kBook), {0.6, 0.3, 0, 0});
  ASSERT_TRUE(on.has_value());
  EXPECT_TRUE(on->onClutter);
  EXPECT_NEAR(on->body.box.centre.z, 0.79 + 0.01 + 0.001, 1e-6);
}

TEST_F(PlacementRules, APileIsPredictedToDisturbNoMoreThanTheDesk) {
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.08, 0.08, 0.02}));  // a carrier 16 cm square
  const auto on = predict(boxItem(kBook), {0.6, 0.3, 0, 0});
  const auto beside = predict(boxItem(kBook), {0.3, 0.3, 0, 0});
  ASSERT_TRUE(on.has_value());
  ASSERT_TRUE(beside.has_value());
  EXPECT_GT(on->spawn.box.centre.z, 0.79);  // on the carrier
  EXPECT_DOUBLE_EQ(on->evaluation.scores.disruption, 1.0);
  EXPECT_DOUBLE_EQ(on->evaluation.fitness, beside->evaluation.fitness);
}

// A book on a book turned 30 degrees to the desk's edges is squared to the book: it scores its
// boundary alignment as a book squared to the edge would; crossed on it, it does not.
TEST_F(PlacementRules, APileSquaredToWhatItRestsOnIsSquared) {
  const Vec3 book{0.1, 0.07, 0.017};
  const Quat turned = Quat::fromAxisAngle(kWorldUp, 30 * M_PI / 180);
  freeze(*world, boxBody({0.6, 0.3, 0.75 + book.z}, book, {true, true, true, true, true, true}, turned));
  const auto squared = predict(boxItem(book), {0.6, 0.3, 0, 30});
  const auto crossed = predict(boxItem(book), {0.6, 0.3, 0, 120});
  ASSERT_TRUE(squared && crossed);
  ASSERT_GT(squared->spawn.box.centre.z, 0.75 + 2 * book.z);  // on the book
  EXPECT_NEAR(squared->evaluation.scores.boundaryAlignment, 1.0, 1e-6);
  EXPECT_NEAR(crossed->evaluation.scores.boundaryAlignment, 1.0 - 120.0 / 180.0, 1e-6);  // the desk's edge only
}

// A book on a book that itself rests near a pad's edge: over the book it is held, but the two
// together would lean past the pad's edge, so the pile under it is not taken to stand.
TEST_F(PlacementRules, APileThatWouldLeanPastWhatHoldsItIsRefused) {
  const Vec3 pad{0.1, 0.1, 0.005}, book{0.1, 0.07, 0.017};
  freeze(*world, boxBody({0.5, 0.3, 0.75 + pad.z}, pad));                  // y 0.2 to 0.4
  freeze(*world, boxBody({0.5, 0.385, 0.75 + 2 * pad.z + book.z}, book));  // y 0.315 to 0.455
  const auto centred = predict(boxItem(book), {0.5, 0.385, 0, 0});
  const auto leaning = predict(boxItem(book), {0.5, 0.44, 0, 0});
  ASSERT_TRUE(centred && leaning);
  ASSERT_GT(leaning->spawn.box.centre.z, 0.75 + 2 * pad.z + 2 * book.z);  // on the book
  EXPECT_TRUE(centred->evaluation.acceptable);
  EXPECT_FALSE(leaning->evaluation.acceptable);  // with the book under it, 1.25 cm past the pad's edge less 1 cm
}

// A board across two blocks, with nothing under its centre, is taken; nothing is taken on it,
// since what the blocks would hold cannot be weighed. On one block as wide, a book is taken.
TEST_F(PlacementRules, NothingGoesOnAnItemThatBridgesOthers) {
  const Vec3 block{0.05, 0.05, 0.01}, board{0.1, 0.06, 0.005}, book{0.04, 0.03, 0.01};
  freeze(*world, boxBody({0.44, 0.3, 0.75 + block.z}, block));  // x 0.39 to 0.49
  freeze(*world, boxBody({0.56, 0.3, 0.75 + block.z}, block));  // x 0.51 to 0.61
  const auto across = predict(boxItem(board), {0.5, 0.3, 0, 0});
  ASSERT_TRUE(across && across->spawn.box.centre.z > 0.75 + 2 * block.z);
  EXPECT_TRUE(across->evaluation.acceptable) << across->evaluation.problem;
  freeze(*world, boxBody({0.5, 0.3, 0.75 + 2 * block.z + board.z + 0.001}, board));
  const auto onBridge = predict(boxItem(book), {0.5, 0.3, 0, 0});
  ASSERT_TRUE(onBridge && onBridge->spawn.box.centre.z > 0.75 + 2 * (block.z + board.z));
  EXPECT_FALSE(onBridge->evaluation.acceptable);
  freeze(*world, boxBody({0.9, 0.3, 0.75 + block.z}, {0.11, 0.07, 0.01}));
  freeze(*world, boxBody({0.9, 0.3, 0.75 + 2 * block.z + board.z + 0.001}, board));
  const auto onBlock = predict(boxItem(book), {0.9, 0.3, 0, 0});
  ASSERT_TRUE(onBlock && onBlock->spawn.box.centre.z > 0.75 + 2 * (block.z + board.z));
  EXPECT_TRUE(onBlock->evaluation.acceptable) << onBlock->evaluation.problem;
  // A sheet 1 mm thick on the desk bridges nothing: a book is taken on it.
  freeze(*world, boxBody({0.2, 0.3, 0.7505}, {0.07, 0.07, 0.0005}));
  const auto onSheet = predict(boxItem(book), {0.2, 0.3, 0, 0});
  ASSERT_TRUE(onSheet && onSheet->spawn.box.centre.z > 0.751);
  EXPECT_TRUE(onSheet->evaluation.acceptable) << onSheet->evaluation.problem;
}

// A pile no taller than its narrowest item is wide takes a book: on one box 10 cm wide and 6 cm
// high it is taken, on two (12 cm) not. Beside the pile, on the desk, it is taken.
TEST_F(PlacementRules, APileTallerThanItIsWideTakesNoMore) {
  const Vec3 box{0.05, 0.05, 0.03}, book{0.04, 0.03, 0.01};
  freeze(*world, boxBody({0.5, 0.3, 0.75 + box.z}, box));
  const auto onOne = predict(boxItem(book), {0.5, 0.3, 0, 0});
  ASSERT_TRUE(onOne && onOne->spawn.box.centre.z > 0.75 + 2 * box.z);
  EXPECT_TRUE(onOne->evaluation.acceptable) << onOne->evaluation.problem;
  freeze(*world, boxBody({0.5, 0.3, 0.75 + 3 * box.z + 0.001}, box));
  const auto onTwo = predict(boxItem(book), {0.5, 0.3, 0, 0});
  ASSERT_TRUE(onTwo.has_value());
  ASSERT_GT(onTwo->spawn.box.centre.z, 0.75 + 4 * box.z);
  EXPECT_FALSE(onTwo->evaluation.acceptable);
  const auto beside = predict(boxItem(book), {0.8, 0.3, 0, 0});
  ASSERT_TRUE(beside.has_value());
  EXPECT_TRUE(beside->evaluation.acceptable) << beside->evaluation.problem;
}

TEST_F(PlacementRules, ABookHalfOnAPileAndTiltedToTheDeskIsRefused) {
  freeze(*world, boxBody({0.5, 0.3, 0.754}, {0.1, 0.1, 0.004}));  // a carrier 8 mm thick
  const Vec3 book{0.1, 0.1, 0.01};
  // Its centre 2 cm past the carrier's edge: it tips onto the desk and lies about 4 degrees.
  const Evaluation across = score(boxItem(book), boxBody({0.62, 0.3, 0.758 + 0.01 + 0.001}, book));
  EXPECT_FALSE(across.acceptable);
  EXPECT_EQ(across.problem, "lies tilted across a pile's edge");
  // Its centre over the carrier: it lies level on it, and overhangs.
  const Evaluation on = score(boxItem(book), boxBody({0.56, 0.3, 0.758 + 0.01 + 0.001}, book));
  EXPECT_TRUE(on.acceptable) << on.problem;
}

TEST(PileLevel, ALyingRodLeansOnlyAsItsAxisDoesAndABoxAsItsFaceDoes) {
  Library lib;
  const ItemMesh mesh = test::prism(32, 0.01, 0.18, 0);
  const ItemBody rod = itemBody(lib, lib.addItem(Library::kRoot, "rod", test::shapeOf(mesh), {}, mesh), 1.0);
  ASSERT_TRUE(rod.collider.mayLie);
  const auto degrees = [](double radians) { return radians * 180 / M_PI; };
  const auto turn = [](Vec3 axis, double deg) { return Quat::fromAxisAngle(axis, deg * M_PI / 180); };
  EXPECT_NEAR(degrees(leanPastRest(rod, turn({1, 0, 0}, 25))), 0.0, 1e-9);  // rolled about its axis
  EXPECT_NEAR(degrees(leanPastRest(rod, turn({0, 1, 0}, 3))), 3.0, 1e-9);   // its axis rising
  const ItemBody book = boxItem(kBook);
  EXPECT_NEAR(degrees(leanPastRest(book, turn({1, 0, 0}, 3))), 3.0, 1e-9);
  EXPECT_NEAR(degrees(leanPastRest(book, turn({0, 1, 0}, 1) * turn({1, 0, 0}, 90))), 1.0, 1e-9);  // on its side
}

TEST_F(PlacementRules, WhatCarriesDependsOnWhichSideIsUp) {
  // Carries only with its -Z side up: upright it carries nothing, turned over it does.
  const std::array<bool, 6> onlyUpsideDown{false, true, false, false, false, false};
  freeze(*world, boxBody({0.3, 0.3, 0.77}, {0.05, 0.05, 0.02}, onlyUpsideDown));
  freeze(*world, boxBody({0.9, 0.3, 0.77}, {0.05, 0.05, 0.02}, onlyUpsideDown, dieFaceRotation(1)));
  bool carries = true;
  EXPECT_NEAR(surfaceBelow(*world, 0.3, 0.3, 1.0, 0.7, &carries), 0.79, 1e-9);
  EXPECT_FALSE(carries);
  EXPECT_NEAR(surfaceBelow(*world, 0.9, 0.3, 1.0, 0.7, &carries), 0.79, 1e-9);
  EXPECT_TRUE(carries);
  carries = true;
  EXPECT_NEAR(world->highestItemUnder({{0.36, 0.36, 0.9}, {}, kBook}, 1.0, &carries), 0.79, 1e-9);
  EXPECT_FALSE(carries);
  EXPECT_NEAR(world->highestItemUnder({{0.96, 0.36, 0.9}, {}, kBook}, 1.0, &carries), 0.79, 1e-9);
  EXPECT_TRUE(carries);
  EXPECT_FALSE(land(boxItem(kBook), {0.3, 0.3, 0, 0}).has_value());
  EXPECT_TRUE(land(boxItem(kBook), {0.9, 0.3, 0, 0}).has_value());
}

TEST_F(PlacementRules, RestingOnAnItemThatCarriesNothingIsRejected) {
  const Body spawn = boxBody({0.6, 0.3, 0.79 + 0.01 + 0.001}, kBook);
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.08, 0.08, 0.02}, kCarriesNothing));
  const Evaluation e = score(boxItem(kBook), spawn);
  EXPECT_FALSE(e.acceptable);
  EXPECT_EQ(e.problem, "rests on an item that carries nothing");
}

TEST_F(PlacementRules, RestingOnACarrierIsAccepted) {
  const Body spawn = boxBody({0.6, 0.3, 0.79 + 0.01 + 0.001}, kBook);
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.08, 0.08, 0.02}));
  const Evaluation e = score(boxItem(kBook), spawn);
  EXPECT_TRUE(e.acceptable) << e.problem;
}

TEST_F(PlacementRules, ABoardOnASmallBlockIsPerched) {
  const Vec3 board{0.12, 0.12, 0.005};
  const Body spawn = boxBody({0.6, 0.3, 0.79 + 0.005 + 0.001}, board);
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.03, 0.03, 0.02}));  // 6% of the board's base
  const Evaluation e = score(boxItem(board), spawn);
  EXPECT_EQ(e.problem, "perched: its base is mostly over air");
}

TEST_F(PlacementRules, ABoardOnAWideBlockIsNotPerched) {
  const Vec3 board{0.12, 0.12, 0.005};
  const Body spawn = boxBody({0.6, 0.3, 0.79 + 0.005 + 0.001}, board);
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.1, 0.1, 0.02}));  // 69% of it
  const Evaluation e = score(boxItem(board), spawn);
  EXPECT_TRUE(e.acceptable) << e.problem;
}

// The judge measures from an item's mesh vertices. A board whose mesh has only its corners lies
// flat on a smaller block yet reads as floating, as it overhangs the block wherever its vertices
// are; with vertices inside its outline it touches.
TEST_F(PlacementRules, OnClutterSomeVertexOfItsBaseTouchesWhatHoldsIt) {
  const Vec3 board{0.12, 0.12, 0.005};
  const Body spawn = boxBody({0.6, 0.3, 0.79 + 0.005 + 0.001}, board);
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.1, 0.1, 0.02}));
  ItemBody corners = boxItem(board);
  for (const double x : {-1.0, 1.0})
    for (const double y : {-1.0, 1.0}) corners.baseVertices[0].push_back({x * board.x, y * board.y, -board.z});
  const Evaluation e = score(corners, spawn);
  EXPECT_FALSE(e.acceptable);
  EXPECT_EQ(e.problem, "overhangs what holds it wherever its mesh has a vertex");
  ItemBody gridded = corners;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) gridded.baseVertices[0].push_back({i * board.x / 2, j * board.y / 2, -board.z});
  const Evaluation held = score(gridded, spawn);
  EXPECT_TRUE(held.acceptable) << held.problem;
}

TEST_F(PlacementRules, OnlyALandingHoldingEnoughOfItsFootprintStands) {
  const Vec3 board{0.12, 0.12, 0.005};
  // Over the desk's end by 2 of its 5 columns of samples, 15 of 25 (60%) are held: on furniture
  // that is not enough, as what is not held hangs over the edge.
  const auto overEdge = land(boxItem(board), {1.17, 0.3, 0, 0});
  ASSERT_TRUE(overEdge.has_value());
  EXPECT_EQ(overEdge->supported.size(), 15u);
  EXPECT_FALSE(overEdge->onClutter);
  EXPECT_FALSE(Placer::stands(*overEdge, site));
  // Nor with an item under the desk's top, below the same footprint: it holds nothing there.
  const int below = freeze(*world, boxBody({1.15, 0.3, 0.3}, {0.05, 0.05, 0.05}));
  const auto overItemBelow = land(boxItem(board), {1.17, 0.3, 0, 0});
  ASSERT_TRUE(overItemBelow.has_value());
  EXPECT_FALSE(overItemBelow->onClutter);
  EXPECT_FALSE(Placer::stands(*overItemBelow, site));
  world->remove(below);
  // On clutter, half is enough: a book on a smaller book. On a block of 69% of it, its middle 9
  // samples are held, not enough; on a block as long as it and as wide, 15.
  int under = freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.1, 0.1, 0.02}));
  const auto onBlock = land(boxItem(board), {0.6, 0.3, 0, 0});
  ASSERT_TRUE(onBlock.has_value());
  EXPECT_TRUE(onBlock->onClutter);
  EXPECT_EQ(onBlock->supported.size(), 9u);
  EXPECT_FALSE(Placer::stands(*onBlock, site));
  world->remove(under);
  under = freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.1, 0.13, 0.02}));
  const auto onLongBlock = land(boxItem(board), {0.6, 0.3, 0, 0});
  ASSERT_TRUE(onLongBlock.has_value());
  EXPECT_TRUE(onLongBlock->onClutter);
  EXPECT_EQ(onLongBlock->supported.size(), 15u);
  EXPECT_TRUE(Placer::stands(*onLongBlock, site));
  world->remove(under);
  // On a block under 6% of it, only the footprint's middle samples are held: it does not stand.
  freeze(*world, boxBody({0.6, 0.3, 0.77}, {0.03, 0.03, 0.02}));
  const auto onSmall = land(boxItem(board), {0.6, 0.3, 0, 0});
  ASSERT_TRUE(onSmall.has_value());
  EXPECT_LT(3 * onSmall->supported.size(), 25u);
  EXPECT_FALSE(Placer::stands(*onSmall, site));
}

TEST_F(PlacementRules, PilesGrowNoHigherThanTheLimit) {
  freeze(*world, boxBody({0.6, 0.3, 0.78}, {0.05, 0.05, 0.03}));       // top at 0.81
  const Body spawn = boxBody({0.6, 0.3, 0.81 + 0.01 + 0.001}, kBook);  // top at 0.831
  PlacementSettings low;
  low.maxPileHeight = 0.05;
  EXPECT_EQ(score(boxItem(kBook), spawn, low).problem, "would pile higher than allowed");
  EXPECT_FALSE(land(boxItem(kBook), {0.6, 0.3, 0, 0}, low).has_value());
  PlacementSettings high;
  high.maxPileHeight = 0.1;
  EXPECT_TRUE(score(boxItem(kBook), spawn, high).acceptable);
  EXPECT_TRUE(land(boxItem(kBook), {0.6, 0.3, 0, 0}, high).has_value());
}

TEST_F(PlacementRules, AnItemHangingOverTheRegionsEdgeIsRejected) {
  const Vec3 half{0.1, 0.1, 0.01};
  // 35% of it over the desk's +X edge (x = 1.2), its centre 3 cm inside: it rests, but hangs.
  // (Containment is sampled on a grid: 30% over reads as 0.75, the floor itself.)
  const Evaluation hanging = score(boxItem(half), boxBody({1.17, 0.3, 0.761}, half));
  EXPECT_EQ(hanging.problem, "hangs over its region's edge") << "containment " << hanging.scores.containment;
  // 5% over: contained enough.
  EXPECT_TRUE(score(boxItem(half), boxBody({1.11, 0.3, 0.761}, half)).acceptable);
}

TEST_F(PlacementRules, AThinBoardRestsOnlyFlat) {
  PlacementSettings settings;
  settings.threads = 1;
  const Placer placer(*world, *analysis.rays, settings);
  ItemBody board = boxItem({0.1, 0.1, 0.004});
  board.rests = measureShape({0.2, 0.2, 0.008}, {}, {}, {}).rests;
  EXPECT_TRUE(placer.restsOn(board, 0));
  EXPECT_TRUE(placer.restsOn(board, 1));
  for (int face = 2; face < 6; ++face) EXPECT_FALSE(placer.restsOn(board, face)) << face;
  // A thick book rests on its spine too.
  ItemBody book = boxItem({0.1, 0.03, 0.1});
  book.rests = measureShape({0.2, 0.06, 0.2}, {}, {}, {}).rests;
  for (int face = 0; face < 6; ++face) EXPECT_TRUE(placer.restsOn(book, face)) << face;
  // An item that rests on no face (here one whose rests are unknown) may be tried on any.
  for (int face = 0; face < 6; ++face) EXPECT_TRUE(placer.restsOn(boxItem({0.1, 0.1, 0.1}), face)) << face;
}

// A product box modelled standing (the shared one, 0.2 x 0.042 x 0.169 m) carries others only
// lying on its broad side, since its hanging tab carries nothing: it takes that side as its
// default, and lies so on an empty desk, as its kind piles. A flat item that carries on its
// modelled top, one that carries nowhere, and one that is not flat keep face 0.
TEST_F(PlacementRules, AFlatItemModelledStandingLiesOnTheBroadSideItCarriesOn) {
  ItemBody box = boxItem({0.1, 0.021, 0.085});
  box.carries = {false, false, false, false, true, true};
  box.rests = measureShape({0.2, 0.042, 0.17}, {}, {}, {}).rests;
  box.defaultFace = defaultFace(box);
  EXPECT_EQ(box.defaultFace, 4);
  ItemBody book = boxItem(kBook);
  EXPECT_EQ(defaultFace(book), 0);  // carries on its modelled top
  ItemBody binder = box;
  binder.carries.fill(false);
  EXPECT_EQ(defaultFace(binder), 0);
  ItemBody tidy = boxItem({0.045, 0.12, 0.135});  // not flat: a paper tidy carries on its side
  tidy.carries = {false, false, true, true, false, false};
  EXPECT_EQ(defaultFace(tidy), 0);
  PlacementSettings settings;
  settings.threads = 1;
  Placer placer(*world, *analysis.rays, settings);
  const PlacementOutcome out = placer.place(box, site, BatchState{}, Budget{20, 10}, 7);
  ASSERT_TRUE(out.placed) << out.reason;
  const Vec3 up = out.settled.pose.rotation.conjugate().rotate(kWorldUp);
  EXPECT_GT(std::fabs(up.y), 0.99) << up.x << " " << up.y << " " << up.z;
}

// The desk's top is two triangles, split along its diagonal y = x / 2. A storage box (19 cm
// tall, its base 3 mm inside its lid, as the shared one) with a base corner on that diagonal is
// not kept: Bullet rocks it there and its lid shakes off what it carries. Its corner 9 mm off the
// diagonal, and a book (a low carrier) or the box carrying nothing on it, are kept.
TEST_F(PlacementRules, ATallCarrierKeepsItsBaseCornersOffTheFurnituresMeshEdges) {
  const Vec3 half{0.127, 0.175, 0.095};
  ItemBody box = boxItem(half);
  for (double z : {-half.z, half.z})
    for (double x : {-1.0, 1.0})
      for (double y : {-1.0, 1.0}) {
        const double inset = z < 0 ? 0.003 : 0.0;
        box.hull.push_back({x * (half.x - inset), y * (half.y - inset), z});
      }
  const std::string onEdge = "a tall carrier with a base corner on an edge of the furniture's mesh";
  // Its base's corner (x - 0.124, y - 0.172) on the diagonal: y = 0.172 + (0.6 - 0.124) / 2.
  const Vec3 at{0.6, 0.172 + 0.238, 0.75 + half.z + 0.0005};
  EXPECT_EQ(score(box, boxBody(at, half)).problem, onEdge);
  EXPECT_EQ(score(box, boxBody(at + Vec3{0, 0.01, 0}, half)).problem, "");
  ItemBody book = boxItem(kBook);
  const Vec3 bookAt{0.6, 0.3 + kBook.y - 0.5 * kBook.x, 0.75 + kBook.z + 0.0005};
  EXPECT_EQ(score(book, boxBody(bookAt, kBook)).problem, "");  // its corner (0.6 - x, 0.3 - x / 2)
  ItemBody carriesNothing = box;
  carriesNothing.carries.fill(false);
  EXPECT_EQ(score(carriesNothing, boxBody(at, half)).problem, "");
  // Nor is one standing taller than wide (carries nothing by the mesh's rule) on a corner there.
  const Vec3 standing{0.02, 0.07, 0.11};
  const Vec3 standingAt{0.6, 0.07 + 0.29, 0.75 + standing.z + 0.0005};
  EXPECT_EQ(score(boxItem(standing), boxBody(standingAt, standing)).problem, "");
}

TEST_F(PlacementRules, ABookIsABoxToTheSettleButDoesNotRestOnItsRoundedSpine) {
  // The shared library's book_01 (13.5 x 21.5 x 3.4 cm): its spine (-X) is rounded, its depth
  // from the box 0.3 mm at 5 mm from the ridge, 1.2 mm at 11 and 4.5 at the covers. Its hull
  // fills its box, so ODE settles a box, which stands flat on the spine; Bullet's hull rolls off
  // the ridge and tilted four such books 10 to 25 degrees on the shared room (seeds 1-6 at 150).
  std::vector<Vec3> hull;
  const std::vector<std::pair<double, double>> spine{{-0.017, 0.0045}, {-0.011, 0.00123}, {-0.005, 0.0003}, {0, 0},
                                                     {0.005, 0.0003},  {0.011, 0.00123},  {0.017, 0.0045}};
  for (double y : {-0.1075, 0.1075}) {
    for (const auto& [z, depth] : spine) hull.push_back({-0.0675 + depth, y, z});
    for (double z : {-0.017, 0.017}) hull.push_back({0.0675, y, z});
  }
  const ShapeFacts facts = measureShape({0.135, 0.215, 0.034}, hull, {}, {});
  ASSERT_EQ(facts.collider.kind, ColliderKind::Box);
  PlacementSettings settings;
  settings.threads = 1;
  const Placer placer(*world, *analysis.rays, settings);
  ItemBody book = boxItem({0.0675, 0.1075, 0.017});
  book.rests = facts.rests;
  EXPECT_FALSE(placer.restsOn(book, 2)) << "+X up, on its spine: tilts " << facts.rests[2].tilt * 180 / M_PI;
  for (int face : {0, 1, 3, 4, 5}) EXPECT_TRUE(placer.restsOn(book, face)) << face;
}

TEST_F(PlacementRules, AThinBoardOnItsEdgeBalancesAndIsRejected) {
  // Standing on a face 12 mm wide with its centre 0.1 up: a 5 degree tilt would tip it.
  const Vec3 thin{0.1, 0.006, 0.1};
  EXPECT_EQ(score(boxItem(thin), boxBody({0.6, 0.3, 0.851}, thin)).problem, "balances on an edge or a line");
  // A thick book standing is held.
  const Vec3 thick{0.1, 0.03, 0.1};
  EXPECT_TRUE(score(boxItem(thick), boxBody({0.6, 0.3, 0.851}, thick)).acceptable);
}

TEST_F(PlacementRules, ACandidateSlidingOffTheRegionIsStoppedAsFallen) {
  // Two thirds over the desk's +X edge (x = 1.2): it tips off, and its settle stops once its
  // centre is past the edge, before it falls the allowance below the top.
  const Vec3 half{0.03, 0.03, 0.02};
  PlacementSettings settings;
  settings.threads = 1;
  Placer placer(*world, *analysis.rays, settings);
  SettleResult settled;
  const Evaluation e =
      placer.settleAndScore(boxItem(half), site, BatchState{}, boxBody({1.22, 0.3, 0.771}, half), settled);
  EXPECT_EQ(e.problem, "fell off its region");
  EXPECT_TRUE(settled.lost);
  EXPECT_GT(settled.pose.position.z, 0.75 - 0.01) << "stopped before it fell below the allowance";
  EXPECT_LT(settled.steps, PhysicsSettings{}.maxSteps);
}

TEST_F(PlacementRules, ASettleThatStillTipsPast60PercentOfItsLimitIsStopped) {
  // Dropped half over a book, a book tips and pushes it past the crowded limit (64 here): it is
  // still not stably held at the asks at 32 and 48 steps, so its settle stops there, refused as
  // not at rest.
  PhysicsSettings physics;
  physics.crowdedSteps = 64;
  world = std::make_unique<PhysicsWorld>(scene, physics);
  const Vec3 book{0.075, 0.11, 0.015};
  freeze(*world, boxBody({0.6, 0.3, 0.765}, book));
  const Body tipping = boxBody({0.67, 0.3, 0.81}, book);
  ASSERT_EQ(world->settle(tipping).steps, 64);
  PlacementSettings settings;
  settings.threads = 1;
  Placer placer(*world, *analysis.rays, settings);
  SettleResult settled;
  const Evaluation e = placer.settleAndScore(boxItem(book), site, BatchState{}, tipping, settled);
  EXPECT_EQ(e.problem, "did not come to rest");
  EXPECT_EQ(settled.steps, 48);
}

// A batch keeps together as neat as it is: at neatness 1 a book stays within the two books' largest
// half extents of a mate, centre to centre; at 0.5 twice that; at 0 anywhere.
TEST_F(PlacementRules, ANeatBatchsItemStaysNearAMate) {
  const Vec3 book{0.075, 0.11, 0.015};
  const OrientedBox mate{{0.15, 0.3, 0.765}, {}, book};
  const auto problem = [&](double x, double neatness) {
    PlacementSettings settings;
    settings.threads = 1;
    Placer placer(*world, *analysis.rays, settings);
    SettleResult settled;
    return placer
        .settleAndScore(boxItem(book), site, BatchState({mate}, neatness), boxBody({x, 0.3, 0.78}, book), settled)
        .problem;
  };
  EXPECT_EQ(problem(0.15 + 0.2, 1.0), "");  // beside it: 0.2 m apart, within 0.22
  EXPECT_EQ(problem(0.15 + 0.3, 1.0), "strays from its batch");
  EXPECT_EQ(problem(0.15 + 0.3, 0.5), "");
  EXPECT_EQ(problem(1.05, 0.5), "strays from its batch");
  EXPECT_EQ(problem(1.05, 0.0), "");
  // Predicted so, it is not settled at all.
  PlacementSettings settings;
  settings.threads = 1;
  Placer placer(*world, *analysis.rays, settings);
  const auto predicted = [&](double x, const BatchState& batch) {
    const auto p = placer.predictBestFace(boxItem(book), site, batch, {x, 0.3, 0, 0});
    return p && p->evaluation.acceptable;
  };
  EXPECT_TRUE(predicted(0.35, BatchState({mate}, 1.0)));
  EXPECT_FALSE(predicted(1.05, BatchState({mate}, 1.0)));
  EXPECT_TRUE(predicted(1.05, BatchState({}, 1.0))) << "a batch's first item goes anywhere";
}

TEST_F(PlacementRules, AnItemGivesTheRegionUpAfterTheFailedSettlesAsked) {
  PlacementSettings settings;
  settings.threads = 1;
  settings.maxPenetration = -1;  // every settle "cuts into something": none is acceptable
  Placer placer(*world, *analysis.rays, settings);
  const Budget budget{40, 20};  // room for more settles than any give-up
  const PlacementOutcome byDefault = placer.place(boxItem(kBook), site, BatchState{}, budget, 7);
  EXPECT_FALSE(byDefault.placed);
  EXPECT_EQ(byDefault.candidatesSettled, settings.failedSettlesBeforeGivingUp);
  const PlacementOutcome asked = placer.place(boxItem(kBook), site, BatchState{}, budget, 7, nullptr, 3);
  EXPECT_FALSE(asked.placed);
  EXPECT_EQ(asked.candidatesSettled, 3);
  EXPECT_EQ(asked.reason, "cuts into something");
}

TEST_F(PlacementRules, APoseNearAFailedSettleIsTakenToFailAlike) {
  PlacementSettings settings;
  settings.threads = 1;
  settings.maxPenetration = -1;  // every settle fails
  settings.failedNear = 1e6;     // and every pose lies near the first failure
  Placer placer(*world, *analysis.rays, settings);
  const Budget budget{40, 20};
  const PlacementOutcome near = placer.place(boxItem(kBook), site, BatchState{}, budget, 7);
  EXPECT_FALSE(near.placed);
  EXPECT_EQ(near.candidatesSettled, 1) << "the other poses count as failures unsettled";
  settings.failedNear = 0;  // none is near: each failure is a settle
  Placer settlesAll(*world, *analysis.rays, settings);
  EXPECT_EQ(settlesAll.place(boxItem(kBook), site, BatchState{}, budget, 7).candidatesSettled,
            settings.failedSettlesBeforeGivingUp);
}

TEST_F(PlacementRules, ASearchThatFindsNothingThatStandsStopsHalfWay) {
  PlacementSettings settings;
  settings.threads = 1;
  RegionSite low = site;
  low.clearance = 0.01;  // under a board 1 cm over the desk no book fits: no landing at all
  const Budget budget{10, 10};
  settings.stalledSearch = 1;
  const PlacementOutcome full =
      Placer(*world, *analysis.rays, settings).place(boxItem(kBook), low, BatchState{}, budget, 7);
  settings.stalledSearch = 0.5;
  const PlacementOutcome half =
      Placer(*world, *analysis.rays, settings).place(boxItem(kBook), low, BatchState{}, budget, 7);
  EXPECT_FALSE(full.placed);
  EXPECT_FALSE(half.placed);
  EXPECT_EQ(half.reason, "no pose fits under what is above");
  EXPECT_LT(half.candidatesEvaluated, 0.6 * full.candidatesEvaluated);
  EXPECT_GT(half.candidatesEvaluated, 0.4 * full.candidatesEvaluated);
}

// ------------------------------------------------------------------------------- the job

// A small table: top 0.3 x 0.3 at 0.75 on four legs.
std::vector<SceneObject> smallTable(double side = 0.3) {
  PolygonMesh m;
  test::addBox(m, {0, 0, 0.72}, {side, side, 0.75});
  for (double x : {0.0, side - 0.03})
    for (double y : {0.0, side - 0.03}) test::addBox(m, {x, y, 0}, {x + 0.03, y + 0.03, 0.72});
  return {{"table", m, 1.0}};
}

JobSettings smallJob(std::int64_t count, std::uint64_t seed = 5) {
  JobSettings s;
  s.count = count;
  s.minimumBudget = {8, 8};
  s.maximumBudget = {8, 8};
  s.analysis.seed = seed;
  s.analysis.weighting.visibilityThreshold = 0;
  return s;
}

Library libraryOf(const std::string& name, const ItemMesh& mesh, ClassParams params = {}) {
  Library lib;
  const int c = lib.addClass(Library::kRoot, "things", params);
  lib.addItem(c, name, test::shapeOf(mesh), {}, mesh);
  return lib;
}

// The world boxes of the result.
std::vector<OrientedBox> boxesOf(const Library& lib, const JobResult& r) {
  std::vector<OrientedBox> out;
  for (const PlacedRecord& p : r.placed) out.push_back({p.pose.position, p.pose.rotation, test::halfExtentsOf(lib, p)});
  return out;
}

double bottomOf(const OrientedBox& b) {
  double z = INFINITY;
  for (const Vec3& c : b.corners()) z = std::min(z, c.z);
  return z;
}
double topOf(const OrientedBox& b) {
  double z = -INFINITY;
  for (const Vec3& c : b.corners()) z = std::max(z, c.z);
  return z;
}

// Pairs (upper, lower) where upper's bottom is above lower's top and their XY bounds overlap by
// more than 5 mm: upper rests on lower or over it.
int stacked(const std::vector<OrientedBox>& boxes) {
  int n = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = 0; j < boxes.size(); ++j) {
      if (i == j) continue;
      const OrientedBox &up = boxes[i], &low = boxes[j];
      double ux0 = INFINITY, ux1 = -INFINITY, uy0 = INFINITY, uy1 = -INFINITY;
      double lx0 = INFINITY, lx1 = -INFINITY, ly0 = INFINITY, ly1 = -INFINITY;
      for (const Vec3& c : up.corners())
        ux0 = std::min(ux0, c.x), ux1 = std::max(ux1, c.x), uy0 = std::min(uy0, c.y), uy1 = std::max(uy1, c.y);
      for (const Vec3& c : low.corners())
        lx0 = std::min(lx0, c.x), lx1 = std::max(lx1, c.x), ly0 = std::min(ly0, c.y), ly1 = std::max(ly1, c.y);
      const bool over = ux0 < lx1 - 0.005 && lx0 < ux1 - 0.005 && uy0 < ly1 - 0.005 && ly0 < uy1 - 0.005;
      if (over && bottomOf(up) >= topOf(low) - 0.005) ++n;
    }
  return n;
}

TEST(PlacementLanding, UnderABackLeaningOverASeatOnlyWhatFitsLands) {
  // A seat of 1 x 0.6 at 0.45, its back's cushion 5 cm over its rear quarter, up to 0.8.
  const std::vector<SceneObject> scene{{"seat", test::box({0, 0, 0}, {1, 0.6, 0.45}), 1.0},
                                       {"back", test::box({0, 0.45, 0.5}, {1, 0.6, 0.8}), 1.0}};
  AnalysisSettings a;
  a.weighting.visibilityThreshold = 0;
  const SceneAnalysis analysis = analyseScene(scene, a);
  const auto seat = std::find_if(analysis.regions.begin(), analysis.regions.end(),
                                 [](const AnalysedRegion& r) { return r.region.objectIndex == 0; });
  ASSERT_NE(seat, analysis.regions.end());
  EXPECT_TRUE(std::isinf(seat->clearance)) << "the front of the seat is open";
  const RegionMap map(regionShape(seat->region), seat->region.bounds, 0.01, 0, seat->clearance, 0.5,
                      analysis.rays.get(), 1e-5);
  const RegionSite site{&seat->region, seat->sampler.get(), regionShape(seat->region), seat->clearance, {}, &map};
  PhysicsWorld world(scene, PhysicsSettings{});
  PlacementSettings settings;
  settings.threads = 1;
  Placer placer(world, *analysis.rays, settings);
  const ItemBody cube = boxItem({0.05, 0.05, 0.05}), pad = boxItem({0.05, 0.05, 0.01});
  // In front, the cube stands on the seat; under the back it does not fit, and it never lands on
  // the back's top from the seat, as it did when the seat had one ceiling.
  const auto front = placer.land(cube, site, {0.5, 0.2, 0, 0});
  ASSERT_TRUE(front.has_value());
  EXPECT_NEAR(front->body.box.centre.z, 0.45 + 0.05 + 0.001, 1e-6);
  EXPECT_FALSE(placer.land(cube, site, {0.5, 0.52, 0, 0}).has_value());
  // A pad fits under it.
  const auto under = placer.land(pad, site, {0.5, 0.52, 0, 0});
  ASSERT_TRUE(under.has_value());
  EXPECT_NEAR(under->body.box.centre.z, 0.45 + 0.01 + 0.001, 1e-6);
}

TEST(Presets, GoOnFromAMateAsARowAStackAGridOrAFan) {
  // A book 0.15 x 0.22 x 0.03 standing on its spine's end (+Y up), turned 30 degrees.
  const ItemBody book = boxItem({0.075, 0.11, 0.015});
  const OrientedBox mate{
      {0.5, 0.3, 0.86}, Quat::fromAxisAngle(kWorldUp, M_PI / 6) * dieFaceRotation(4), book.halfExtents};
  const Genome stack = presetGenome(Preset::Stack, book, mate, 1);
  EXPECT_EQ(stack.face, 4);
  EXPECT_NEAR(stack.yawDegrees, 30, 1e-9);
  EXPECT_NEAR(stack.x, 0.5, 1e-12);
  // A row goes along its thickness (local z), cover to cover with a 5 mm gap, turned alike.
  const Genome row = presetGenome(Preset::Row, book, mate, -1);
  EXPECT_EQ(row.face, 4);
  EXPECT_NEAR(row.yawDegrees, 30, 1e-9);
  const Vec3 thickness = mate.axis(2);
  EXPECT_NEAR(row.x - 0.5, -thickness.x * 0.035, 1e-9);
  EXPECT_NEAR(row.y - 0.3, -thickness.y * 0.035, 1e-9);
  // A grid goes along its width; a fan goes a quarter of its width along it, turned 20 degrees.
  const Genome grid = presetGenome(Preset::Grid, book, mate, 1);
  EXPECT_NEAR(std::hypot(grid.x - 0.5, grid.y - 0.3), 0.155, 1e-9);
  const Genome fan = presetGenome(Preset::Fan, book, mate, 1);
  EXPECT_NEAR(fan.yawDegrees, 50, 1e-9);
  EXPECT_NEAR(std::hypot(fan.x - 0.5, fan.y - 0.3), 0.0375, 1e-9);
  // Flat items stack, fan and row from a mate lying flat, and take none from one standing (a row
  // of books standing free is what Bullet topples); pens none; others row and grid.
  const OrientedBox lying{{0.5, 0.3, 0.765}, Quat{}, book.halfExtents};
  EXPECT_EQ(presetsFor(book, lying), (std::vector<Preset>{Preset::Stack, Preset::Fan, Preset::Row}));
  EXPECT_TRUE(presetsFor(book, mate).empty());
  const ItemBody mug = boxItem({0.04, 0.04, 0.05});
  EXPECT_EQ(presetsFor(mug, {{0, 0, 0.8}, Quat{}, mug.halfExtents}), (std::vector<Preset>{Preset::Row, Preset::Grid}));
  const ItemBody pen = boxItem({0.004, 0.004, 0.07});
  EXPECT_TRUE(presetsFor(pen, {{0, 0, 0.8}, Quat{}, pen.halfExtents}).empty());
  // On a mate that carries and whose top holds its base, a box also takes a stack: a take-away
  // box on a storage box; not on one too small for it, and not on one that carries nothing.
  const ItemBody takeAway = boxItem({0.125, 0.125, 0.075});
  const OrientedBox storage{{0, 0, 0.85}, Quat{}, {0.127, 0.175, 0.095}};
  EXPECT_EQ(presetsFor(takeAway, storage, true), (std::vector<Preset>{Preset::Row, Preset::Grid, Preset::Stack}));
  EXPECT_EQ(presetsFor(takeAway, storage), (std::vector<Preset>{Preset::Row, Preset::Grid}));
  EXPECT_EQ(presetsFor(takeAway, {{0, 0, 0.8}, Quat{}, {0.1, 0.175, 0.05}}, true),
            (std::vector<Preset>{Preset::Row, Preset::Grid}));
}

TEST(PlacementJob, CupsAreNeverPlacedOnCups) {
  const ItemMesh tumbler = test::cup(24, 0.035, 0.06, 0.004);
  const Library lib = libraryOf("tumbler", tumbler);
  ASSERT_FALSE(lib.facts(lib.find("things/tumbler")).carries[0]);
  const JobResult r = placeClutter(smallTable(), lib, TagSet{}, smallJob(10));
  ASSERT_GE(r.placed.size(), 3u);
  EXPECT_EQ(r.placed.size() + r.rejected.size(), 10u);
  const std::vector<OrientedBox> boxes = boxesOf(lib, r);
  EXPECT_EQ(stacked(boxes), 0);
  for (const OrientedBox& b : boxes) EXPECT_NEAR(bottomOf(b), 0.75, 0.01) << "every cup stands on the table";
}

TEST(PlacementJob, BooksPileOnBooks) {
  // The same table and count, with flat closed boxes (carriers): when the table fills, they pile.
  const Library lib = libraryOf("book", test::closedBox({0.12, 0.16, 0.025}));
  const JobResult r = placeClutter(smallTable(), lib, TagSet{}, smallJob(8));
  EXPECT_EQ(r.placed.size() + r.rejected.size(), 8u);
  EXPECT_GT(stacked(boxesOf(lib, r)), 0) << r.placed.size() << " placed; a carrier must be able to carry";
}

// Piles are of one kind: books and pads alike (flat closed boxes), in classes of their own, pile
// on the small table as it fills, but one whose centre rests on the other kind carries nothing:
// no item's centre rests on it. A kind holds its subkinds: with the books a class within the
// pads' class (as stationery holds its books), such piles do carry.
TEST(PlacementJob, AnItemOnAnotherKindCarriesNothing) {
  const ItemMesh book = test::closedBox({0.12, 0.16, 0.025});
  const auto onForeign = [&](bool nested) {
    Library lib;
    const int pads = lib.addClass(Library::kRoot, "pads");
    lib.addItem(pads, "one", test::shapeOf(book), {}, book);
    lib.addItem(lib.addClass(nested ? pads : Library::kRoot, "books"), "one", test::shapeOf(book), {}, book);
    int foreign = 0, on = 0;
    for (const std::uint64_t seed : {5, 6, 7, 8}) {
      const JobResult r = placeClutter(smallTable(), lib, TagSet{}, smallJob(14, seed));
      const std::vector<OrientedBox> boxes = boxesOf(lib, r);
      // The item whose top holds the centre of item `up`, within 5 mm; -1 for the table.
      const auto under = [&](std::size_t up) {
        for (std::size_t low = 0; low < boxes.size(); ++low) {
          const Vec3 local = boxes[low].rotation.conjugate().rotate(boxes[up].centre - boxes[low].centre);
          const int v = boxes[low].verticalAxis();
          const bool over = std::fabs(local[(v + 1) % 3]) < boxes[low].halfExtents[(v + 1) % 3] &&
                            std::fabs(local[(v + 2) % 3]) < boxes[low].halfExtents[(v + 2) % 3];
          if (low != up && over && std::fabs(bottomOf(boxes[up]) - topOf(boxes[low])) < 0.005)
            return static_cast<int>(low);
        }
        return -1;
      };
      std::vector<int> below(boxes.size());
      for (std::size_t k = 0; k < boxes.size(); ++k) below[k] = under(k);
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        if (below[b] < 0 ||
            lib.parent(r.placed[b].item) == lib.parent(r.placed[static_cast<std::size_t>(below[b])].item))
          continue;
        ++foreign;
        on += static_cast<int>(std::count(below.begin(), below.end(), static_cast<int>(b)));
      }
    }
    EXPECT_GT(foreign, 0) << "the kinds must pile on each other for the check to say anything";
    return on;
  };
  EXPECT_EQ(onForeign(false), 0);
  EXPECT_GT(onForeign(true), 0);
}

TEST(PlacementJob, ACarriesOverrideLetsCupsCarry) {
  // The control of CupsAreNeverPlacedOnCups: the same cups, table and count, said to carry, do
  // pile, so that test's check would see it if they were put on each other.
  ClassParams carry;
  carry.carries = true;
  const Library lib = libraryOf("tumbler", test::cup(24, 0.035, 0.06, 0.004), carry);
  const JobResult r = placeClutter(smallTable(), lib, TagSet{}, smallJob(10));
  EXPECT_GT(stacked(boxesOf(lib, r)), 0) << r.placed.size() << " placed";
}

TEST(PlacementJob, NothingPilesAboveTheLimit) {
  const Library lib = libraryOf("book", test::closedBox({0.12, 0.16, 0.025}));
  JobSettings s = smallJob(10);
  s.placement.maxPileHeight = 0.06;
  const JobResult r = placeClutter(smallTable(), lib, TagSet{}, s);
  EXPECT_EQ(r.placed.size() + r.rejected.size(), 10u);
  // A pile's top stays under the limit; an item taller than it (a book on its end) may stand
  // alone, its top 1 cm over its height at most (settleAndScore's rule).
  int piled = 0;
  for (const OrientedBox& b : boxesOf(lib, r)) {
    EXPECT_LE(topOf(b), 0.75 + std::max(0.06, topOf(b) - bottomOf(b) + 0.01) + 0.003);
    if (bottomOf(b) > 0.76) {
      ++piled;
      EXPECT_LE(topOf(b), 0.75 + 0.06 + 0.003) << "a piled item tops the pile limit";
    }
  }
  EXPECT_GT(piled, 0) << "the books must pile for the limit to say anything";
  // Without the limit (the default 0.5 m) the same books pile higher than that.
  s.placement.maxPileHeight = 0.5;
  double highest = 0;
  const JobResult free = placeClutter(smallTable(), lib, TagSet{}, s);
  for (const OrientedBox& b : boxesOf(lib, free))
    if (bottomOf(b) > 0.76) highest = std::max(highest, topOf(b));
  EXPECT_GT(highest, 0.75 + 0.06 + 0.003) << "the control should pile higher";
}

TEST(PlacementJob, ATinyRegionFillsAndTheRestIsRejectedAsFull) {
  const Library lib = libraryOf("book", test::closedBox({0.12, 0.16, 0.025}));
  JobSettings s = smallJob(40);
  s.placement.maxPileHeight = 0.03;  // one layer
  const JobResult r = placeClutter(smallTable(), lib, TagSet{}, s);
  // 40 is more than the table could ever hold: the count is capped first, with a warning, at
  // what its map holds side by side, 30 books on their spines (0.09 m2 over 0.12 x 0.025 m).
  // It takes 7 (seed 5); the rest find no pose.
  const auto warning = std::find_if(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
    return w.find("more than the regions can hold") != std::string::npos;
  });
  ASSERT_NE(warning, r.warnings.end());
  const std::size_t capacity = std::stoul(warning->substr(warning->find("at most ") + 8));
  EXPECT_NEAR(static_cast<double>(capacity), 30, 2);
  EXPECT_EQ(r.placed.size() + r.rejected.size(), capacity);
  const auto full = std::count_if(r.rejected.begin(), r.rejected.end(),
                                  [](const RejectedRecord& x) { return x.reason == "region full"; });
  EXPECT_GT(full, 0);
  // Full only after kFullAfter (10) misses in a row, each with its own reason.
  EXPECT_GE(r.rejected.size(), static_cast<std::size_t>(full) + 10);
  for (const RejectedRecord& x : r.rejected) EXPECT_EQ(x.itemPath, "things/book");
  // It is declared full once, after what it took and before the items it then refused.
  ASSERT_EQ(r.fullRegions.size(), 1u);
  const FullRegion& f = r.fullRegions[0];
  EXPECT_EQ(f.regionObject, r.placed.at(0).regionObject);
  EXPECT_EQ(f.placed, r.placed.size());
  EXPECT_LT(f.item + static_cast<std::size_t>(full), capacity + 1);
  EXPECT_GE(f.item, r.placed.size());
  EXPECT_FALSE(f.why.empty());
  // Every placed item took one search that found a pose; each miss before the region was full
  // took at least one that found none, and "region full" ones none at all.
  const auto unsettled = std::count_if(r.rejected.begin(), r.rejected.end(), [](const RejectedRecord& x) {
    return x.reason.find("final settle") != std::string::npos;
  });
  EXPECT_EQ(r.searches - r.searchesFailed, static_cast<std::int64_t>(r.placed.size()) + unsettled);
  EXPECT_GE(r.searchesFailed, static_cast<std::int64_t>(r.rejected.size()) - full);
}

TEST(PlacementJob, ARailIsNoSurface) {
  // A 3 cm rail holds a pencil, but it is a lip, not a place for clutter: it is dropped, and
  // says why, in the scene's units too.
  for (const double unit : {1.0, 100.0}) {
    std::vector<SceneObject> scene = smallTable(0.5);
    PolygonMesh rail;
    test::addBox(rail, {2, 0, 0.6}, {2.6, 0.03, 0.62});
    scene.push_back({"rail", rail, 1.0});
    for (SceneObject& o : scene)
      for (Vec3& v : o.mesh.vertices) v = v * unit;
    const ItemMesh pencil = test::closedBox({0.18 * unit, 0.008 * unit, 0.008 * unit});
    const Library lib = libraryOf("pencil", pencil);
    JobSettings s = smallJob(4);
    s.analysis.sceneScale = unit;
    const JobResult r = placeClutter(scene, lib, TagSet{}, s);
    bool dropped = false;
    for (const AnalysedRegion& a : r.analysis.dropped)
      if (scene[a.region.objectIndex].name == "rail") {
        dropped = true;
        EXPECT_NE(a.score.dropReason.find("a lip or a rail"), std::string::npos) << a.score.dropReason;
        EXPECT_NE(a.score.dropReason.find("under 5 cm"), std::string::npos) << a.score.dropReason;
      }
    EXPECT_TRUE(dropped) << "unit " << unit;
    for (const PlacedRecord& p : r.placed) EXPECT_EQ(p.regionObject, "table");
  }
}

TEST(PlacementJob, WhatAFullRegionCannotHoldGoesWhereThereIsRoom) {
  // A small table for books draws most of the count (F_A 20) and holds two in one layer; a large
  // table for boxes, which no book may go to, was allocated few. What the small one cannot hold
  // is drawn again, as boxes, for the large one.
  std::vector<SceneObject> scene = smallTable(0.2);
  scene[0].name = "small";
  std::vector<SceneObject> large = smallTable(0.8);
  for (Vec3& v : large[0].mesh.vertices) v.x += 2;
  large[0].name = "large";
  scene.push_back(large[0]);
  Library lib;
  const ItemMesh book = test::closedBox({0.12, 0.16, 0.025}), box = test::closedBox({0.1, 0.1, 0.025});
  lib.addItem(lib.addClass(Library::kRoot, "books"), "book", test::shapeOf(book), {}, book);
  lib.addItem(lib.addClass(Library::kRoot, "boxes"), "box", test::shapeOf(box), {}, box);
  TagSet tags;
  tags.objectTags["small"].attraction = 20;
  tags.objectTags["small"].composition = {{"books", 1.0}};
  tags.objectTags["large"].composition = {{"boxes", 1.0}};
  JobSettings s = smallJob(12);
  s.placement.maxPileHeight = 0.03;  // one layer
  const JobResult r = placeClutter(scene, lib, tags, s);
  EXPECT_EQ(r.placed.size() + r.rejected.size(), 12u);
  std::size_t books = 0, boxes = 0;
  for (const PlacedRecord& p : r.placed) {
    EXPECT_EQ(p.itemPath == "books/book", p.regionObject == "small") << p.itemPath << " on " << p.regionObject;
    ++(p.itemPath == "books/book" ? books : boxes);
  }
  EXPECT_LE(books, 4u);
  EXPECT_EQ(r.placed.size(), 12u);
}

}  // namespace
}  // namespace clutter
