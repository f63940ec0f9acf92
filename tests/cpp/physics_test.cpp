// The physics world: settles, commits and the final settle; mass centres, cylinders, the placed
// items' grid and remove.
#include <gtest/gtest.h>

#include <cmath>

#include "clutter/errors.h"
#include "items.h"
#include "physics.h"
#include "placement.h"
#include "scenes.h"

namespace clutter {
namespace {

using test::boxBody;
using test::freeze;
using test::kBook;
using test::kCarriesNothing;
using test::surfaceBelow;

Body flatBox(Vec3 centre, Vec3 half, double yaw = 0) {
  Body b;
  b.box = {centre, Quat::fromAxisAngle(kWorldUp, yaw), half};
  return b;
}

TEST(Physics, BoxDroppedOnTheDeskComesToRestOnIt) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const SettleResult r = world.settle(flatBox({0.6, 0.3, 0.75 + 0.015 + 0.001}, {0.075, 0.11, 0.015}, 0.3));
  EXPECT_TRUE(r.rested);
  EXPECT_NEAR(r.pose.position.z, 0.765, 0.001);
  EXPECT_LT(r.penetration, 0.001);
  // Resting flat, its support is its whole bottom face: the centre lies half its width inside.
  EXPECT_NEAR(r.supportMargin, 0.075, 0.005);
  EXPECT_LT(r.steps, 120);
}

TEST(Physics, SettleLeavesTheWorldAsItWas) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const int under = freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}));
  const Pose before = world.itemPose(under);
  // Dropped half over the edge of the book below: it tips and pushes.
  const SettleResult r = world.settle(flatBox({0.68, 0.3, 0.80}, {0.075, 0.11, 0.015}));
  ASSERT_EQ(r.woken.size(), 1u);
  const Pose after = world.itemPose(under);
  EXPECT_EQ(before.position.x, after.position.x);
  EXPECT_EQ(before.position.z, after.position.z);
  EXPECT_EQ(before.rotation.w, after.rotation.w);
}

TEST(Physics, AWokenItemThatNothingTouchesStaysExactlyWhereItLay) {
  // A book 1 cm beside the drop is within reach, so it takes part; untouched, it must cost no
  // steps of its own and come back where it lay, bit for bit (before, it was stepped and drifted).
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const int beside = freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}));
  const Pose before = world.itemPose(beside);
  const std::int64_t stepped = world.stats().bodySteps;
  const SettleResult r = world.settle(flatBox({0.76, 0.3, 0.80}, {0.075, 0.11, 0.015}));
  ASSERT_EQ(r.woken, std::vector<int>{beside});
  EXPECT_TRUE(r.rested);
  EXPECT_EQ(world.stats().bodySteps - stepped, r.steps) << "only the candidate was stepped";
  EXPECT_EQ(r.moved[0].translation, 0.0);
  EXPECT_EQ(r.moved[0].rotation, 0.0);
  EXPECT_EQ(r.wokenPoses[0].position.z, before.position.z);
  EXPECT_EQ(r.wokenPoses[0].rotation.w, before.rotation.w);
}

TEST(Physics, ASettleThatWakesItemsHasTheShorterStepLimit) {
  // Dropped half over a book, a book tips and pushes it for longer than 10 steps: with the
  // crowded limit at 10 it is stopped there, unrested; alone on the desk it runs past it.
  PhysicsSettings settings;
  settings.crowdedSteps = 10;
  PhysicsWorld world(test::deskScene(), settings);
  freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}));
  const SettleResult crowded = world.settle(flatBox({0.68, 0.3, 0.80}, {0.075, 0.11, 0.015}));
  ASSERT_EQ(crowded.woken.size(), 1u);
  EXPECT_EQ(crowded.steps, 10);
  EXPECT_FALSE(crowded.rested);
  const SettleResult alone = world.settle(flatBox({0.3, 0.3, 0.80}, {0.075, 0.11, 0.015}));
  EXPECT_TRUE(alone.woken.empty());
  EXPECT_GT(alone.steps, 10);
  EXPECT_TRUE(alone.rested);
  settings.crowdedSteps = 0;
  EXPECT_THROW(PhysicsWorld(test::deskScene(), settings), InvalidInput);
}

