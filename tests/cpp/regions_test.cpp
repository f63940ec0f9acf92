#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "clutter/errors.h"
#include "clutter/regions.h"
#include "shapes.h"

namespace clutter {
namespace {

constexpr double kPhi = 10.0 * M_PI / 180.0;

std::vector<Region> regionsOf(const PolygonMesh& m, double phi = kPhi, double weld = 1e-6) {
  const EdgeMesh e(m, weld);
  return findRegions(m, e, 0, phi);
}

TEST(Regions, CubeTopIsOneRegionOfAreaOne) {
  const auto r = regionsOf(test::box({0, 0, 0}, {1, 1, 1}));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].firstPolygon, 1u);
  EXPECT_DOUBLE_EQ(r[0].area, 1.0);
  EXPECT_NEAR(r[0].normal.z, 1.0, 1e-12);
  EXPECT_NEAR(r[0].centroid.x, 0.5, 1e-12);
  EXPECT_NEAR(r[0].centroid.z, 1.0, 1e-12);
  EXPECT_NEAR(r[0].planeOffset, 1.0, 1e-12);
  ASSERT_EQ(r[0].boundaryLoops.size(), 1u);
  EXPECT_EQ(r[0].boundaryLoops[0].size(), 4u);
}

// A table whose legs meet the underside of the top (no faces on the leg tops), as modelled.
PolygonMesh table() {
  PolygonMesh m;
  test::addBox(m, {0, 0, 0.7}, {1.2, 0.6, 0.75});
  for (double x : {0.0, 1.15})
    for (double y : {0.0, 0.55}) {
      PolygonMesh leg = test::box({x, y, 0}, {x + 0.05, y + 0.05, 0.7});
      const Index base = static_cast<Index>(m.vertices.size());
      m.vertices.insert(m.vertices.end(), leg.vertices.begin(), leg.vertices.end());
      for (std::size_t p = 0; p < leg.polygonCount(); ++p) {
        if (p == 1) continue;  // the leg's top is hidden inside the tabletop
        m.loopStart.push_back(static_cast<Index>(m.loops.size()));
        m.loopTotal.push_back(4);
        for (Index i = 0; i < 4; ++i) m.loops.push_back(base + leg.corner(p, i));
      }
    }
  return m;
}

TEST(Regions, TableGivesOneTopRegion) {
  const auto r = regionsOf(table());
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].area, 0.72, 1e-12);
  EXPECT_NEAR(r[0].centroid.z, 0.75, 1e-12);
}

TEST(Regions, TabletopWithSplitVerticesIsOneRegion) {
  PolygonMesh top = test::grid(4, 1.0, 0.7, /*split=*/true);
  // Exported seams are rarely bit-identical: nudge every copy by far less than the tolerance.
  for (std::size_t i = 0; i < top.vertices.size(); ++i) top.vertices[i].x += 1e-9 * static_cast<double>(i % 3);
  const auto r = regionsOf(top);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].area, 1.0, 1e-6);
  ASSERT_EQ(r[0].boundaryLoops.size(), 1u);
  EXPECT_EQ(r[0].boundaryLoops[0].size(), 16u);
  // Without welding the 16 quads fall apart.
  EXPECT_EQ(regionsOf(top, kPhi, 0.0).size(), 16u);
}

TEST(Regions, MeshWithHoleHasOuterLoopThenHole) {
  PolygonMesh m = test::grid(3, 3.0, 0.0, false);
  // Drop the centre quad (index 4).
  PolygonMesh holed;
  holed.vertices = m.vertices;
  for (std::size_t p = 0; p < m.polygonCount(); ++p) {
    if (p == 4) continue;
    holed.loopStart.push_back(static_cast<Index>(holed.loops.size()));
    holed.loopTotal.push_back(4);
    for (Index i = 0; i < 4; ++i) holed.loops.push_back(m.corner(p, i));
  }
  const auto r = regionsOf(holed);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].area, 8.0, 1e-12);
  ASSERT_EQ(r[0].boundaryLoops.size(), 2u);
  EXPECT_EQ(r[0].boundaryLoops[0].size(), 12u);
  EXPECT_EQ(r[0].boundaryLoops[1].size(), 4u);
}

TEST(Regions, NonManifoldEdgeJoinsFlatFacesAndSkipsTheFin) {
  PolygonMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, -1, 0}, {0, -1, 0}, {1, 0, 1}, {0, 0, 1}};
  test::addPolygon(m, {0, 1, 2, 3});
  test::addPolygon(m, {1, 0, 5, 4});
  test::addPolygon(m, {0, 1, 6, 7});  // vertical fin on the same edge
  const auto r = regionsOf(m);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].polygons, (std::vector<Index>{0, 1}));
  EXPECT_NEAR(r[0].area, 2.0, 1e-12);
  ASSERT_EQ(r[0].boundaryLoops.size(), 1u);
  EXPECT_EQ(r[0].boundaryLoops[0].size(), 6u);
}

