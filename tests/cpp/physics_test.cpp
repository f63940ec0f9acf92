#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_TRUE(r.touchedFurniture);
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

TEST(Physics, TallPileStaysPutWhenEverythingIsDynamic) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  double z = 0.75;
  freeze(world, flatBox({0.9, 0.17, z + 0.015}, {0.075, 0.11, 0.015}));
  z += 0.03;
  for (int i = 0; i < 7; ++i) {
    freeze(world, flatBox({0.95 + 0.01 * (i % 3), 0.16, z + 0.005}, {0.105, 0.1485, 0.005}, 0.05 * i));
    z += 0.01;
  }
  const std::vector<int> moved = world.finalSettle(2.0, 0.002);
  EXPECT_TRUE(moved.empty()) << moved.size() << " moved";
  EXPECT_NEAR(world.itemPose(0).position.z, 0.765, 0.002);
}

TEST(Physics, SurfaceBelowSeesFurnitureAndPlacedItems) {
  PhysicsWorld world(test::deskScene(), PhysicsSettings{});
  EXPECT_NEAR(world.surfaceBelow(0.6, 0.3, 2.0, 0.5), 0.75, 1e-9);
  freeze(world, flatBox({0.6, 0.3, 0.765}, {0.075, 0.11, 0.015}, 0.4));
  EXPECT_NEAR(world.surfaceBelow(0.6, 0.3, 2.0, 0.5), 0.78, 1e-9);
  EXPECT_TRUE(std::isinf(world.surfaceBelow(5.0, 5.0, 2.0, 0.5)));
}

}  // namespace
}  // namespace clutter