TEST(Physics, CommitTakesTheDisturbanceToEarlierItems) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const int under = freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}));
  // Dropped half over the book below, it pushes it: the commit must keep where the book went.
  const Body drop = flatBox({0.68, 0.3, 0.80}, {0.075, 0.11, 0.015});
  const SettleResult r = world.settle(drop);
  ASSERT_EQ(r.woken, std::vector<int>{under});
  ASSERT_GT(r.moved[0].translation + r.moved[0].rotation, 1e-4) << "the drop should disturb the book";
  const int id = world.commit(drop, r);
  EXPECT_EQ(world.itemPose(under).position.x, r.wokenPoses[0].position.x);
  EXPECT_EQ(world.itemPose(under).rotation.w, r.wokenPoses[0].rotation.w);
  EXPECT_EQ(world.itemPose(id).position.z, r.pose.position.z);
  EXPECT_EQ(world.itemCount(), 2u);
}

TEST(Physics, TallPileStaysPutWhenEverythingIsDynamic) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  double z = 0.75;
  freeze(world, flatBox({0.9, 0.17, z + 0.015}, {0.075, 0.11, 0.015}));
  z += 0.03;
  for (int i = 0; i < 7; ++i) {
    freeze(world, flatBox({0.95 + 0.01 * (i % 3), 0.16, z + 0.005}, {0.105, 0.1485, 0.005}, 0.05 * i));
    z += 0.01;
  }
  const std::vector<int> moved = world.finalSettle(2.0, 0.01);
  EXPECT_TRUE(moved.empty()) << moved.size() << " moved";
  EXPECT_NEAR(world.itemPose(0).position.z, 0.765, 0.002);
}

TEST(Physics, PileOfTurnedPadsOnABookDoesNotSinkThroughTheDesk) {
  // Poses a placement run produced: with 16 contacts between items, the all-dynamic LCP of this
  // pile went wrong and the book at its bottom sank through the desk.
  struct Placed {
    Vec3 centre;
    Quat rotation;
    Vec3 half;
  };
  const Placed pile[] = {
      {{0.89426148871822275, 0.16627254343905756, 0.76498161277115873},
       {-0.70503501992402329, -0.00020212501407994784, -1.467740806636468e-05, 0.70917246111984955},
       {0.074999999999999997, 0.11, 0.014999999999999999}},
      {{0.99557628857236502, 0.16746686750964165, 0.78481717410163199},
       {0.70824868822112119, 0.00035338489151265942, 0.00013363231691081723, 0.70596292600573851},
       {0.105, 0.14849999999999999, 0.0050000000000000001}},
      {{0.97992984765521651, 0.1648378781859634, 0.79471968472497134},
       {0.69796733294521929, 0.00066143705476082659, -0.00018190923064035291, 0.71612927014009975},
       {0.105, 0.14849999999999999, 0.0050000000000000001}},
      {{1.0024212153776941, 0.12736436504055421, 0.80451381060243032},
       {-0.72977134087583961, -3.2734308924193716e-05, -0.00058077300764342, 0.68369104986642748},
       {0.105, 0.14849999999999999, 0.0050000000000000001}},
      {{0.95574179155634731, 0.15254910153557608, 0.8144540771848805},
       {-0.69119829383704356, -0.0002825125377725124, -0.00034231076846899175, 0.72266501340992273},
       {0.105, 0.14849999999999999, 0.0050000000000000001}},
      {{0.8710814538868612, 0.15704050901880437, 0.82434402005238361},
       {0.00022547598534356761, -0.12380105888438551, 0.99230688169030912, 0.00054729310255895852},
       {0.105, 0.14849999999999999, 0.0050000000000000001}},
      {{0.85848057918639664, 0.027614092769971382, 0.83406521212442652},
       {-0.71307908938174935, -0.0010841928639056873, -0.00038428773846253464, 0.70108265499530309},
       {0.105, 0.14849999999999999, 0.0050000000000000001}},
  };
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  for (const Placed& p : pile) {
    Body b;
    b.box = {p.centre, p.rotation, p.half};
    freeze(world, b);
  }
  world.finalSettle(1.0, 0.005);
  EXPECT_NEAR(world.itemPose(0).position.z, 0.765, 0.002);
  for (std::size_t i = 1; i < world.itemCount(); ++i)
    EXPECT_GT(world.itemPose(static_cast<int>(i)).position.z, 0.78) << "pad " << i << " sank";
}

