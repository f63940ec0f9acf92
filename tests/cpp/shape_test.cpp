// measureShape: the collider, mass centre, flat tops and carrying that an item's mesh implies.
#include <gtest/gtest.h>

#include <cmath>

#include "clutter/pose.h"
#include "clutter/shape.h"
#include "items.h"

namespace clutter {
namespace {

using test::centred;

// measureShape of a mesh about its box centre, with its vertices as the hull; `withMesh` false
// gives only the hull (as for an item the add-on sends no triangles for).
ShapeFacts measure(const ItemMesh& raw, bool withMesh = true, Vec3* sizeOut = nullptr) {
  Vec3 size;
  const ItemMesh m = centred(raw, &size);
  if (sizeOut) *sizeOut = size;
  return measureShape(size, m.vertices, withMesh ? m.vertices : std::vector<Vec3>{},
                      withMesh ? m.triangles : std::vector<Triangle>{});
}

void expectNear(const Vec3& a, const Vec3& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

// A box of side s in X and Z (y half-depth d) with its +X+Z edge cut by a right triangle of
// legs a: hull points only, about the box centre.
std::vector<Vec3> cutBox(double s, double d, double a) {
  std::vector<Vec3> p;
  for (double y : {-d, d})
    for (const auto& [x, z] : std::vector<std::pair<double, double>>{
             {-s / 2, -s / 2}, {s / 2, -s / 2}, {s / 2, s / 2 - a}, {s / 2 - a, s / 2}, {-s / 2, s / 2}})
      p.push_back({x, y, z});
  return p;
}

TEST(ShapeMeshes, HelpersAreClosedAndOutward) {
  // The tests below rely on the meshes being what they say: check their signed volumes.
  EXPECT_NEAR(test::signedVolume(test::closedBox({0.1, 0.2, 0.3})), 0.006, 1e-12);
  EXPECT_NEAR(test::signedVolume(test::prism(32, 0.04, 0.1)), test::ngonArea(32, 0.04) * 0.1, 1e-12);
  EXPECT_NEAR(test::signedVolume(test::prism(32, 0.04, 0.1, 0)), test::ngonArea(32, 0.04) * 0.1, 1e-12);
  EXPECT_NEAR(test::signedVolume(test::prism(32, 0.04, 0.1, 1)), test::ngonArea(32, 0.04) * 0.1, 1e-12);
  EXPECT_NEAR(test::signedVolume(test::cup(32, 0.04, 0.1, 0.004)),
              test::ngonArea(32, 0.04) * 0.1 - test::ngonArea(32, 0.036) * 0.096, 1e-12);
}

// ------------------------------------------------------------------------------- classification

TEST(ShapeCollider, ABookFillsItsBoxAndIsABox) {
  const ShapeFacts f = measure(test::closedBox({0.15, 0.22, 0.03}));
  EXPECT_EQ(f.collider.kind, ColliderKind::Box);
  EXPECT_NEAR(f.hullFill, 1.0, 1e-9);
  EXPECT_FALSE(f.collider.mayLie);
  expectNear(f.collider.massCentre, {0, 0, 0}, 1e-12);
}

TEST(ShapeCollider, BoxFillThresholdDecidesBoxOrHull) {
  // Fill = 1 - a^2 / (2 s^2): just over kBoxFill stays a box, just under follows its hull.
  const double s = 0.1, d = 0.05;
  for (const auto& [fill, kind] :
       {std::pair{kBoxFill + 0.01, ColliderKind::Box}, std::pair{kBoxFill - 0.02, ColliderKind::Hull}}) {
    const double a = s * std::sqrt(2 * (1 - fill));
    const ShapeFacts f = measureShape({s, 2 * d, s}, cutBox(s, d, a), {}, {});
    EXPECT_NEAR(f.hullFill, fill, 1e-6);
    EXPECT_EQ(f.collider.kind, kind) << "fill " << fill;
  }
}

TEST(ShapeCollider, ARoundCanIsACylinderAboutItsAxis) {
  for (int axis = 0; axis < 3; ++axis) {
    const ShapeFacts f = measure(test::prism(32, 0.04, 0.1, axis));
    EXPECT_EQ(f.collider.kind, ColliderKind::Cylinder) << "axis " << axis;
    EXPECT_EQ(f.collider.axis, axis);
    EXPECT_NEAR(f.collider.radius, 0.04, 1e-9);
    EXPECT_FALSE(f.collider.mayLie) << "a can 1.25 times as long as wide rolls, it does not lie";
    expectNear(f.collider.massCentre, {0, 0, 0}, 1e-9);
  }
}

TEST(ShapeCollider, LongRoundItemsMayLieWhateverTheirCollider) {
  // A 12-gon rod 0.18 long and 8 mm wide: a cylinder that may lie.
  const ShapeFacts rod = measure(test::prism(12, 0.004, 0.18, 0));
  EXPECT_EQ(rod.collider.kind, ColliderKind::Cylinder);
  EXPECT_EQ(rod.collider.axis, 0);
  EXPECT_TRUE(rod.collider.mayLie);
  // Sharpened: still round (hull 0.88 of its cylinder), but its point is not as wide as its end,
  // so it follows its hull; it may lie all the same.
  const ShapeFacts pencil = measure(test::lathe({{0, 0}, {0.004, 0}, {0.004, 0.16}, {0, 0.18}}, 12, 0));
  EXPECT_EQ(pencil.collider.kind, ColliderKind::Hull);
  EXPECT_EQ(pencil.collider.axis, 0);
  EXPECT_TRUE(pencil.collider.mayLie);
  // At exactly 1.5 diameters a round item is long enough; just under, it is not.
  EXPECT_TRUE(measure(test::prism(32, 0.04, 0.1201)).collider.mayLie);
  EXPECT_FALSE(measure(test::prism(32, 0.04, 0.1199)).collider.mayLie);
}

TEST(ShapeCollider, AConeFootGlassFollowsItsHull) {
  const ShapeFacts f = measure(test::coneFootGlass(32, 0.024, 0.04, 0.16));
  EXPECT_EQ(f.collider.kind, ColliderKind::Hull);
  EXPECT_FALSE(f.collider.mayLie);
  EXPECT_LT(f.hullFill, kBoxFill);
}

TEST(ShapeCollider, AHexagonalPencilIsNotRound) {
  // A hexagon is 13% narrower across its flats than across its corners: not round (kRoundness).
  const ShapeFacts f = measure(test::prism(6, 0.004, 0.18, 0));
  EXPECT_EQ(f.collider.kind, ColliderKind::Hull);
  EXPECT_FALSE(f.collider.mayLie);
}

TEST(ShapeCollider, WithoutAHullAnItemIsABoxThatCarries) {
  const ShapeFacts f = measureShape({0.1, 0.1, 0.1}, {}, {}, {});
  EXPECT_EQ(f.collider.kind, ColliderKind::Box);
  for (bool c : f.carries) EXPECT_TRUE(c);
}

// ------------------------------------------------------------------------------- mass centre

TEST(ShapeMassCentre, AClosedLShapeHasItsMassAtItsVolumeCentre) {
  // A slab 0.2 x 0.05 x 0.02 with an upright 0.04 x 0.05 x 0.1 on its -X end (two closed boxes).
  ItemMesh l;
  test::addClosedBox(l, {0, 0, 0}, {0.2, 0.05, 0.02});
  test::addClosedBox(l, {0, 0, 0.02}, {0.04, 0.05, 0.12});
  Vec3 size;
  const ShapeFacts f = measure(l, true, &size);
  expectNear(size, {0.2, 0.05, 0.12}, 1e-12);
  // Volume centre (0.06, 0.025, 0.04) against the box centre (0.1, 0.025, 0.06).
  expectNear(f.collider.massCentre, {-0.04, 0, -0.02}, 1e-9);
  // Its hull alone (a pentagonal prism) puts the centre elsewhere: the mesh must win.
  const ShapeFacts hullOnly = measure(l, false);
  // Pentagon (0,0) (0.2,0) (0.2,0.02) (0.04,0.12) (0,0.12) in XZ, by the shoelace formula.
  const double px[5] = {0, 0.2, 0.2, 0.04, 0}, pz[5] = {0, 0, 0.02, 0.12, 0.12};
  double area = 0, cx = 0, cz = 0;
  for (int i = 0; i < 5; ++i) {
    const int j = (i + 1) % 5;
    const double c = px[i] * pz[j] - px[j] * pz[i];
    area += c / 2;
    cx += (px[i] + px[j]) * c / 6;
    cz += (pz[i] + pz[j]) * c / 6;
  }
  expectNear(hullOnly.collider.massCentre, {cx / area - 0.1, 0, cz / area - 0.06}, 1e-9);
  EXPECT_GT(std::fabs(hullOnly.collider.massCentre.x - f.collider.massCentre.x), 0.005);
}

TEST(ShapeMassCentre, ATumblersMassIsLowInIt) {
  // A closed thick cup: outer 32-gon r 0.04 h 0.1, walls and floor 4 mm.
  const double r = 0.04, h = 0.1, t = 0.004;
  const double ao = test::ngonArea(32, r), ai = test::ngonArea(32, r - t);
  const double volume = ao * h - ai * (h - t);
  const double z = (ao * h * h / 2 - ai * (h - t) * (h + t) / 2) / volume;
  const ShapeFacts f = measure(test::cup(32, r, h, t));
  expectNear(f.collider.massCentre, {0, 0, z - h / 2}, 1e-9);
  EXPECT_LT(f.collider.massCentre.z, -0.005);  // its floor: 7 mm below its middle
}

TEST(ShapeMassCentre, WithoutAClosedMeshItFallsBackToTheHullCentroid) {
  // A cut box (hull points only) whose mesh is a lone sheet: its top face, enclosing nothing.
  const double s = 0.1, d = 0.05, a = 0.05;
  const std::vector<Vec3> hull = cutBox(s, d, a);
  // The hull's centroid: the square less the corner triangle, in X and Z.
  const double cut = a * a / 2, off = -cut * (s / 2 - a / 3) / (s * s - cut);
  const ShapeFacts none = measureShape({s, 2 * d, s}, hull, {}, {});
  expectNear(none.collider.massCentre, {off, 0, off}, 1e-9);
  const std::vector<Vec3> sheet{{-s / 2, -d, s / 2}, {s / 2 - a, -d, s / 2}, {s / 2 - a, d, s / 2}, {-s / 2, d, s / 2}};
  const ShapeFacts open = measureShape({s, 2 * d, s}, hull, sheet, {{0, 1, 2}, {0, 2, 3}});
  expectNear(open.collider.massCentre, {off, 0, off}, 1e-9);
}

// ------------------------------------------------------------------------------- tops and carrying

TEST(ShapeTopCover, ABoxIsCoveredOnEverySide) {
  const ShapeFacts f = measure(test::closedBox({0.15, 0.22, 0.03}));
  for (int face = 0; face < 6; ++face) EXPECT_GT(f.topCover[static_cast<std::size_t>(face)], 0.95) << "face " << face;
}

TEST(ShapeTopCover, AnOpenCupHasNoTopButAFlatBottom) {
  // Zero-thickness walls: nothing at all faces up at its top.
  const ShapeFacts open = measure(test::lathe({{0, 0}, {0.04, 0}, {0.04, 0.07}}, 32));
  EXPECT_NEAR(open.topCover[0], 0.0, 1e-12);
  // Upside down its bottom is up: a 32-gon over its square, about pi / 4.
  EXPECT_NEAR(open.topCover[1], test::ngonArea(32, 0.04) / (0.08 * 0.08), 0.06);
  // On its side, a round wall is flat only along a line.
  for (int face = 2; face < 6; ++face) EXPECT_LT(open.topCover[static_cast<std::size_t>(face)], 0.3) << face;
  // A thick tumbler's rim is a thin ring.
  const ShapeFacts thick = measure(test::cup(32, 0.04, 0.07, 0.004));
  EXPECT_LT(thick.topCover[0], 0.25);
  EXPECT_GT(thick.topCover[1], 0.7);
}

TEST(ShapeBaseVertices, EachFaceKeepsTheVerticesOfTheSideItStandsOn) {
  const ShapeFacts f = measure(test::closedBox({0.15, 0.22, 0.03}));
  for (int face = 0; face < 6; ++face) {
    const auto& base = f.baseVertices[static_cast<std::size_t>(face)];
    EXPECT_EQ(base.size(), 4u) << "face " << face;  // a box's four corners there
    const int axis = face < 2 ? 2 : (face < 4 ? 0 : 1);
    for (const Vec3& v : base) EXPECT_LT((face % 2 == 0 ? 1.0 : -1.0) * v[axis], 0) << "face " << face;
  }
  // Without a mesh the judge's vertices are not known: none.
  EXPECT_TRUE(measure(test::closedBox({0.15, 0.22, 0.03}), false).baseVertices[0].empty());
}

TEST(ShapeCarries, ABookLyingFlatCarriesButNotOnItsEdge) {
  const ShapeFacts f = measure(test::closedBox({0.15, 0.22, 0.03}));
  EXPECT_TRUE(f.carries[0]);
  EXPECT_TRUE(f.carries[1]);
  for (int face = 2; face < 6; ++face) EXPECT_FALSE(f.carries[static_cast<std::size_t>(face)]) << "face " << face;
  // A cube is as tall as wide whichever side is up: every side carries.
  for (bool c : measure(test::closedBox({0.1, 0.1, 0.1})).carries) EXPECT_TRUE(c);
}

TEST(ShapeCarries, ACupCarriesNothingUprightOrUpsideDown) {
  for (const ItemMesh& cup : {test::cup(32, 0.04, 0.07, 0.004), test::lathe({{0, 0}, {0.04, 0}, {0.04, 0.07}}, 32)}) {
    const ShapeFacts f = measure(cup);
    for (int face = 0; face < 6; ++face) EXPECT_FALSE(f.carries[static_cast<std::size_t>(face)]) << "face " << face;
  }
  // Judged by its hull alone (no mesh), the same cup has a flat lid: the mesh is what tells.
  EXPECT_TRUE(measure(test::cup(32, 0.04, 0.07, 0.004), false).carries[0]);
}

TEST(ShapeCarries, AGlassCarriesNothing) {
  const ShapeFacts f = measure(test::coneFootGlass(32, 0.024, 0.04, 0.16));
  for (int face = 0; face < 6; ++face) EXPECT_FALSE(f.carries[static_cast<std::size_t>(face)]) << "face " << face;
}

TEST(ShapeCarries, AClosedCanCarriesOnlyWhenNoTallerThanWide) {
  EXPECT_TRUE(measure(test::prism(32, 0.04, 0.05)).carries[0]);
  EXPECT_TRUE(measure(test::prism(32, 0.04, 0.05)).carries[1]);
  EXPECT_FALSE(measure(test::prism(32, 0.04, 0.1)).carries[0]);
  EXPECT_FALSE(measure(test::prism(32, 0.04, 0.1)).carries[1]);
}

// ------------------------------------------------------------------------------- resting faces

TEST(ShapeRests, ABoardRestsFlatAndOnItsEdgeWithItsCentreHigh) {
  const ShapeFacts f = measure(test::closedBox({0.2, 0.2, 0.008}));
  const FaceRest& flat = f.rests[0];
  EXPECT_NEAR(flat.tilt, 0, 1e-9);
  EXPECT_NEAR(flat.inside, 0.1, 1e-9);
  EXPECT_NEAR(flat.height, 0.004, 1e-9);
  const FaceRest& edge = f.rests[2];  // +X up: on its 0.2 x 0.008 side
  EXPECT_NEAR(edge.tilt, 0, 1e-9);
  EXPECT_NEAR(edge.inside, 0.004, 1e-9);
  EXPECT_NEAR(edge.height, 0.1, 1e-9);
}

TEST(ShapeRests, AHexagonalPencilOnACornerRollsOntoAFlat) {
  // The prism's corners point along Y, its flats face Z: put down with a corner under it (+Y up),
  // it rolls a twelfth of a turn onto a flat; on a flat it stays.
  const ShapeFacts f = measure(test::prism(6, 0.004, 0.18, 0));
  EXPECT_NEAR(f.rests[0].tilt, 0, 1e-6);
  EXPECT_NEAR(f.rests[0].height, 0.004 * std::cos(M_PI / 6), 1e-6);
  EXPECT_NEAR(f.rests[0].inside, 0.002, 1e-6);  // half its flat's width
  EXPECT_NEAR(f.rests[4].tilt, M_PI / 6, 0.01);
  EXPECT_NEAR(f.rests[4].height, 0.004 * std::cos(M_PI / 6), 1e-5);
}

TEST(ShapeRests, WithoutAHullTheBoxRests) {
  const ShapeFacts f = measureShape({0.1, 0.2, 0.3}, {}, {}, {});
  EXPECT_NEAR(f.rests[0].inside, 0.05, 1e-9);
  EXPECT_NEAR(f.rests[0].height, 0.15, 1e-9);
  EXPECT_NEAR(f.rests[5].height, 0.1, 1e-9);
}

TEST(ShapeFaceUp, MapsTheLocalUpToItsDieFace) {
  EXPECT_EQ(faceUp({0, 0, 1}), 0);
  EXPECT_EQ(faceUp({0, 0, -1}), 1);
  EXPECT_EQ(faceUp({1, 0, 0}), 2);
  EXPECT_EQ(faceUp({-1, 0, 0}), 3);
  EXPECT_EQ(faceUp({0, 1, 0}), 4);
  EXPECT_EQ(faceUp({0, -1, 0}), 5);
  EXPECT_EQ(faceUp({0.3, -0.2, 0.9}), 0);  // the nearest axis wins
  EXPECT_EQ(faceUp({-0.7, 0.6, 0.1}), 3);
  // The inverse of dieFaceRotation: the face put up is the face read back, yawed or not.
  for (int face = 0; face < 6; ++face)
    for (double yaw : {0.0, 0.7, 2.5}) {
      const Quat r = Quat::fromAxisAngle(kWorldUp, yaw) * dieFaceRotation(face);
      EXPECT_EQ(faceUp(r.conjugate().rotate(kWorldUp)), face) << "face " << face << " yaw " << yaw;
    }
}

}  // namespace
}  // namespace clutter
