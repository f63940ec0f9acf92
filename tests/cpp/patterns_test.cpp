#include "clutter/patterns.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "clutter/errors.h"
#include "clutter/random.h"
#include "hull.h"

namespace clutter {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The square [-1, 1]^2 at height 0, optionally with a square hole [-h, h]^2.
RegionShape square(double hole = 0) {
  RegionShape r;
  r.loops.push_back({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
  if (hole > 0) r.loops.push_back({{-hole, -hole}, {-hole, hole}, {hole, hole}, {hole, -hole}});
  return r;
}

Quat yawFace(double yawDegrees, int face = 0) {
  return Quat::fromAxisAngle({0, 0, 1}, yawDegrees * kDeg) * dieFaceRotation(face);
}

OrientedBox box(Vec3 centre, Vec3 half = {0.2, 0.2, 0.1}, Quat q = {}) { return {centre, q, half}; }

TEST(PatternsFitness, IsTheWeightedMean) {
  PatternScores s;
  s.containment = 0.5, s.positional = 0.2, s.defaultOrientation = 1, s.orientationConformity = 0.0,
  s.boundaryAlignment = 0.4, s.disruption = 0.9, s.attractor = 0.3, s.facing = 0.7;
  PatternWeights w;
  w.containment = 1, w.positional = 2, w.defaultOrientation = 0, w.orientationConformity = 1, w.boundaryAlignment = 0.5,
  w.disruption = 3, w.attractor = 1, w.facing = 0.5;
  const double expected = (1 * 0.5 + 2 * 0.2 + 0 * 1 + 1 * 0.0 + 0.5 * 0.4 + 3 * 0.9 + 1 * 0.3 + 0.5 * 0.7) / 9.0;
  EXPECT_NEAR(weightedFitness(s, w), expected, 1e-15);
  const PatternWeights zero{0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(weightedFitness(s, zero), 1.0);
  PatternWeights onlyOne = zero;
  onlyOne.facing = 4;
  EXPECT_NEAR(weightedFitness(s, onlyOne), 0.7, 1e-15);
  PatternWeights bad = w;
  bad.disruption = -1;
  EXPECT_THROW(weightedFitness(s, bad), InvalidInput);
  bad.disruption = NAN;
  EXPECT_THROW(weightedFitness(s, bad), InvalidInput);
}

TEST(PatternsContainment, InsideOutsideAndHalfOver) {
  const RegionShape r = square();
  EXPECT_EQ(patterns::containment(box({0, 0, 0.1}), r), 1.0);
  EXPECT_EQ(patterns::containment(box({0.5, 0.5, 0.1}, {0.2, 0.2, 0.1}, yawFace(37)), r), 1.0);
  EXPECT_EQ(patterns::containment(box({5, 5, 0.1}), r), 0.0);
  EXPECT_DOUBLE_EQ(patterns::containment(box({1, 0, 0.1}), r), 0.5);
  // Standing on its end or leaning about X leaves the footprint symmetric about the edge.
  EXPECT_DOUBLE_EQ(patterns::containment(box({1, 0, 0.1}, {0.2, 0.2, 0.1}, yawFace(0, 4)), r), 0.5);
  EXPECT_DOUBLE_EQ(patterns::containment(box({1, 0, 0.1}, {0.2, 0.2, 0.1}, Quat::fromAxisAngle({1, 0, 0}, 0.5)), r),
                   0.5);
  EXPECT_EQ(patterns::containment(box({0, 0, 0.1}), square(0.5)), 0.0);  // over the hole
  double previous = 1.1;
  for (double x = 0.825; x < 1.2; x += 0.05) {  // each step moves one column of samples out
    const double c = patterns::containment(box({x, 0, 0.1}), r);
    EXPECT_LT(c, previous) << x;
    previous = c;
  }
}

// The footprint of a tumbled box, clipped against x <= cut by hand, matches the sampled fraction.
TEST(PatternsContainment, TumbledBoxMatchesTheClippedFootprintArea) {
  const Quat q = normalizedQuat(Quat::fromAxisAngle({1, 2, 3}, 0.9) * Quat::fromAxisAngle({0, 1, 0}, 0.4));
  const OrientedBox b = box({0, 0, 0}, {0.3, 0.2, 0.1}, q);
  std::vector<std::array<double, 2>> footprint;
  for (const Vec3& c : b.corners()) footprint.push_back({c.x, c.y});
  const double area = convexHullArea2D(footprint);
  for (double cut : {-0.3, -0.1, 0.0, 0.15, 0.3}) {
    RegionShape r;
    r.loops.push_back({{-10, -10}, {cut, -10}, {cut, 10}, {-10, 10}});
    // The clipped footprint is the hull of the corners left of the cut and the crossings of the
    // line x = cut by segments between corners (all inside the convex footprint; its own edges'
    // crossings are among them).
    std::vector<std::array<double, 2>> kept;
    for (const auto& p : footprint)
      if (p[0] <= cut) kept.push_back(p);
    for (const auto& p : footprint)
      for (const auto& o : footprint)
        if ((p[0] - cut) * (o[0] - cut) < 0) kept.push_back({cut, p[1] + (cut - p[0]) / (o[0] - p[0]) * (o[1] - p[1])});
    const double expected = convexHullArea2D(kept) / area;
    EXPECT_NEAR(patterns::containment(b, r), expected, 0.04) << cut;
  }
}

TEST(PatternsPositional, BatchHullGivesTheSameScoreAsAllCorners) {
  // The hull kept for a batch is the hull of its boxes' corners: scoring a box against it must
  // equal the score from every corner.
  Random random(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<OrientedBox> batch;
    std::vector<Vec3> corners;
    double volume = 0;
    for (std::size_t k = 0; k <= random.below(6); ++k) {
      batch.push_back(box({random.uniform(0, 0.5), random.uniform(0, 0.5), random.uniform(0, 0.2)},
                          {random.uniform(0.05, 0.3), random.uniform(0.05, 0.3), random.uniform(0.01, 0.1)},
                          yawFace(random.uniform(0, 360), static_cast<int>(random.below(6)))));
      for (const Vec3& c : batch.back().corners()) corners.push_back(c);
      volume += batch.back().volume();
    }
    const OrientedBox candidate = box({random.uniform(0, 0.5), random.uniform(0, 0.5), 0.1}, {0.2, 0.1, 0.05});
    for (const Vec3& c : candidate.corners()) corners.push_back(c);
    const double expected = std::min(1.0, (volume + candidate.volume()) / convexHullVolume(corners));
    const patterns::BatchHull hull = patterns::batchHull(batch);
    EXPECT_LE(hull.vertices.size(), 8 * batch.size());
    ASSERT_TRUE(hull.grown) << "the batch's hull is built once, for its candidates to grow";
    EXPECT_NEAR(patterns::positionalConformity(candidate, hull), expected, 1e-9);
  }
}

TEST(PatternsPositional, PilesBeatScatter) {
  const OrientedBox a = box({0, 0, 0.1});
  EXPECT_EQ(patterns::positionalConformity(a, std::vector<OrientedBox>{}), 1.0);
  EXPECT_NEAR(patterns::positionalConformity(box({0, 0, 0.3}), {a}), 1.0, 1e-12);  // a neat stack
  EXPECT_NEAR(patterns::positionalConformity(a, {a}), 1.0, 1e-12);                 // overlap clamps
  const double apart = patterns::positionalConformity(box({1, 0, 0.1}), {a});
  EXPECT_NEAR(apart, 2 * 0.032 / (1.4 * 0.4 * 0.2), 1e-9);
  const double pile = patterns::positionalConformity(box({0.1, 0.05, 0.3}, {0.2, 0.2, 0.1}, yawFace(20)), {a});
  EXPECT_GT(pile, apart);
  EXPECT_LT(pile, 1.0);
  EXPECT_LT(patterns::positionalConformity(box({100, 0, 0.1}), {a}), 0.01);
  double previous = 1.1;
  for (double x = 0.4; x < 3; x += 0.4) {
    const double p = patterns::positionalConformity(box({x, 0, 0.1}), {a, box({0, 0.4, 0.1})});
    EXPECT_LT(p, previous);
    previous = p;
  }
}

TEST(PatternsDefaultOrientation, UprightSidewaysUpsideDown) {
  EXPECT_EQ(patterns::defaultOrientation(Quat{}), 1.0);
  EXPECT_NEAR(patterns::defaultOrientation(yawFace(123)), 1.0, 1e-12);  // yaw does not matter
  EXPECT_NEAR(patterns::defaultOrientation(dieFaceRotation(1)), 0.0, 1e-12);
  for (int face = 2; face < 6; ++face) EXPECT_NEAR(patterns::defaultOrientation(dieFaceRotation(face)), 0.5, 1e-12);
  double previous = 1.1;
  for (double tilt = 0; tilt <= 180; tilt += 15) {
    const double s = patterns::defaultOrientation(Quat::fromAxisAngle({1, 1, 0}, tilt * kDeg));
    EXPECT_LT(s, previous);
    EXPECT_NEAR(s, 0.5 * (1 + std::cos(tilt * kDeg)), 1e-12);
    previous = s;
  }
}

TEST(PatternsOrientationConformity, HalfTurnsMatchAndQuarterTurnsDoNot) {
  EXPECT_EQ(patterns::orientationConformity(yawFace(13), std::vector<Quat>{}), 1.0);
  const std::vector<Quat> batch{yawFace(10)};
  EXPECT_NEAR(patterns::orientationConformity(yawFace(10), batch), 1.0, 1e-12);
  EXPECT_NEAR(patterns::orientationConformity(yawFace(190), batch), 1.0, 1e-12);
  EXPECT_NEAR(patterns::orientationConformity(yawFace(-170), batch), 1.0, 1e-12);
  EXPECT_NEAR(patterns::orientationConformity(yawFace(100), batch), 0.0, 1e-12);
  EXPECT_NEAR(patterns::orientationConformity(yawFace(55), batch), 0.5, 1e-12);
  EXPECT_NEAR(patterns::orientationConformity(yawFace(10, 1), batch), 0.0, 1e-12);  // upside down
  // On its side: the up axes half agree, which caps the score at one half.
  EXPECT_GT(patterns::orientationConformity(yawFace(10, 2), batch), 0.0);
  EXPECT_LE(patterns::orientationConformity(yawFace(10, 2), batch), 0.5);
  double previous = 1.1;
  for (double d = 0; d <= 90; d += 5) {
    const double s = patterns::orientationConformity(yawFace(10 + d), batch);
    EXPECT_LT(s, previous);
    previous = s;
  }
  // The same holds for items lying on another face.
  const std::vector<Quat> sideways{yawFace(10, 2), yawFace(10, 2)};
  EXPECT_NEAR(patterns::orientationConformity(yawFace(190, 2), sideways), 1.0, 1e-12);
  EXPECT_NEAR(patterns::orientationConformity(yawFace(100, 2), sideways), 0.0, 1e-12);
  for (int face = 0; face < 6; ++face)
    EXPECT_NEAR(patterns::orientationConformity(yawFace(100, face), {yawFace(10, face)}), 0.0, 1e-12) << face;
  // The circular mean: 0 and 20 degrees average to 10; 0 and 180 are the same modulo a half turn.
  EXPECT_NEAR(patterns::orientationConformity(yawFace(10), {yawFace(0), yawFace(20)}), 1.0, 1e-12);
  EXPECT_NEAR(patterns::orientationConformity(yawFace(0), {yawFace(0), yawFace(180)}), 1.0, 1e-12);
}

TEST(PatternsBoundaryAlignment, ParallelIsOneAndFortyFiveIsZero) {
  const RegionShape r = square();
  const Vec3 nearEdge{0.8, 0, 0.1};
  EXPECT_NEAR(patterns::boundaryAlignment(box(nearEdge), r), 1.0, 1e-12);
  EXPECT_NEAR(patterns::boundaryAlignment(box(nearEdge, {0.2, 0.2, 0.1}, yawFace(90)), r), 1.0, 1e-12);
  EXPECT_NEAR(patterns::boundaryAlignment(box(nearEdge, {0.2, 0.2, 0.1}, yawFace(45)), r), 0.0, 1e-12);
  EXPECT_NEAR(patterns::boundaryAlignment(box(nearEdge, {0.2, 0.2, 0.1}, yawFace(-22.5)), r), 0.5, 1e-12);
  EXPECT_NEAR(patterns::boundaryAlignment(box(nearEdge, {0.2, 0.2, 0.1}, yawFace(0, 3)), r), 1.0, 1e-12);
  double previous = 1.1;
  for (double yaw = 0; yaw <= 45; yaw += 5) {
    const double s = patterns::boundaryAlignment(box(nearEdge, {0.2, 0.2, 0.1}, yawFace(yaw)), r);
    EXPECT_NEAR(s, 1 - yaw / 45, 1e-9);
    EXPECT_LT(s, previous);
    previous = s;
  }
  // A slanted edge: the triangle's hypotenuse runs at 45 degrees, so a box turned 45 is aligned.
  RegionShape tri;
  tri.loops.push_back({{0, 0}, {2, 0}, {0, 2}});
  EXPECT_NEAR(patterns::boundaryAlignment(box({0.9, 0.9, 0}, {0.1, 0.1, 0.1}, yawFace(45)), tri), 1.0, 1e-9);
  EXPECT_NEAR(patterns::boundaryAlignment(box({0.9, 0.9, 0}, {0.1, 0.1, 0.1}), tri), 0.0, 1e-9);
  EXPECT_EQ(patterns::boundaryAlignment(box(nearEdge), RegionShape{}), 1.0);
}

TEST(PatternsDisruption, NothingMovedIsOne) {
  EXPECT_EQ(patterns::disruption({}, 0.2), 1.0);
  EXPECT_EQ(patterns::disruption({{0, 0}, {0, 0}}, 0.2), 1.0);
  EXPECT_NEAR(patterns::disruption({{0.2, 0}}, 0.2), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(patterns::disruption({{0.1, 0.25}, {0, 0.25}}, 0.2), std::exp(-1.0), 1e-15);
  EXPECT_LT(patterns::disruption({{100, 3}}, 0.2), 1e-100);
  EXPECT_EQ(patterns::disruption({{NAN, 0}}, 0.2), 0.0);
  double previous = 1.1;
  for (double t = 0; t < 1; t += 0.1) {
    const double s = patterns::disruption({{t, 0}}, 0.2);
    EXPECT_LT(s, previous);
    previous = s;
  }
  EXPECT_THROW(patterns::disruption({}, 0), InvalidInput);
  EXPECT_THROW(patterns::disruption({}, NAN), InvalidInput);
}

TEST(PatternsAttraction, HalvesEveryFalloffBeyondTheRadius) {
  EXPECT_EQ(patterns::attraction({5, 5, 5}, {}), 1.0);
  const Attractor point{{1, 0, 0}, 0, 0.5};
  const Attractor disc{{-2, 0, 0}, 0.5, 0.25};
  EXPECT_EQ(patterns::attraction({1, 0, 0}, {point}), 1.0);
  EXPECT_NEAR(patterns::attraction({1.5, 0, 0}, {point}), 0.5, 1e-15);
  EXPECT_NEAR(patterns::attraction({1, 1, 0}, {point}), 0.25, 1e-15);
  EXPECT_EQ(patterns::attraction({-2.3, 0.3, 0}, {disc}), 1.0);  // inside the radius
  EXPECT_NEAR(patterns::attraction({-2, 0.75, 0}, {disc}), 0.5, 1e-15);
  EXPECT_NEAR(patterns::attraction({-1.25, 0, 0}, {point, disc}), 0.5, 1e-15);  // the disc's, not the point's 0.5^4.5
  EXPECT_LT(patterns::attraction({100, 0, 0}, {point}), 1e-50);
  double previous = 1.1;
  for (double x = 1.1; x < 3; x += 0.2) {
    const double s = patterns::attraction({x, 0, 0}, {point});
    EXPECT_LT(s, previous);
    previous = s;
  }
  EXPECT_THROW(patterns::attraction({0, 0, 0}, {{{0, 0, 0}, 0, 0}}), InvalidInput);
  EXPECT_THROW(patterns::attraction({0, 0, 0}, {{{0, 0, 0}, -1, 1}}), InvalidInput);
  EXPECT_THROW(patterns::attraction({0, 0, 0}, {{{NAN, 0, 0}, 0, 1}}), InvalidInput);
}

TEST(PatternsFacing, AwayIsOneTowardsIsZero) {
  const Vec3 spine{1, 0, 0};
  EXPECT_EQ(patterns::facing(Quat{}, spine, std::nullopt), 1.0);
  EXPECT_NEAR(patterns::facing(Quat{}, spine, Vec3{1, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(patterns::facing(Quat{}, spine, Vec3{-1, 0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(patterns::facing(Quat{}, spine, Vec3{0, 1, 0}), 0.5, 1e-12);
  EXPECT_NEAR(patterns::facing(yawFace(90), spine, Vec3{0, 1, 0}), 1.0, 1e-12);
  // Tilting the spine up does not matter, only its horizontal heading.
  EXPECT_NEAR(patterns::facing(Quat::fromAxisAngle({0, 1, 0}, -1.0), spine, Vec3{1, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(patterns::facing(dieFaceRotation(2), spine, Vec3{1, 0, 0}), 0.5, 1e-12);  // spine straight up
  double previous = 1.1;
  for (double yaw = 0; yaw <= 180; yaw += 20) {
    const double s = patterns::facing(yawFace(yaw), spine, Vec3{1, 0, 0});
    EXPECT_LT(s, previous);
    previous = s;
  }
}

// Squared to what it rests on: oblong boxes by half turns (crossed is not squared), a square one
// by quarter turns.
TEST(PatternsAlignedWith, HalfTurnsForOblongBoxesQuarterTurnsForSquareOnes) {
  const auto turned = [](Vec3 half, double degrees) {
    return OrientedBox{{0, 0, 0}, Quat::fromAxisAngle(kWorldUp, degrees * M_PI / 180), half};
  };
  const Vec3 book{0.1, 0.07, 0.017}, pad{0.04, 0.04, 0.01};
  EXPECT_NEAR(patterns::alignedWith(turned(book, 10), turned(book, 10)), 1.0, 1e-9);
  EXPECT_NEAR(patterns::alignedWith(turned(book, 190), turned(book, 10)), 1.0, 1e-9);
  EXPECT_NEAR(patterns::alignedWith(turned(book, 100), turned(book, 10)), 0.0, 1e-9);
  EXPECT_NEAR(patterns::alignedWith(turned(book, 95), turned(book, 10)), 1.0 - 170.0 / 180.0, 1e-9);
  EXPECT_NEAR(patterns::alignedWith(turned(book, 55), turned(book, 10)), 0.5, 1e-9);
  EXPECT_NEAR(patterns::alignedWith(turned(pad, 100), turned(book, 10)), 1.0, 1e-9);
  EXPECT_NEAR(patterns::alignedWith(turned(pad, 32.5), turned(book, 10)), 0.5, 1e-9);
  // a book lying on its side (its long side still level) is judged by that side
  const OrientedBox onSide{{0, 0, 0}, Quat::fromAxisAngle({1, 0, 0}, M_PI / 2), book};
  EXPECT_NEAR(patterns::alignedWith(onSide, turned(book, 0)), 1.0, 1e-9);
}

}  // namespace
}  // namespace clutter