TEST(Physics, BookDroppedOnAPileOfPadsComesToRest) {
  // Thin pads touch each other at a few points, so their speeds flicker about zero while they go
  // nowhere: a speed test never saw this pile rest, and every landing on it was rejected.
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  double z = 0.75;
  for (int i = 0; i < 6; ++i) {
    freeze(world, flatBox({0.5 + 0.012 * (i % 3), 0.2 - 0.008 * (i % 2), z + 0.005}, {0.105, 0.1485, 0.005}, 0.04 * i));
    z += 0.01;
  }
  const SettleResult r = world.settle(flatBox({0.52, 0.2, z + 0.02 + 0.001}, {0.125, 0.165, 0.02}, 0.1));
  EXPECT_TRUE(r.rested) << r.steps << " steps";
  EXPECT_LT(r.steps, 200);
  EXPECT_NEAR(r.pose.position.z, z + 0.02, 0.003);
  // The pads deep in the pile are held by those above: only the top ones take part.
  EXPECT_EQ(r.woken.size(), 2u);
}

TEST(Physics, SettleGivesUpOnAnItemThatFallsOffTheDesk) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const SettleResult r = world.settle(flatBox({1.3, 0.3, 0.8}, {0.05, 0.05, 0.02}), 0.74);
  EXPECT_FALSE(r.rested);
  EXPECT_LT(r.pose.position.z, 0.74);
  EXPECT_LT(r.steps, 60) << "stopped as soon as it fell below, not after the step limit";
}

TEST(Physics, SettleStopsWhenTheLostTestSaysSo) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  // Two thirds over the desk's edge (x = 1.2): it tips off.
  const Body hanging = flatBox({1.22, 0.3, 0.771}, {0.03, 0.03, 0.02});
  const SettleResult fell = world.settle(hanging, 0.74);
  ASSERT_FALSE(fell.lost);
  ASSERT_LT(fell.pose.position.z, 0.74);
  int asked = 0;
  const SettleResult lost = world.settle(hanging, 0.74, nullptr, [&](const Vec3& c) {
    ++asked;
    return c.x > 1.23;
  });
  EXPECT_TRUE(lost.lost);
  EXPECT_FALSE(lost.rested);
  EXPECT_GT(lost.pose.position.x, 1.23);
  EXPECT_GT(lost.pose.position.z, 0.74) << "stopped on its way off, before it fell below";
  EXPECT_LT(lost.steps, fell.steps);
  EXPECT_GE(asked, 1);
  EXPECT_LT(asked, lost.steps) << "asked every few steps, not every step";
  // A test that never says lost changes nothing.
  const SettleResult kept = world.settle(hanging, 0.74, nullptr, [](const Vec3&) { return false; });
  EXPECT_EQ(kept.steps, fell.steps);
  EXPECT_EQ(kept.pose.position.x, fell.pose.position.x);
}

TEST(Physics, SettleStopsPast60PercentOfItsLimitWhenRefusedTwiceInARow) {
  // Dropped half over a book, the box tips and pushes it past the crowded limit (64 here; it
  // rests after 81): refused at every ask (one each 16 steps), it is stopped at the second ask
  // from just under one ask before 60% of the limit, unrested.
  PhysicsSettings settings;
  settings.crowdedSteps = 64;
  PhysicsWorld world(test::deskScene(), settings);
  freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}));
  const Body tipping = flatBox({0.67, 0.3, 0.81}, {0.075, 0.11, 0.015});
  const SettleResult left = world.settle(tipping);
  ASSERT_EQ(left.woken.size(), 1u);
  ASSERT_EQ(left.steps, 64);
  int asked = 0;
  std::vector<double> heights;
  const SettleResult stopped = world.settle(tipping, -INFINITY, nullptr, {}, [&](const SettleResult& now) {
    ++asked;
    heights.push_back(now.supportHeight);
    return true;
  });
  EXPECT_EQ(stopped.steps, 48);
  EXPECT_FALSE(stopped.rested);
  EXPECT_EQ(asked, 2) << "asked at steps 32 and 48, not before";
  EXPECT_GT(heights.back(), 0) << "asked of the state the settle is in, with its support";
  // Refused at one ask in two, it is never refused twice in a row, and runs as without the test.
  bool say = false;
  const SettleResult alternating = world.settle(tipping, -INFINITY, nullptr, {}, [&](const SettleResult&) {
    say = !say;
    return say;
  });
  EXPECT_EQ(alternating.steps, left.steps);
  EXPECT_EQ(alternating.rested, left.rested);
  EXPECT_EQ(alternating.pose.position.x, left.pose.position.x) << "asking does not change the settle";
  EXPECT_EQ(alternating.pose.rotation.w, left.pose.rotation.w);
}

