#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "clutter/errors.h"
#include "clutter/mesh.h"
#include "shapes.h"

namespace clutter {
namespace {

TEST(Mesh, NewellAreaOfUnitSquareIsOne) {
  const PolygonMesh m = test::box({0, 0, 0}, {1, 1, 1});
  const Vec3 top = newellVector(m, 1);
  EXPECT_DOUBLE_EQ(0.5 * length(top), 1.0);
  EXPECT_GT(top.z, 0);
  EXPECT_LT(newellVector(m, 0).z, 0);
}

TEST(Mesh, NewellAreaOfConcavePentagon) {
  PolygonMesh m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 1, 0}, {0, 2, 0}};  // square less a notch
  test::addPolygon(m, {0, 1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(0.5 * length(newellVector(m, 0)), 3.0);
  std::vector<Triangle> tris;
  triangulatePolygon(m, 0, tris);
  ASSERT_EQ(tris.size(), 3u);
  double area = 0;
  for (const Triangle& t : tris) {
    const Vec3 n = cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]);
    EXPECT_GT(n.z, 0) << "ear clipping kept the winding";
    area += 0.5 * length(n);
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

// One polygon over all of `corners`, in order.
PolygonMesh outline(const std::vector<Vec3>& corners) {
  PolygonMesh m;
  m.vertices = corners;
  m.loopStart = {0};
  m.loopTotal = {static_cast<Index>(corners.size())};
  for (std::size_t i = 0; i < corners.size(); ++i) m.loops.push_back(static_cast<Index>(i));
  return m;
}

// A comb: `teeth` thin teeth along a spine; its corners turn in and out in turn.
std::vector<Vec3> comb(int teeth) {
  std::vector<Vec3> c{{0, -1, 0}};
  for (int i = 0; i < teeth; ++i) {
    const double x = i;
    c.insert(c.end(), {{x, 0, 0}, {x, 1, 0}, {x + 0.5, 1, 0}, {x + 0.5, 0, 0}});
  }
  c.insert(c.end(), {{teeth - 0.5, -1, 0}});
  std::reverse(c.begin(), c.end());  // counter-clockwise seen from above
  return c;
}

// Checks a triangulation of a simple polygon: n - 2 triangles, all wound as the polygon, whose
// areas add up to the polygon's (so none overlaps another or leaves the outline).
void expectExactCover(const PolygonMesh& m) {
  std::vector<Triangle> tris;
  triangulatePolygon(m, 0, tris);
  ASSERT_EQ(tris.size(), m.vertices.size() - 2);
  double area = 0;
  std::size_t flipped = 0;
  for (const Triangle& t : tris) {
    const double z = cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]).z;
    flipped += z < 0;
    area += 0.5 * z;
  }
  EXPECT_EQ(flipped, 0u);
  EXPECT_NEAR(area, 0.5 * length(newellVector(m, 0)), 1e-9 * area);
}

TEST(Mesh, EarClippingCoversA65536CornerCombExactly) {
  // 2 + 4 * 16383.5 corners would not be whole: 16383 teeth and 2 more corners make 65,534; two
  // extra spine corners make exactly 2^16, where 2 * count * count once overflowed 32 bits.
  std::vector<Vec3> c = comb(16383);
  c.insert(c.end() - 1, {{-0.5, 0, 0}, {-0.5, -1, 0}});  // a step at the spine's start
  ASSERT_EQ(c.size(), 65536u);
  expectExactCover(outline(c));
}

TEST(Mesh, EarClippingCoversAStarExactly) {
  std::vector<Vec3> c;
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, r = i % 2 ? 0.3 : 0.5;
    c.push_back({r * std::cos(a), r * std::sin(a), 0.75});
  }
  expectExactCover(outline(c));
}

