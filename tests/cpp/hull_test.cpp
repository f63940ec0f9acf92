#include "hull.h"

#include <gtest/gtest.h>

#include <cmath>

#include "clutter/errors.h"
#include "clutter/pose.h"
#include "clutter/random.h"

namespace clutter {
namespace {

std::vector<Vec3> cubeCorners(Vec3 lo = {0, 0, 0}, double size = 1) {
  std::vector<Vec3> c;
  for (int i = 0; i < 8; ++i) c.push_back(lo + Vec3{(i & 1) ? size : 0.0, (i & 2) ? size : 0.0, (i & 4) ? size : 0.0});
  return c;
}

// Checks every triangle faces outward (each contributes positive volume about the hull's
// centroid) and every point lies inside or on the hull.
void expectValidHull(const ConvexHull& hull, const std::vector<Vec3>& points, double expectedVolume) {
  ASSERT_GE(hull.vertices.size(), 4u);
  Vec3 centroid;
  for (const Vec3& v : hull.vertices) centroid += v;
  centroid = centroid / static_cast<double>(hull.vertices.size());
  double volume = 0;
  for (const auto& t : hull.triangles) {
    const Vec3 a = hull.vertices[static_cast<std::size_t>(t[0])] - centroid;
    const Vec3 b = hull.vertices[static_cast<std::size_t>(t[1])] - centroid;
    const Vec3 c = hull.vertices[static_cast<std::size_t>(t[2])] - centroid;
    const double v = dot(a, cross(b, c)) / 6.0;
    EXPECT_GT(v, 0);
    volume += v;
    const Vec3 n = normalized(cross(b - a, c - a));
    for (const Vec3& p : points) EXPECT_LE(dot(n, p - centroid - a), 1e-9);
  }
  EXPECT_NEAR(volume, expectedVolume, 1e-9);
  // Closed: every directed edge has its reverse.
  std::size_t unmatched = 0;
  for (const auto& t : hull.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      bool found = false;
      for (const auto& u : hull.triangles)
        for (int j = 0; j < 3; ++j)
          found |= u[static_cast<std::size_t>(j)] == b && u[static_cast<std::size_t>((j + 1) % 3)] == a;
      unmatched += !found;
    }
  EXPECT_EQ(unmatched, 0u);
}

TEST(Hull, UnitCubeHasVolumeOne) {
  const auto c = cubeCorners();
  EXPECT_NEAR(convexHullVolume(c), 1.0, 1e-12);
  const ConvexHull hull = convexHull(c);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  expectValidHull(hull, c, 1.0);
}

TEST(Hull, InteriorPointsDoNotChangeTheCube) {
  auto c = cubeCorners();
  Random r(7);
  for (int i = 0; i < 200; ++i) c.push_back({r.uniform(), r.uniform(), r.uniform()});
  // Points on faces and edges are coplanar with hull faces: on the hull, but not vertices.
  c.push_back({0.5, 0.5, 1.0});
  c.push_back({0.5, 0.0, 0.0});
  c.insert(c.begin(), Vec3{0.5, 0.5, 0.5});
  EXPECT_NEAR(convexHullVolume(c), 1.0, 1e-12);
  const ConvexHull hull = convexHull(c);
  EXPECT_EQ(hull.vertices.size(), 8u);
  expectValidHull(hull, c, 1.0);
}

TEST(Hull, TetrahedronIsOneSixth) {
  const std::vector<Vec3> t{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_NEAR(convexHullVolume(t), 1.0 / 6.0, 1e-15);
  const ConvexHull hull = convexHull(t);
  EXPECT_EQ(hull.triangles.size(), 4u);
  expectValidHull(hull, t, 1.0 / 6.0);
}

TEST(Hull, FarFromTheOriginKeepsItsPrecision) {
  const auto c = cubeCorners({1e6, -2e6, 3e5}, 0.01);
  EXPECT_NEAR(convexHullVolume(c), 1e-6, 1e-12);
}

TEST(Hull, RandomBallConvergesToItsVolume) {
  Random r(42);
  const double ball = 4.0 / 3.0 * M_PI;
  double previousError = 1;
  for (int n : {50, 500, 5000}) {
    std::vector<Vec3> pts;
    while (static_cast<int>(pts.size()) < n) {
      const Vec3 p{r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1)};
      if (dot(p, p) <= 1) pts.push_back(p);
    }
    const double v = convexHullVolume(pts);
    EXPECT_LT(v, ball);
    const double error = (ball - v) / ball;
    EXPECT_LT(error, previousError) << n;
    previousError = error;
    if (n == 500) expectValidHull(convexHull(pts), pts, v);
  }
  EXPECT_LT(previousError, 0.08);  // the missing volume shrinks like n^(-2/3)
}

TEST(Hull, PointsOnASphereAllBecomeVertices) {
  // Every point is extreme, so each insertion replaces faces: the hardest case for the builder.
  std::vector<Vec3> pts;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2.0 * i + 1) / n, rho = std::sqrt(1 - z * z), phi = i * 2.399963229728653;
    pts.push_back({rho * std::cos(phi), rho * std::sin(phi), z});
  }
  const ConvexHull hull = convexHull(pts);
  EXPECT_EQ(hull.vertices.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(hull.triangles.size(), static_cast<std::size_t>(2 * n - 4));  // Euler, all triangles
  expectValidHull(hull, pts, convexHullVolume(pts));
}

TEST(Hull, DegenerateSetsHaveNoVolume) {
  EXPECT_EQ(convexHullVolume({}), 0.0);
  EXPECT_EQ(convexHullVolume({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), 0.0);
  // Coplanar, in a tilted plane, and collinear, and a single repeated point.
  std::vector<Vec3> plane, line, same;
  Random r(3);
  for (int i = 0; i < 50; ++i) {
    const double u = r.uniform(), v = r.uniform();
    plane.push_back(Vec3{1, 2, 3} + Vec3{1, 1, 0} * u + Vec3{0, 1, 1} * v);
    line.push_back(Vec3{1, 1, 1} * u);
    same.push_back({0.3, 0.3, 0.3});
  }
  for (const auto* set : {&plane, &line, &same}) {
    EXPECT_EQ(convexHullVolume(*set), 0.0);
    EXPECT_THROW(convexHull(*set), InvalidInput);
  }
  EXPECT_THROW(convexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), InvalidInput);
}

TEST(Hull, GrowingHullGivesTheVolumeOfAFreshHull) {
  // A batch's hull grown by a candidate's corners, many times from one build: each volume is
  // that of hulling every point anew, and no call changes what the next one sees.
  Random r(11);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vec3> fixed;
    for (int k = 0; k <= static_cast<int>(r.below(5)); ++k) {
      const auto c = cubeCorners({r.uniform(0, 0.4), r.uniform(0, 0.4), r.uniform(0, 0.1)}, r.uniform(0.02, 0.2));
      fixed.insert(fixed.end(), c.begin(), c.end());
    }
    fixed = convexHull(fixed).vertices;
    const GrowingHull grown(fixed, {{-2, -2, -2}, {3, 3, 3}});
    std::vector<std::vector<Vec3>> added;
    std::vector<double> first;
    for (int k = 0; k < 5; ++k) {
      const auto more = cubeCorners({r.uniform(-0.2, 0.8), r.uniform(-0.2, 0.8), r.uniform(0, 0.3)}, 0.05);
      std::vector<Vec3> all = fixed;
      all.insert(all.end(), more.begin(), more.end());
      const double fresh = convexHullVolume(all);
      first.push_back(grown.volumeWith(more));
      EXPECT_NEAR(first.back(), fresh, 1e-12 * fresh);
      added.push_back(more);
    }
    for (std::size_t k = 0; k < added.size(); ++k) EXPECT_EQ(grown.volumeWith(added[k]), first[k]);
  }
}