TEST(Physics, CancelledFinalSettleLeavesTheItemsWhereTheyWere) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const int hanging = freeze(world, flatBox({1.24, 0.3, 0.765}, {0.075, 0.11, 0.015}));  // mostly off the edge
  Context cancelled;
  cancelled.cancel();
  EXPECT_THROW(world.finalSettle(1.0, 0.01, &cancelled), Cancelled);
  EXPECT_NEAR(world.itemPose(hanging).position.x, 1.24, 1e-12);
  EXPECT_EQ(world.finalSettle(1.0, 0.01), std::vector<int>{hanging}) << "it falls once the settle runs";
}

TEST(Physics, HullOnTheDeskRestsOnItsFaceNotOnAPoint) {
  // libccd alone gives a hull one contact per desk triangle: it rocked, and its support was a
  // point or a line. The manifold's corners make it rest on its face.
  PhysicsSettings hulls;
  hulls.shape = CollisionShape::ConvexHull;
  PhysicsWorld world(test::deskScene(), hulls);
  Body b = flatBox({0.6, 0.3, 0.75 + 0.015 + 0.001}, {0.075, 0.11, 0.015}, 0.3);
  b.hull = test::chamferedBox({0.15, 0.22, 0.03}, {0, 0, 0});
  const SettleResult r = world.settle(b);
  EXPECT_TRUE(r.rested) << r.steps << " steps";
  EXPECT_NEAR(r.pose.position.z, 0.765, 0.002);
  EXPECT_GT(r.supportMargin, 0.04) << "resting on its bottom face, the centre lies well inside its support";
  EXPECT_LT(r.penetration, 0.002);
}

TEST(Physics, AHullSettlesOnAOneTriangleObject) {
  // ODE's convex-trimesh test reads the mesh's AABB tree, which a one-triangle trimesh lacks: it crashed.
  PolygonMesh tri;
  tri.vertices = {{0, 0, 0.5}, {1, 0, 0.5}, {0, 1, 0.5}};
  test::addPolygon(tri, {0, 1, 2});
  PhysicsSettings hulls;
  hulls.shape = CollisionShape::ConvexHull;
  PhysicsWorld world({{"tri", tri, 1.0}}, hulls);
  Body b = flatBox({0.25, 0.25, 0.5 + 0.015 + 0.001}, {0.075, 0.11, 0.015});
  b.hull = test::chamferedBox({0.15, 0.22, 0.03}, {0, 0, 0});
  const SettleResult r = world.settle(b);
  EXPECT_TRUE(r.rested) << r.steps << " steps";
  EXPECT_NEAR(r.pose.position.z, 0.515, 0.002) << "it rests on the triangle";
}

TEST(Physics, FinalSettleReportsItsProgress) {
  // It steps every placed item at once: with thousands, minutes passed with no progress shown.
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}));
  Context context;
  {
    const ProgressSpan half(&context, 0.0, 0.5);
    world.finalSettle(0.5, 0.01, &context);
  }
  EXPECT_EQ(context.progress(), 0.5) << "the whole of its span";
}

TEST(Physics, AHullAwayFromItsBoxCentreMakesODEPrintNothing) {
  // ODE checks each face of a convex against the geom's origin and prints a warning on stdout for
  // each that does not face away from it: 3,000 lines a call for a hull that missed its box centre.
  PhysicsSettings hulls;
  hulls.shape = CollisionShape::ConvexHull;
  PhysicsWorld world(test::deskScene(), hulls);
  Body b = flatBox({0.6, 0.3, 0.75 + 0.05 + 0.001}, {0.075, 0.11, 0.05});
  b.hull = test::chamferedBox({0.15, 0.22, 0.03}, {0, 0, 0.035});  // all above the box's centre
  testing::internal::CaptureStdout();
  const SettleResult r = world.settle(b);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed, "");
  EXPECT_TRUE(r.rested) << r.steps << " steps";
  EXPECT_NEAR(r.pose.position.z, 0.75 - 0.02, 0.002) << "the hull's bottom, 2 cm above the box's centre, rests on it";
}

TEST(Physics, FinalSettleOfAnEmptyWorldMovesNothing) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  EXPECT_TRUE(world.finalSettle(0.5, 0.01).empty());
}

