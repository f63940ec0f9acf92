#include <gtest/gtest.h>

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
