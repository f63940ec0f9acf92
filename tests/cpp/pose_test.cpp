#include "clutter/pose.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clutter/errors.h"

namespace clutter {
namespace {

const Vec3 kLocalAxisOfFace[6] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};

TEST(Pose, EachDieFacePutsItsAxisUp) {
  for (int face = 0; face < 6; ++face) {
    const Vec3 up = dieFaceRotation(face).rotate(kLocalAxisOfFace[face]);
    EXPECT_NEAR(up.x, 0, 1e-12) << face;
    EXPECT_NEAR(up.y, 0, 1e-12) << face;
    EXPECT_NEAR(up.z, 1, 1e-12) << face;
  }
}

TEST(Pose, FaceZeroIsIdentityAndAllAreUnitAndDistinct) {
  const Quat q0 = dieFaceRotation(0);
  EXPECT_EQ(q0.w, 1.0);
  EXPECT_EQ(q0.x, 0.0);
  EXPECT_EQ(q0.y, 0.0);
  EXPECT_EQ(q0.z, 0.0);
  for (int a = 0; a < 6; ++a) {
    const Quat q = dieFaceRotation(a);
    EXPECT_NEAR(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z, 1.0, 1e-12);
    // Exactly one local axis ends up along world -Z: the opposite face, which rests on the ground.
    const Vec3 down = q.conjugate().rotate({0, 0, -1});
    EXPECT_NEAR(down.x, -kLocalAxisOfFace[a].x, 1e-12);
    EXPECT_NEAR(down.y, -kLocalAxisOfFace[a].y, 1e-12);
    EXPECT_NEAR(down.z, -kLocalAxisOfFace[a].z, 1e-12);
    for (int b = a + 1; b < 6; ++b) EXPECT_GT(q.angleTo(dieFaceRotation(b)), 1.0) << a << " " << b;
  }
}

TEST(Pose, BadFaceThrows) {
  EXPECT_THROW(dieFaceRotation(-1), InvalidInput);
  EXPECT_THROW(dieFaceRotation(6), InvalidInput);
}

TEST(Pose, OrientedBoxCornersAndVolume) {
  const OrientedBox b{{1, 2, 3}, Quat::fromAxisAngle({0, 0, 1}, M_PI / 2), {1, 2, 3}};
  EXPECT_NEAR(b.volume(), 48.0, 1e-12);
  // A quarter turn about Z swaps the footprint's extents.
  Bounds bounds;
  for (const Vec3& c : b.corners()) bounds.extend(c);
  EXPECT_NEAR(bounds.max.x - bounds.min.x, 4.0, 1e-12);
  EXPECT_NEAR(bounds.max.y - bounds.min.y, 2.0, 1e-12);
  EXPECT_NEAR(bounds.max.z - bounds.min.z, 6.0, 1e-12);
}

}  // namespace
}  // namespace clutter