TEST(Physics, PlacedSurfacesBelowSeeTurnedItems) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  EXPECT_TRUE(std::isinf(surfaceBelow(world, 0.6, 0.3, 2.0, 0.5)));
  freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}, 0.4));
  EXPECT_NEAR(surfaceBelow(world, 0.6, 0.3, 2.0, 0.5), 0.78, 1e-9);
  EXPECT_TRUE(std::isinf(surfaceBelow(world, 0.6, 0.3, 2.0, 0.9))) << "its top lies below the reach";
  EXPECT_TRUE(std::isinf(surfaceBelow(world, 0.75, 0.3, 2.0, 0.5))) << "beside the turned box";
  EXPECT_NEAR(world.highestItemUnder({{0.7, 0.3, 0.9}, {}, {0.05, 0.05, 0.01}}, 2.0), 0.78, 1e-3);
}

// A block table whose top (at 0.75) ends at x = 0.
std::vector<SceneObject> ledge() { return {{"ledge", test::box({-0.5, -0.5, 0}, {0, 0.5, 0.75}), 1.0}}; }

TEST(PhysicsMassCentre, AnLShapeOverAnEdgeRestsOnItsHeavyEnd) {
  // The L of shape_test: a slab 0.2 long with an upright at its -X end; mass 4 cm towards -X.
  ItemMesh l;
  test::addClosedBox(l, {0, 0, 0}, {0.2, 0.05, 0.02});
  test::addClosedBox(l, {0, 0, 0.02}, {0.04, 0.05, 0.12});
  Library lib;
  const int item = lib.addItem(Library::kRoot, "l", test::shapeOf(l), {}, l);
  const ItemBody body = itemBody(lib, item, 1.0);
  ASSERT_NEAR(body.collider.massCentre.x, -0.04, 1e-9);
  // Its box centre 1 cm beyond the edge: the mass centre is 3 cm inside, so it rests.
  Body spawn;
  spawn.box = {{0.01, 0, 0.75 + 0.06 + 0.001}, {}, body.halfExtents};
  spawn.hull = body.hull;
  spawn.collider = body.collider;
  PhysicsWorld world(ledge(), PhysicsSettings{});
  const SettleResult held = world.settle(spawn, 0.5);
  EXPECT_TRUE(held.rested);
  EXPECT_NEAR(held.pose.position.z, spawn.box.centre.z, 0.005);
  EXPECT_NEAR(held.pose.position.x, 0.01, 0.005);
  // With its mass at its box centre, over air, it tips off the ledge.
  spawn.collider.massCentre = {};
  const SettleResult tipped = world.settle(spawn, 0.5);
  EXPECT_LT(tipped.pose.position.z, spawn.box.centre.z - 0.02);
}

TEST(PhysicsMassCentre, SupportHeightIsOfTheMassCentre) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  Body b = boxBody({0.6, 0.3, 0.761}, kBook);
  EXPECT_NEAR(world.settle(b).supportHeight, 0.01, 0.001);
  b.collider.massCentre = {0, 0, -0.005};
  EXPECT_NEAR(world.settle(b).supportHeight, 0.005, 0.001);
}

TEST(PhysicsSettle, ReportsWhatItRestsOn) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const SettleResult onDesk = world.settle(boxBody({0.3, 0.3, 0.761}, kBook));
  EXPECT_FALSE(onDesk.onClutter);
  EXPECT_FALSE(onDesk.onNonCarrier);
  freeze(world, boxBody({0.6, 0.3, 0.77}, {0.08, 0.08, 0.02}));
  freeze(world, boxBody({0.9, 0.3, 0.77}, {0.08, 0.08, 0.02}, kCarriesNothing));
  const SettleResult onCarrier = world.settle(boxBody({0.6, 0.3, 0.801}, kBook));
  EXPECT_TRUE(onCarrier.onClutter);
  EXPECT_FALSE(onCarrier.onNonCarrier);
  const SettleResult onCup = world.settle(boxBody({0.9, 0.3, 0.801}, kBook));
  EXPECT_TRUE(onCup.onClutter);
  EXPECT_TRUE(onCup.onNonCarrier);
}