TEST(Hull, GrowingHullHullsAnewWhatItCannotGrow) {
  const auto cube = cubeCorners();
  const GrowingHull grown(cube, {{-1, -1, -1}, {2, 2, 2}});
  // Out of its domain: the points are hulled anew, as convexHullVolume would.
  const std::vector<Vec3> far{{5, 0.5, 0.5}};
  std::vector<Vec3> all = cube;
  all.push_back(far[0]);
  EXPECT_EQ(grown.volumeWith(far), convexHullVolume(all));
  EXPECT_NEAR(grown.volumeWith({{1.5, 0.5, 0.5}}), 1 + 1.0 / 6, 1e-12);
  // Flat fixed points: a single box's corners on top make the volume.
  const std::vector<Vec3> square{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_NEAR(GrowingHull(square, {{-1, -1, -1}, {2, 2, 2}}).volumeWith({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}}),
              1.0, 1e-12);
  EXPECT_THROW(GrowingHull(cube, {{0.5, 0, 0}, {2, 2, 2}}), InvalidInput);
}

TEST(Hull, DuplicatesAreHarmless) {
  std::vector<Vec3> c;
  for (int k = 0; k < 3; ++k)
    for (const Vec3& p : cubeCorners()) c.push_back(p);
  EXPECT_NEAR(convexHullVolume(c), 1.0, 1e-12);
  const ConvexHull hull = convexHull(c);
  EXPECT_EQ(hull.vertices.size(), 8u);
  expectValidHull(hull, c, 1.0);
}

// A rotated, shifted 4x4x4 grid: every face holds 16 coplanar points and every edge 4 collinear
// ones, none exactly so after rounding. The hull is still the 8 corners.
TEST(Hull, RotatedGridHasOnlyItsCorners) {
  const Quat q = normalizedQuat(Quat::fromAxisAngle({0.3, -0.5, 0.8}, 0.7));
  std::vector<Vec3> pts;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) pts.push_back(Vec3{10, -3, 7} + q.rotate(Vec3{1.0 * i, 1.0 * j, 1.0 * k} * 0.1));
  EXPECT_NEAR(convexHullVolume(pts), 0.027, 1e-12);
  const ConvexHull hull = convexHull(pts);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  expectValidHull(hull, pts, 0.027);
}

