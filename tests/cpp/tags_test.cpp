#include "clutter/tags.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "clutter/errors.h"
#include "shapes.h"

namespace clutter {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const ItemShape kShape{{0.1, 0.1, 0.1}, {}, {}};

Library library() {
  Library lib;
  const int s = lib.addClass(Library::kRoot, "stationery");
  lib.addItem(lib.addClass(s, "pens"), "biro", kShape);
  lib.addItem(lib.addClass(Library::kRoot, "food"), "apple", kShape);
  return lib;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "no exception";
}

TEST(Tags, CompositionSummingToOneIsKeptWithoutWarning) {
  const Library lib = library();
  std::vector<std::string> warnings;
  const auto r = resolveComposition({{"stationery/pens", 0.25}, {"food", 0.75}}, "desk", lib, warnings);
  EXPECT_EQ(r.nodes, (std::vector<int>{lib.find("stationery/pens"), lib.find("food")}));
  EXPECT_EQ(r.weights, (std::vector<double>{0.25, 0.75}));
  EXPECT_TRUE(warnings.empty());
  // Within the tolerance counts as summing to 1.
  resolveComposition({{"food", 1.0 + 1e-12}}, "desk", lib, warnings);
  EXPECT_TRUE(warnings.empty());
}

TEST(Tags, WeightsAreNormalisedWithAWarningNamingTheTag) {
  const Library lib = library();
  std::vector<std::string> warnings{"earlier"};
  const auto r =
      resolveComposition({{"stationery", 2}, {"food", 6}, {"stationery/pens/biro", 0}}, "kitchen table", lib, warnings);
  ASSERT_EQ(r.weights.size(), 3u);
  EXPECT_DOUBLE_EQ(r.weights[0], 0.25);
  EXPECT_DOUBLE_EQ(r.weights[1], 0.75);
  EXPECT_EQ(r.weights[2], 0.0);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], "earlier");
  EXPECT_NE(warnings[1].find("kitchen table"), std::string::npos) << warnings[1];
  EXPECT_NE(warnings[1].find("normalised"), std::string::npos) << warnings[1];
  EXPECT_NE(warnings[1].find("8"), std::string::npos) << warnings[1];
}

TEST(Tags, EmptyCompositionIsTheWholeLibrary) {
  const Library lib = library();
  std::vector<std::string> warnings;
  const auto r = resolveComposition({}, "shelf", lib, warnings);
  EXPECT_EQ(r.nodes, (std::vector<int>{Library::kRoot}));
  EXPECT_EQ(r.weights, (std::vector<double>{1.0}));
  EXPECT_TRUE(warnings.empty());
}