TEST(PhysicsSettle, ARodLyingOnTheDeskRestsAlongItsLine) {
  Library lib;
  const ItemMesh rod = test::prism(32, 0.005, 0.18, 0);
  const int item = lib.addItem(Library::kRoot, "rod", test::shapeOf(rod), {}, rod);
  const ItemBody body = itemBody(lib, item, 1.0);
  ASSERT_TRUE(body.collider.mayLie);
  Body spawn;
  spawn.box = {{0.6, 0.3, 0.75 + 0.005 + 0.001}, {}, body.halfExtents};
  spawn.hull = body.hull;
  spawn.collider = body.collider;
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const SettleResult r = world.settle(spawn);
  EXPECT_TRUE(r.rested);
  EXPECT_GT(r.lineMargin, 0.05) << "its centre lies well within its 0.18 line of support";
  spawn.collider.mayLie = false;
  EXPECT_EQ(world.settle(spawn).lineMargin, 0.0);
}

TEST(PhysicsCylinder, AStandingCylinderIsRoundNotItsBox) {
  // A can (r 0.04) and a small box by its box's corner, outside its circle, in the air.
  Library lib;
  const ItemMesh can = test::prism(32, 0.04, 0.1);
  const int item = lib.addItem(Library::kRoot, "can", test::shapeOf(can), {}, can);
  const ItemBody body = itemBody(lib, item, 1.0);
  ASSERT_EQ(body.collider.kind, ColliderKind::Cylinder);
  for (CollisionShape shape : {CollisionShape::Auto, CollisionShape::Box}) {
    PhysicsSettings settings;
    settings.shape = shape;
    PhysicsWorld world(test::deskScene(), settings);
    Body b;
    b.box = {{0.6, 0.3, 1.2}, {}, body.halfExtents};
    b.hull = body.hull;
    b.collider = body.collider;
    const int id = freeze(world, b);
    freeze(world, boxBody({0.6 + 0.045, 0.3 + 0.045, 1.2}, {0.01, 0.01, 0.01}));
    if (shape == CollisionShape::Auto)
      EXPECT_LT(world.contactDepth(id, {}), 0.0) << "a cylinder does not reach its box's corners";
    else
      EXPECT_GT(world.contactDepth(id, {}), 0.0) << "a box collider does";
  }
}

TEST(PhysicsCylinder, ALyingCylinderRestsAsItsHullOnAFace) {
  // A 12-gon can lying on its side, rolled 10 degrees off a face: its hull rolls onto a face (a
  // true cylinder would stay as put, nothing pushing it).
  Library lib;
  const ItemMesh can = test::prism(12, 0.04, 0.1, 0);
  const int item = lib.addItem(Library::kRoot, "can", test::shapeOf(can), {}, can);
  const ItemBody body = itemBody(lib, item, 1.0);
  ASSERT_EQ(body.collider.kind, ColliderKind::Cylinder);
  ASSERT_EQ(body.collider.axis, 0);
  // The 12-gon's faces face 15 + 30k degrees about X; turn one down (-Z), then 10 degrees more.
  const double down = -M_PI / 2 - 15 * M_PI / 180;
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  Body b;
  b.box = {{0.6, 0.3, 0.75 + 0.041}, Quat::fromAxisAngle({1, 0, 0}, down + 10 * M_PI / 180), body.halfExtents};
  b.hull = body.hull;
  b.collider = body.collider;
  const SettleResult r = world.settle(b);
  ASSERT_TRUE(r.rested);
  const Vec3 up = r.pose.rotation.rotate({0, 0, 1});  // the item's Z in the world
  const double roll = std::atan2(up.z, up.y) * 180 / M_PI;
  const double offFace = std::fabs(std::remainder(roll - 15, 30.0));
  EXPECT_LT(offFace, 2.0) << "rolled to " << roll << " degrees";
}