// Box corners as positional conformity passes them: two stacked boxes share a plane of corners.
TEST(Hull, StackedBoxCorners) {
  std::vector<Vec3> pts = cubeCorners({0, 0, 0});
  for (const Vec3& p : cubeCorners({0, 0, 1})) pts.push_back(p);
  EXPECT_NEAR(convexHullVolume(pts), 2.0, 1e-12);
  const ConvexHull hull = convexHull(pts);
  EXPECT_EQ(hull.vertices.size(), 8u);
  expectValidHull(hull, pts, 2.0);
}

TEST(Hull, NonFiniteThrows) {
  auto c = cubeCorners();
  c.push_back({NAN, 0, 0});
  EXPECT_THROW(convexHullVolume(c), InvalidInput);
  EXPECT_THROW(convexHull(c), InvalidInput);
  EXPECT_THROW(convexHullArea2D({{0, 0}, {1, 0}, {INFINITY, 1}}), InvalidInput);
}

TEST(Hull, Area2D) {
  EXPECT_NEAR(convexHullArea2D({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, 0}, {1, 1}}), 1.0, 1e-15);
  EXPECT_NEAR(convexHullArea2D({{0, 0}, {2, 0}, {0, 2}}), 2.0, 1e-15);
  EXPECT_EQ(convexHullArea2D({{0, 0}, {1, 1}, {2, 2}, {3, 3}}), 0.0);
  EXPECT_EQ(convexHullArea2D({{0, 0}, {1, 1}}), 0.0);
  EXPECT_EQ(convexHullArea2D({}), 0.0);
  // A regular hexagon of circumradius 1.
  std::vector<std::array<double, 2>> hex;
  for (int i = 0; i < 6; ++i) hex.push_back({std::cos(i * M_PI / 3), std::sin(i * M_PI / 3)});
  EXPECT_NEAR(convexHullArea2D(hex), 1.5 * std::sqrt(3.0), 1e-12);
}

// Two footprints overlap only where they share area: side by side or corner to corner they do not.
TEST(Hull, ConvexPolygonsOverlap2D) {
  const std::vector<std::array<double, 2>> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(convexPolygonsOverlap2D(square, {{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}}));
  EXPECT_TRUE(convexPolygonsOverlap2D(square, {{0.4, 0.4}, {0.6, 0.4}, {0.6, 0.6}}));  // inside it
  EXPECT_FALSE(convexPolygonsOverlap2D(square, {{1, 0}, {2, 0}, {2, 1}, {1, 1}}));     // edge to edge
  EXPECT_FALSE(convexPolygonsOverlap2D(square, {{1, 1}, {2, 1}, {2, 2}, {1, 2}}));     // corner to corner
  // A diamond whose bounds overlap the square's but whose sides keep it off: only an axis of
  // the diamond separates them.
  EXPECT_FALSE(convexPolygonsOverlap2D(square, {{1.6, 0.9}, {2.3, 1.6}, {1.6, 2.3}, {0.9, 1.6}}));
  EXPECT_TRUE(convexPolygonsOverlap2D(square, {{1.3, 0.6}, {2.0, 1.3}, {1.3, 2.0}, {0.6, 1.3}}));
}

TEST(Hull2D, ContainsIsExactForGridPoints) {
  // A narrow triangle that sixteen probing directions (the old support test) could not separate
  // from the centre, though the centre lies outside it.
  EXPECT_FALSE(convexHullContains2D({{2, 1}, {-1, -1}, {2, 0}}, {0, 0}));
  EXPECT_TRUE(convexHullContains2D({{2, 1}, {-1, -1}, {-2, 1}}, {0, 0}));
  EXPECT_TRUE(convexHullContains2D({{-1, 0}, {1, 0}, {1, 1}}, {0, 0})) << "on an edge";
  EXPECT_TRUE(convexHullContains2D({{-2, 0}, {1, 0}, {2, 0}}, {0, 0})) << "on a segment of collinear points";
  EXPECT_FALSE(convexHullContains2D({{1, 0}, {2, 0}}, {0, 0})) << "on the segment's line, beyond it";
  EXPECT_FALSE(convexHullContains2D({{0, 1}, {1, 1}}, {0, 0}));
  EXPECT_TRUE(convexHullContains2D({{0, 0}}, {0, 0}));
  EXPECT_FALSE(convexHullContains2D({{1, 1}}, {0, 0}));
  EXPECT_FALSE(convexHullContains2D({}, {0, 0}));
}

TEST(Hull2D, CounterClockwiseWithoutDuplicatesOrCollinearPoints) {
  const auto hull = convexHull2D({{1, 1}, {0, 0}, {1, 0}, {0.5, 0}, {0, 1}, {0.5, 0.5}, {0, 0}});
  ASSERT_EQ(hull.size(), 4u);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto &a = hull[i], &b = hull[(i + 1) % 4], &c = hull[(i + 2) % 4];
    EXPECT_GT((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]), 0) << "left turn at " << i;
  }
  EXPECT_LT(convexHull2D({{0, 0}, {1, 1}, {2, 2}}).size(), 3u) << "a line spans no area";
  EXPECT_THROW(convexHull2D({{0, 0}, {NAN, 1}, {1, 0}}), InvalidInput);
}

}  // namespace
}  // namespace clutter