PolygonMesh tilted(double degrees) {
  const double a = degrees * M_PI / 180.0;
  PolygonMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, std::cos(a), std::sin(a)}, {0, std::cos(a), std::sin(a)}};
  test::addPolygon(m, {0, 1, 2, 3});
  return m;
}

TEST(Regions, PhiBoundaryJustInsideAndJustOutside) {
  EXPECT_EQ(regionsOf(tilted(9.999)).size(), 1u);
  EXPECT_EQ(regionsOf(tilted(10.001)).size(), 0u);
  EXPECT_EQ(regionsOf(tilted(44.99), 45.0 * M_PI / 180.0).size(), 1u);
  EXPECT_EQ(regionsOf(tilted(45.01), 45.0 * M_PI / 180.0).size(), 0u);
  EXPECT_THROW(regionsOf(tilted(0), 0.0), InvalidInput);
  EXPECT_THROW(regionsOf(tilted(0), M_PI / 2), InvalidInput);
}

// The regions of `m` are the same sets of polygons however its polygons and corners are ordered.
void expectOrderFree(const PolygonMesh& m) {
  const auto reference = regionsOf(m);
  auto asSets = [](const std::vector<Region>& rs, const std::vector<Index>& originalOf) {
    std::set<std::set<Index>> out;
    for (const Region& r : rs) {
      std::set<Index> s;
      for (Index p : r.polygons) s.insert(originalOf[p]);
      out.insert(s);
    }
    return out;
  };
  std::vector<Index> identity(m.polygonCount());
  for (Index i = 0; i < identity.size(); ++i) identity[i] = i;
  const auto expected = asSets(reference, identity);
  Random random(7);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Index> order = identity;
    for (std::size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[random.below(i + 1)]);
    PolygonMesh shuffled;
    shuffled.vertices = m.vertices;
    for (Index p : order) {
      shuffled.loopStart.push_back(static_cast<Index>(shuffled.loops.size()));
      shuffled.loopTotal.push_back(4);
      // Rotate the corners too, so that every fill starts somewhere else.
      for (Index i = 0; i < 4; ++i) shuffled.loops.push_back(m.corner(p, (i + trial) % 4));
    }
    const auto got = regionsOf(shuffled);
    EXPECT_EQ(asSets(got, order), expected) << "trial " << trial;
    double a = 0, b = 0;
    for (const Region& r : got) a += r.area;
    for (const Region& r : reference) b += r.area;
    EXPECT_NEAR(a, b, 1e-12);
  }
}

TEST(Regions, SameRegionsWhateverThePolygonOrder) {
  // A bumpy grid: some quads tilted past phi split the flat area into several regions.
  PolygonMesh m = test::grid(12, 1.0, 0.0, false);
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (v % 17 == 0 || v % 29 == 3) m.vertices[v].z += 0.05;
  ASSERT_GT(regionsOf(m).size(), 1u);
  expectOrderFree(m);
}

// ---- Soft and curved seats (issue 21, item 2) ----

// A seat pan 0.5 m square on a 20 x 20 grid that tilts back 9.5 degrees, as chair seats do, and
// is dished across (z rises 0.3 x² from its centre line, a radius of 1.7 m): it tilts 9.5 to 13
// degrees. Each vertex is raised by up to 0.5 mm, as a real export's tessellation is uneven, so
// faces near phi fall either side of it.
PolygonMesh dishedSeat() {
  PolygonMesh m = test::grid(20, 0.5, 0.0, false);
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    Vec3& p = m.vertices[v];
    const double x = p.x - 0.25;
    p.z =
        0.45 - std::tan(9.5 * M_PI / 180.0) * p.y + 0.3 * x * x + 0.0005 * static_cast<double>((v * 7919u) % 11) / 10.0;
  }
  return m;
}

TEST(Regions, ADishedSeatIsOneRegionNotCrumbs) {
  const PolygonMesh seat = dishedSeat();
  const auto r = regionsOf(seat);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].polygons.size(), seat.polygonCount());
  EXPECT_GT(r[0].area, 0.25);
  ASSERT_EQ(r[0].boundaryLoops.size(), 1u);
  EXPECT_EQ(r[0].boundaryLoops[0].size(), 80u);
  expectOrderFree(seat);
  // A phi above the rest tilt takes what it always took: every face within phi.
  EXPECT_EQ(regionsOf(seat, 30.0 * M_PI / 180.0).size(), 1u);
}