TEST(PhysicsGrid, ItemsAndQueriesWiderThanTheGridAreStillFound) {
  // A placed slab 2 km wide among small items, with the grid's cell at 5 cm: the slab covers
  // 1.6e9 cells, so it lives in the oversized list, and a query as wide scans the items instead.
  PhysicsSettings settings;
  settings.gridCell = 0.05;
  PhysicsWorld world(test::deskScene(), settings);
  const int slab = freeze(world, boxBody({0.6, 0.3, 0.77}, {1000, 1000, 0.01}));
  const int small = freeze(world, boxBody({0.3, 0.3, 0.80}, {0.02, 0.02, 0.02}));
  EXPECT_NEAR(surfaceBelow(world, 400.0, -300.0, 1.0, 0.7), 0.78, 1e-9);  // far out on the slab
  EXPECT_NEAR(surfaceBelow(world, 0.3, 0.3, 1.0, 0.7), 0.82, 1e-9);       // the small one on top
  EXPECT_NEAR(world.highestItemUnder({{0.3, 0.3, 0.9}, {}, {5000, 5000, 0.01}}, 1.0), 0.82, 1e-9);
  // A candidate dropped far out on the slab has it in its settle (and, of the small ones, nothing).
  const SettleResult r = world.settle(boxBody({-200.0, 100.0, 0.80}, kBook));
  EXPECT_EQ(r.woken, std::vector<int>{slab});
  world.remove(slab);
  EXPECT_EQ(surfaceBelow(world, 400.0, -300.0, 1.0, 0.7), -INFINITY);
  EXPECT_NEAR(surfaceBelow(world, 0.3, 0.3, 1.0, 0.7), 0.82, 1e-9);
  (void)small;
}

TEST(PhysicsGrid, ACellThatIsNotPositiveIsRefused) {
  PhysicsSettings settings;
  settings.gridCell = 0;
  EXPECT_THROW(PhysicsWorld(test::deskScene(), settings), InvalidInput);
}

TEST(PhysicsRemove, ARemovedItemIsNoLongerThere) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  const int kept = freeze(world, boxBody({0.3, 0.3, 0.77}, {0.05, 0.05, 0.02}));
  const int gone = freeze(world, boxBody({0.6, 0.3, 0.77}, {0.05, 0.05, 0.02}));
  EXPECT_NEAR(surfaceBelow(world, 0.6, 0.3, 1.0, 0.7), 0.79, 1e-9);
  world.remove(gone);
  world.remove(gone);  // twice is harmless
  EXPECT_EQ(surfaceBelow(world, 0.6, 0.3, 1.0, 0.7), -INFINITY);
  EXPECT_EQ(world.highestItemUnder({{0.6, 0.3, 0.9}, {}, kBook}, 1.0), -INFINITY);
  EXPECT_NEAR(surfaceBelow(world, 0.3, 0.3, 1.0, 0.7), 0.79, 1e-9);
  // A drop there falls to the desk, touching nothing placed.
  const SettleResult r = world.settle(boxBody({0.6, 0.3, 0.80}, kBook));
  EXPECT_NEAR(r.pose.position.z, 0.76, 0.002);
  EXPECT_FALSE(r.onClutter);
  EXPECT_TRUE(r.woken.empty());
  // The final settle leaves it out and moves the rest as before.
  EXPECT_TRUE(world.finalSettle(0.5, 0.01).empty());
  EXPECT_NEAR(world.itemPose(kept).position.z, 0.77, 0.002);
  EXPECT_EQ(world.itemCount(), 2u);  // its id stays unused
}

// One level triangle (a floor of side `side`) with its hypotenuse from (side, 0) to (0, side).
SceneObject levelTriangle(double side) {
  SceneObject o{"floor", {}, 1.0};
  o.mesh.vertices = {{0, 0, 0}, {side, 0, 0}, {0, side, 0}};
  o.mesh.loopStart = {0};
  o.mesh.loopTotal = {3};
  o.mesh.loops = {0, 1, 2};
  return o;
}

// The level edges are binned in the cells they cross, and an edge across more than kMaxEdgeCells is
// read by every query: binned over its bounds, a 400 m triangle took 2.9 s, and a 10 km one would
// not finish.
TEST(Physics, LevelEdgesAreFoundAlongALongDiagonalAndOnAHugeFloor) {
  for (const double side : {30.0, 10000.0}) {
    const PhysicsWorld world({levelTriangle(side)}, PhysicsSettings{});
    const double mid = side / 2;
    EXPECT_TRUE(world.nearLevelEdge({{mid + 0.001, mid + 0.001}}, 0.0, 0.002, 0.003)) << side;
    EXPECT_TRUE(world.nearLevelEdge({{side * 0.37, 0.001}}, 0.0, 0.002, 0.003)) << side;
    EXPECT_FALSE(world.nearLevelEdge({{mid - 1, mid - 1}}, 0.0, 0.002, 0.003)) << side;
    EXPECT_FALSE(world.nearLevelEdge({{mid + 0.001, mid + 0.001}}, 0.5, 0.002, 0.003)) << side << ": another height";
  }
}

}  // namespace
}  // namespace clutter
