#include "fixed_clutter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clutter/errors.h"

namespace clutter {
namespace {

// The matrix the job writes for a box centre pose and a scale (job.cpp's originMatrix).
std::array<double, 16> written(const Pose& pose, const Vec3& offset, double scale) {
  const Vec3 origin = pose.position - pose.rotation.rotate(offset * scale);
  const Vec3 x = pose.rotation.rotate({scale, 0, 0}), y = pose.rotation.rotate({0, scale, 0}),
             z = pose.rotation.rotate({0, 0, scale});
  return {x.x, y.x, z.x, origin.x, x.y, y.y, z.y, origin.y, x.z, y.z, z.z, origin.z, 0, 0, 0, 1};
}

Library oneBook() {
  Library lib;
  const int books = lib.addClass(Library::kRoot, "books");
  lib.addItem(books, "novel", {{0.15, 0.22, 0.03}, {0.01, -0.02, 0.015}, {}});
  return lib;
}

TEST(FixedClutter, TheWrittenMatrixGivesBackTheBoxAndItsRestPose) {
  const Library lib = oneBook();
  for (const double scale : {1.0, 0.8, 123.0}) {
    for (const Quat& q : {Quat{}, Quat::fromAxisAngle({0, 0, 1}, 2.5), Quat::fromAxisAngle({1, 2, -0.5}, 3.1),
                          Quat::fromAxisAngle({0, 1, 0}, M_PI)}) {
      const Pose pose{{1.5, -2, 0.78}, q};
      const auto [body, settled] = fixedClutter(lib, "books/novel", written(pose, {0.01, -0.02, 0.015}, scale), "f");
      EXPECT_NEAR(length(body.box.centre - pose.position), 0, 1e-9 * scale);
      EXPECT_NEAR(body.box.rotation.angleTo(q), 0, 1e-7);
      EXPECT_NEAR(body.box.halfExtents.x, 0.075 * scale, 1e-12 * scale);
      EXPECT_NEAR(body.box.halfExtents.z, 0.015 * scale, 1e-12 * scale);
      EXPECT_TRUE(settled.rested);
      EXPECT_NEAR(length(settled.pose.position - pose.position), 0, 1e-9 * scale);
    }
  }
}

TEST(FixedClutter, OtherMatricesAndUnknownItemsAreInvalidInput) {
  const Library lib = oneBook();
  std::array<double, 16> identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_THROW(fixedClutter(lib, "books/atlas", identity, "f"), InvalidInput);
  EXPECT_THROW(fixedClutter(lib, "books", identity, "f"), InvalidInput);  // a class
  auto stretched = identity;
  stretched[5] = 2;
  auto mirrored = identity;
  mirrored[10] = -1;
  auto projective = identity;
  projective[14] = 1;
  auto infinite = identity;
  infinite[3] = INFINITY;
  for (const auto& m : {stretched, mirrored, projective, infinite}) {
    try {
      fixedClutter(lib, "books/novel", m, "fixed item 7 ('books/novel')");
      ADD_FAILURE() << "accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("fixed item 7 ('books/novel'): matrix must be"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace clutter