TEST(Regions, ACrownedSeatCushionIsOneRegionToItsEdges) {
  // A cushion 0.6 x 0.55 m on a 12 x 12 grid whose top crowns 4 cm: it tilts up to 15 degrees
  // beside its edges' middles, curving with a radius over 1 m.
  PolygonMesh m = test::grid(12, 1.0, 0.0, false);
  for (Vec3& p : m.vertices) {
    const double u = p.x, v = p.y;
    p = {0.6 * u, 0.55 * v, 0.56 + 0.04 * (1 - (2 * u - 1) * (2 * u - 1)) * (1 - (2 * v - 1) * (2 * v - 1))};
  }
  const auto r = regionsOf(m);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].polygons.size(), m.polygonCount());
}

TEST(Regions, ASlopeAloneOrBeyondACreaseIsNoPartOfARegion) {
  EXPECT_TRUE(regionsOf(tilted(15)).empty());  // gentle enough to hold things, but no surface
  // A board and, beyond a 15 degree crease on its edge y = 1, a ramp as gentle.
  PolygonMesh m;
  const double a = 15.0 * M_PI / 180.0;
  m.vertices = {
      {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 1 + std::cos(a), std::sin(a)}, {0, 1 + std::cos(a), std::sin(a)}};
  test::addPolygon(m, {0, 1, 2, 3});
  test::addPolygon(m, {3, 2, 4, 5});
  const auto r = regionsOf(m);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].polygons, std::vector<Index>{0});
}

TEST(Regions, ATableTopStopsAtItsRoundedEdge) {
  // A top 1 x 0.6 m whose long edges round down in 16 steps of 5.6 degrees over 1 cm: the
  // steps within phi were always part of it, the steeper ones bend too tightly for a seat.
  PolygonMesh m;
  const double radius = 0.01;
  const int steps = 16;
  auto add = [&](double y0, double z0, double y1, double z1) {
    const Index b = static_cast<Index>(m.vertices.size());
    m.vertices.push_back({0, y0, z0});
    m.vertices.push_back({1, y0, z0});
    m.vertices.push_back({1, y1, z1});
    m.vertices.push_back({0, y1, z1});
    test::addPolygon(m, {b, b + 1, b + 2, b + 3});
  };
  add(0, 0.75, 0.6, 0.75);
  for (int side : {-1, 1})
    for (int k = 0; k < steps; ++k) {
      const double a0 = M_PI / 2 * k / steps, a1 = M_PI / 2 * (k + 1) / steps;
      const double c = side > 0 ? 0.6 : 0.0;
      double y0 = c + side * radius * std::sin(a0), y1 = c + side * radius * std::sin(a1);
      const double z0 = 0.75 - radius * (1 - std::cos(a0)), z1 = 0.75 - radius * (1 - std::cos(a1));
      if (side < 0) std::swap(y0, y1);
      side > 0 ? add(y0, z0, y1, z1) : add(y0, z1, y1, z0);
    }
  const auto r = regionsOf(m);
  ASSERT_EQ(r.size(), 1u);
  // The top and the two steps each side within 10 degrees (2.8 and 8.4).
  EXPECT_EQ(r[0].polygons.size(), 5u);
}

TEST(Regions, SamplerIsUniformOverAnLShape) {
  // L of three unit squares: each square should get a third of the points.
  PolygonMesh m = test::grid(2, 2.0, 0.0, false);
  PolygonMesh l;
  l.vertices = m.vertices;
  for (std::size_t p = 0; p < 3; ++p) {
    l.loopStart.push_back(static_cast<Index>(l.loops.size()));
    l.loopTotal.push_back(4);
    for (Index i = 0; i < 4; ++i) l.loops.push_back(m.corner(p, i));
  }
  const auto r = regionsOf(l);
  ASSERT_EQ(r.size(), 1u);
  const RegionSampler sampler(l, r[0]);
  EXPECT_NEAR(sampler.area(), 3.0, 1e-12);
  Random random(1);
  int counts[4] = {0, 0, 0, 0};
  int upperHalfOfFirst = 0;
  const int n = 30000;
  for (int i = 0; i < n; ++i) {
    const Vec3 p = sampler.sample(random);
    ASSERT_EQ(p.z, 0.0);
    const int cell = (p.x >= 1) + 2 * (p.y >= 1);
    ++counts[cell];
    if (cell == 0 && p.x + p.y > 1) ++upperHalfOfFirst;  // across the quad's diagonal
  }
  EXPECT_EQ(counts[3], 0);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(counts[c] / double(n), 1.0 / 3, 0.015);
  EXPECT_NEAR(upperHalfOfFirst / double(counts[0]), 0.5, 0.03);
}

}  // namespace
}  // namespace clutter