TEST(Mesh, EarClippingCoversRandomStarShapedPolygonsExactly) {
  // Star-shaped about the origin with random radii, so simple, yet full of reflex corners, some
  // of them straight (equal radii in a row at even angles are not, so radii repeat on purpose).
  std::uint64_t state = 12345;
  auto next = [&] {
    return static_cast<double>((state = state * 6364136223846793005ull + 1442695040888963407ull) >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < 60; ++k) {
    const int n = 4 + static_cast<int>(next() * (k < 50 ? 200 : 5000));
    std::vector<Vec3> c;
    double r = 1;
    for (int i = 0; i < n; ++i) {
      if (next() < 0.7) r = 0.2 + next();
      const double a = 2 * M_PI * i / n;
      c.push_back({r * std::cos(a), r * std::sin(a), 0});
    }
    SCOPED_TRACE("polygon " + std::to_string(k) + " of " + std::to_string(n) + " corners");
    expectExactCover(outline(c));
  }
}

TEST(Mesh, EarClippingPollsTheContext) {
  Context cancelled;
  cancelled.cancel();
  std::vector<Triangle> tris;
  EXPECT_THROW(triangulatePolygon(outline(comb(5000)), 0, tris, &cancelled), Cancelled);
}

TEST(Mesh, WeldJoinsSplitVerticesWithinTolerance) {
  const std::vector<Vec3> v{{0, 0, 0}, {1, 0, 0}, {1e-9, 0, 0}, {1, 1e-9, 0}, {0.5, 0, 0}};
  const std::vector<Index> w = weldVertices(v, 1e-6);
  EXPECT_EQ(w, (std::vector<Index>{0, 1, 0, 1, 4}));
  EXPECT_EQ(weldVertices(v, 0.0), (std::vector<Index>{0, 1, 2, 3, 4}));
  const std::vector<Vec3> same{{3, 3, 3}, {1, 1, 1}, {3, 3, 3}};
  EXPECT_EQ(weldVertices(same, 0.0), (std::vector<Index>{0, 1, 0}));
}

TEST(Mesh, WeldAcrossCellBoundary) {
  // Two points straddling any grid line, closer than the tolerance.
  for (double x : {0.0, 0.3, 0.5, 1.0 - 1e-7, 2.0e-6, 1.999e-6}) {
    const std::vector<Vec3> v{{0, 0, 0}, {1, 1, 1}, {x, 0.25, 0.25}, {x + 0.9e-6, 0.25, 0.25}};
    const std::vector<Index> w = weldVertices(v, 1e-6);
    EXPECT_EQ(w[3], 2u) << "x=" << x;
  }
}

TEST(Mesh, EdgeStructureCountsBoundaryAndNonManifoldEdges) {
  PolygonMesh m;
  // Three quads sharing the edge (0,1): a non-manifold fin.
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, -1, 0}, {0, -1, 0}, {1, 0, 1}, {0, 0, 1}};
  test::addPolygon(m, {0, 1, 2, 3});
  test::addPolygon(m, {1, 0, 5, 4});
  test::addPolygon(m, {0, 1, 6, 7});
  const EdgeMesh e(m, 1e-6);
  EXPECT_EQ(e.halfEdgeCount(), 12u);
  EXPECT_EQ(e.edgeCount(), 10u);
  std::size_t boundary = 0, nonManifold = 0;
  for (std::size_t i = 0; i < e.edgeCount(); ++i) {
    boundary += e.edgeFaceCount(i) == 1;
    nonManifold += e.edgeFaceCount(i) >= 3;
  }
  EXPECT_EQ(boundary, 9u);
  EXPECT_EQ(nonManifold, 1u);
}

TEST(Mesh, ValidateNamesObjectAndProblem) {
  PolygonMesh m = test::box({0, 0, 0}, {1, 1, 1});
  m.loops[3] = 99;
  try {
    m.validate("Desk");
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("Desk"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("vertex 99"), std::string::npos);
  }
  PolygonMesh nan = test::box({0, 0, 0}, {1, 1, 1});
  nan.vertices[2].y = std::nan("");
  EXPECT_THROW(nan.validate("x"), InvalidInput);
  PolygonMesh empty;
  EXPECT_THROW(empty.validate("x"), InvalidInput);
  PolygonMesh two = test::box({0, 0, 0}, {1, 1, 1});
  two.loopTotal[0] = 2;
  EXPECT_THROW(two.validate("x"), InvalidInput);
}

}  // namespace
}  // namespace clutter