TEST(Tags, BadCompositionsThrowNamingTagAndPath) {
  const Library lib = library();
  std::vector<std::string> w;
  std::string m = messageOf([&] { resolveComposition({{"food", 0.5}, {"stationery/rulers", 0.5}}, "desk", lib, w); });
  EXPECT_NE(m.find("'stationery/rulers'"), std::string::npos) << m;
  EXPECT_NE(m.find("'desk'"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown"), std::string::npos) << m;
  for (double bad : {-0.5, kNaN, kInf}) {
    m = messageOf([&] { resolveComposition({{"food", bad}, {"stationery", 1}}, "desk", lib, w); });
    EXPECT_NE(m.find("'food'"), std::string::npos) << m;
    EXPECT_NE(m.find("'desk'"), std::string::npos) << m;
    EXPECT_NE(m.find("weight"), std::string::npos) << m;
  }
  m = messageOf([&] { resolveComposition({{"food", 0}, {"stationery", 0}}, "desk", lib, w); });
  EXPECT_NE(m.find("'desk'"), std::string::npos) << m;
  EXPECT_NE(m.find("0"), std::string::npos) << m;
  EXPECT_TRUE(w.empty());
}

TEST(Tags, TagForAndOverrideLookup) {
  TagSet tags;
  tags.defaultTag.attraction = 0.5;
  tags.objectTags["Desk"] = Tag{{{"stationery", 1}}, 2.0, 0.9};
  tags.regionOverrides.push_back({"Desk", 12, false, std::nullopt, 1.0});
  tags.regionOverrides.push_back({"Desk", 40, true, Composition{{"food", 1}}, 3.0});
  tags.regionOverrides.push_back({"Shelf", 12, true, std::nullopt, 0.5});
  EXPECT_EQ(&tags.tagFor("Desk"), &tags.objectTags["Desk"]);
  EXPECT_EQ(tags.tagFor("Desk").attraction, 2.0);
  EXPECT_EQ(&tags.tagFor("Sofa"), &tags.defaultTag);
  EXPECT_EQ(tags.overrideFor("Desk", 12), &tags.regionOverrides[0]);
  EXPECT_EQ(tags.overrideFor("Desk", 40), &tags.regionOverrides[1]);
  EXPECT_EQ(tags.overrideFor("Shelf", 12), &tags.regionOverrides[2]);
  EXPECT_EQ(tags.overrideFor("Shelf", 40), nullptr);
  EXPECT_EQ(tags.overrideFor("Sofa", 12), nullptr);
  std::vector<std::string> warnings;
  const Library lib = library();
  EXPECT_NO_THROW(tags.validate(&lib, warnings));
  EXPECT_TRUE(warnings.empty());
}

TEST(Tags, ValidateChecksEveryTagAndOverride) {
  const Library lib = library();
  auto invalid = [&](const TagSet& t, const char* a, const char* b) {
    std::vector<std::string> w;
    const std::string m = messageOf([&] { t.validate(&lib, w); });
    EXPECT_NE(m.find(a), std::string::npos) << m;
    EXPECT_NE(m.find(b), std::string::npos) << m;
  };
  TagSet t;
  t.defaultTag.neatness = 1.5;
  invalid(t, "default", "neatness");
  t.defaultTag.neatness = NAN;
  invalid(t, "default", "neatness");
  t = TagSet{};
  t.objectTags["Desk"].attraction = -1;
  invalid(t, "Desk", "attraction");
  t.objectTags["Desk"].attraction = INFINITY;
  invalid(t, "Desk", "attraction");
  t = TagSet{};
  t.objectTags["Desk"].composition = {{"nowhere", 1}};
  invalid(t, "Desk", "'nowhere'");
  t = TagSet{};
  t.regionOverrides.push_back({"Desk", 3, true, std::nullopt, -2});
  invalid(t, "Desk:3", "weight scale");
  t.regionOverrides[0].weightScale = NAN;
  invalid(t, "Desk:3", "weight scale");
  t.regionOverrides[0].weightScale = 1;
  t.regionOverrides[0].composition = Composition{{"food", -1}};
  invalid(t, "Desk:3", "'food'");
  // Normalisation warnings and duplicate overrides are reported, not fatal.
  t = TagSet{};
  t.objectTags["Desk"].composition = {{"food", 3}};
  t.regionOverrides.push_back({"Desk", 3, true, std::nullopt, 1});
  t.regionOverrides.push_back({"Desk", 3, false, std::nullopt, 1});
  std::vector<std::string> w;
  EXPECT_NO_THROW(t.validate(&lib, w));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("Desk"), std::string::npos);
  EXPECT_NE(w[1].find("more than once"), std::string::npos);
}

TEST(Tags, ValidateWithoutALibraryChecksNumbersButNotCompositions) {
  TagSet t;
  t.objectTags["Desk"].composition = {{"nowhere", 3}};
  std::vector<std::string> w;
  EXPECT_NO_THROW(t.validate(nullptr, w));
  EXPECT_TRUE(w.empty());
  t.objectTags["Desk"].attraction = -1;
  EXPECT_NE(messageOf([&] { t.validate(nullptr, w); }).find("attraction"), std::string::npos);
}

TEST(Tags, CompositionForPicksTheOverrideElseTheTagAndNeverWarns) {
  const Library lib = library();
  TagSet t;
  t.defaultTag.composition = {{"food", 2}};
  t.objectTags["Desk"].composition = {{"stationery", 1}};
  t.regionOverrides.push_back({"Desk", 4, true, Composition{{"stationery/pens", 3}}, 1.0});
  EXPECT_EQ(t.compositionFor("Desk", 4, lib).nodes, std::vector<int>{lib.find("stationery/pens")});
  EXPECT_EQ(t.compositionFor("Desk", 5, lib).nodes, std::vector<int>{lib.find("stationery")});
  const ResolvedComposition sofa = t.compositionFor("Sofa", 0, lib);
  EXPECT_EQ(sofa.nodes, std::vector<int>{lib.find("food")});
  EXPECT_EQ(sofa.weights, std::vector<double>{1.0});  // normalised, silently: validate warned
}

// Two equal tables, side by side: each has one top region of the same area.
std::vector<SceneObject> twoTables() {
  return {{"a", test::box({0, 0, 0}, {1, 1, 0.7}), 1.0}, {"b", test::box({3, 0, 0}, {4, 1, 0.7}), 1.0}};
}

const AnalysedRegion& topOf(const SceneAnalysis& a, const std::vector<SceneObject>& objects, const std::string& name) {
  for (const AnalysedRegion& r : a.regions)
    if (objects[r.region.objectIndex].name == name) return r;
  ADD_FAILURE() << "no kept region on " << name;
  return a.regions.front();
}

TEST(Tags, AttractionTwoDoublesARegionsWeightOnce) {
  const auto objects = twoTables();
  AnalysisSettings settings;
  SceneAnalysis a = analyseScene(objects, settings);
  ASSERT_EQ(a.regions.size(), 2u);
  EXPECT_EQ(topOf(a, objects, "a").score.weight, 1.0);
  TagSet tags;
  tags.objectTags["b"].attraction = 2.0;
  applyTags(a, objects, tags, settings.weighting);
  EXPECT_EQ(topOf(a, objects, "a").score.weight, 1.0);
  EXPECT_EQ(topOf(a, objects, "b").score.weight, 2.0);  // not 4: F_A reaches the weight once
}

TEST(Tags, AttractionZeroDropsAndTheRestAreWeighedAgain) {
  auto objects = twoTables();
  objects[1].mesh = test::box({3, 0, 0}, {5, 1, 0.7});  // b twice as large, so the largest
  AnalysisSettings settings;
  SceneAnalysis a = analyseScene(objects, settings);
  EXPECT_DOUBLE_EQ(topOf(a, objects, "a").score.weight, 0.5);
  TagSet tags;
  tags.objectTags["b"].attraction = 0.0;
  applyTags(a, objects, tags, settings.weighting);
  ASSERT_EQ(a.regions.size(), 1u);
  EXPECT_EQ(topOf(a, objects, "a").score.weight, 1.0);  // a is now the largest kept
  // Exactly what an object attraction of 0 gives without tags.
  objects[1].attraction = 0.0;
  const SceneAnalysis direct = analyseScene(objects, settings);
  ASSERT_EQ(direct.dropped.size(), a.dropped.size());
  for (std::size_t i = 0; i < a.dropped.size(); ++i) {
    EXPECT_EQ(a.dropped[i].region.objectIndex, direct.dropped[i].region.objectIndex);
    EXPECT_EQ(a.dropped[i].region.firstPolygon, direct.dropped[i].region.firstPolygon);
    EXPECT_EQ(a.dropped[i].score.dropReason, direct.dropped[i].score.dropReason);
    EXPECT_FALSE(a.dropped[i].sampler);
  }
}

TEST(Tags, RegionOverridesScaleOrTurnOffAfterTheAttraction) {
  const auto objects = twoTables();
  AnalysisSettings settings;
  SceneAnalysis a = analyseScene(objects, settings);
  const Index topA = topOf(a, objects, "a").region.firstPolygon, topB = topOf(a, objects, "b").region.firstPolygon;
  TagSet tags;
  tags.objectTags["b"].attraction = 2.0;
  tags.regionOverrides.push_back({"b", topB, true, std::nullopt, 0.25});
  tags.regionOverrides.push_back({"a", topA, false, std::nullopt, 1.0});
  applyTags(a, objects, tags, settings.weighting);
  ASSERT_EQ(a.regions.size(), 1u);
  EXPECT_EQ(topOf(a, objects, "b").score.weight, 0.5);
  const auto off = std::find_if(a.dropped.begin(), a.dropped.end(), [&](const AnalysedRegion& r) {
    return r.region.objectIndex == 0 && r.region.firstPolygon == topA;
  });
  ASSERT_NE(off, a.dropped.end());
  EXPECT_EQ(off->score.dropReason, "turned off by a region override");
  EXPECT_EQ(off->score.weight, 0.0);
  EXPECT_TRUE(std::is_sorted(a.dropped.begin(), a.dropped.end(), [](const AnalysedRegion& x, const AnalysedRegion& y) {
    return std::make_pair(x.region.objectIndex, x.region.firstPolygon) <
           std::make_pair(y.region.objectIndex, y.region.firstPolygon);
  }));
}

}  // namespace
}  // namespace clutter
