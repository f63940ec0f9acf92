#include <gtest/gtest.h>

#include <cmath>

#include "clutter/errors.h"
#include "clutter/physics.h"
#include "scenes.h"

namespace clutter {
namespace {

Body flatBox(Vec3 centre, Vec3 half, double yaw = 0) {
  Body b;
  b.box = {centre, Quat::fromAxisAngle(kWorldUp, yaw), half};
  return b;
}

int freeze(PhysicsWorld& world, const Body& b) {
  SettleResult at;
  at.pose = {b.box.centre, b.box.rotation};
  return world.commit(b, at);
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

TEST(Physics, FinalSettleOfAnEmptyWorldMovesNothing) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  EXPECT_TRUE(world.finalSettle(0.5, 0.01).empty());
}

TEST(Physics, PlacedSurfaceBelowSeesTurnedItems) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  EXPECT_TRUE(std::isinf(world.placedSurfaceBelow(0.6, 0.3, 2.0, 0.5)));
  freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}, 0.4));
  EXPECT_NEAR(world.placedSurfaceBelow(0.6, 0.3, 2.0, 0.5), 0.78, 1e-9);
  EXPECT_TRUE(std::isinf(world.placedSurfaceBelow(0.6, 0.3, 2.0, 0.9))) << "its top lies below the reach";
  EXPECT_TRUE(std::isinf(world.placedSurfaceBelow(0.75, 0.3, 2.0, 0.5))) << "beside the turned box";
  EXPECT_NEAR(world.highestItemUnder({{0.7, 0.3, 0.9}, {}, {0.05, 0.05, 0.01}}, 2.0), 0.78, 1e-3);
}

}  // namespace
}  // namespace clutter
