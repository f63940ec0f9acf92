#include "clutter/library.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>

#include "clutter/errors.h"

namespace clutter {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const ItemShape kShape{{0.1, 0.2, 0.3}, {0, 0, 0.15}, {}};

ClassParams weighted(double w) {
  ClassParams p;
  p.edgeWeight = w;
  return p;
}

// Expects InvalidInput whose message contains every one of `parts`.
void expectInvalid(const std::function<void()>& f, std::initializer_list<const char*> parts) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    for (const char* part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

// The paper's figure 2 fragment: Stationery -> Writing Tool 0.2, Medium 0.7, Misc 0.1.
struct Stationery {
  Library lib;
  int stationery, writing, medium, misc;
  Stationery(bool explicitWeights) {
    stationery = lib.addClass(Library::kRoot, "stationery");
    writing = lib.addClass(stationery, "writing", explicitWeights ? weighted(0.2) : ClassParams{});
    medium = lib.addClass(stationery, "medium", explicitWeights ? weighted(0.7) : ClassParams{});
    misc = lib.addClass(stationery, "misc", explicitWeights ? weighted(0.1) : ClassParams{});
    // 1, 3 and 6 items, with a nested class under medium.
    lib.addItem(writing, "pen", kShape);
    const int paper = lib.addClass(medium, "paper");
    lib.addItem(paper, "a4", kShape);
    lib.addItem(paper, "a5", kShape);
    lib.addItem(medium, "notebook", kShape);
    for (int i = 0; i < 6; ++i) lib.addItem(misc, "thing" + std::to_string(i), kShape);
  }
  // The child of stationery an item falls under.
  int branchOf(int item) const {
    while (lib.parent(item) != stationery) item = lib.parent(item);
    return item;
  }
  std::map<int, double> frequencies(int draws, std::uint64_t seed) const {
    Random r(seed);
    std::map<int, double> f;
    for (int i = 0; i < draws; ++i) {
      const int item = lib.pickItem(stationery, r);
      EXPECT_TRUE(lib.isItem(item));
      f[branchOf(item)] += 1.0 / draws;
    }
    return f;
  }
};

TEST(Library, ExplicitEdgeWeightsSetFrequencies) {
  const Stationery s(true);
  EXPECT_DOUBLE_EQ(s.lib.edgeWeight(s.medium), 0.7);
  auto f = s.frequencies(10000, 1);
  EXPECT_NEAR(f[s.writing], 0.2, 0.02);
  EXPECT_NEAR(f[s.medium], 0.7, 0.02);
  EXPECT_NEAR(f[s.misc], 0.1, 0.02);
}

TEST(Library, WithoutWeightsFrequenciesFollowItemCounts) {
  const Stationery s(false);
  EXPECT_EQ(s.lib.itemCount(s.writing), 1u);
  EXPECT_EQ(s.lib.itemCount(s.medium), 3u);
  EXPECT_EQ(s.lib.itemCount(s.misc), 6u);
  EXPECT_EQ(s.lib.itemCount(s.stationery), 10u);
  EXPECT_EQ(s.lib.itemCount(Library::kRoot), 10u);
  EXPECT_DOUBLE_EQ(s.lib.edgeWeight(s.misc), 6.0);
  auto f = s.frequencies(10000, 2);
  EXPECT_NEAR(f[s.writing], 0.1, 0.02);
  EXPECT_NEAR(f[s.medium], 0.3, 0.02);
  EXPECT_NEAR(f[s.misc], 0.6, 0.02);
  // Inside medium the nested class holds two of its three items.
  Random r(3);
  const int paper = s.lib.find("stationery/medium/paper");
  int inPaper = 0;
  for (int i = 0; i < 3000; ++i) inPaper += s.lib.parent(s.lib.pickItem(s.medium, r)) == paper;
  EXPECT_NEAR(inPaper / 3000.0, 2.0 / 3.0, 0.03);
}

TEST(Library, ZeroEdgeWeightIsNeverDrawnAndSameSeedSameDraws) {
  Library lib;
  const int a = lib.addClass(Library::kRoot, "a", weighted(0));
  lib.addItem(a, "x", kShape);
  const int y = lib.addItem(Library::kRoot, "y", kShape);
  Random r(5);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(lib.pickItem(Library::kRoot, r), y);
  const Stationery s(false);
  Random r1(9), r2(9);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(s.lib.pickItem(s.stationery, r1), s.lib.pickItem(s.stationery, r2));
}

TEST(Library, EligibleFilterSkipsSubtrees) {
  const Stationery s(true);
  Random r(4);
  const int pen = s.lib.find("stationery/writing/pen");
  const int a5 = s.lib.find("stationery/medium/paper/a5");
  for (int i = 0; i < 300; ++i) {
    const int item = s.lib.pickItem(s.stationery, r, [&](int n) { return n == pen || n == a5; });
    EXPECT_TRUE(item == pen || item == a5);
  }
  // Only misc is eligible, though its edge weight is the smallest.
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(s.branchOf(s.lib.pickItem(s.stationery, r, [&](int n) { return s.branchOf(n) == s.misc; })), s.misc);
  EXPECT_EQ(s.lib.pickItem(s.stationery, r, [](int) { return false; }), -1);
  EXPECT_EQ(s.lib.pickItem(pen, r), pen);  // starting at an item
  EXPECT_EQ(s.lib.pickItem(pen, r, [](int) { return false; }), -1);
  Library empty;
  empty.addClass(Library::kRoot, "nothing");
  EXPECT_EQ(empty.pickItem(Library::kRoot, r), -1);
}

TEST(Library, FindAndPathRoundTrip) {
  const Stationery s(false);
  EXPECT_EQ(s.lib.find(""), Library::kRoot);
  EXPECT_EQ(s.lib.path(Library::kRoot), "");
  EXPECT_EQ(s.lib.parent(Library::kRoot), -1);
  EXPECT_EQ(s.lib.nodeCount(), 16u);
  for (int n = 0; n < static_cast<int>(s.lib.nodeCount()); ++n) EXPECT_EQ(s.lib.find(s.lib.path(n)), n);
  EXPECT_EQ(s.lib.path(s.lib.find("stationery/medium/paper/a4")), "stationery/medium/paper/a4");
  EXPECT_EQ(s.lib.name(s.medium), "medium");
  EXPECT_EQ(s.lib.children(s.stationery), (std::vector<int>{s.writing, s.medium, s.misc}));
  EXPECT_FALSE(s.lib.isItem(s.medium));
  EXPECT_TRUE(s.lib.isItem(s.lib.find("stationery/misc/thing3")));
  EXPECT_DOUBLE_EQ(s.lib.shape(s.lib.find("stationery/misc/thing3")).size.z, 0.3);
  for (const char* bad : {"nope", "stationery/nope", "stationery//medium", "/stationery", "stationery/", "medium"})
    EXPECT_EQ(s.lib.find(bad), -1) << bad;
  EXPECT_THROW(s.lib.shape(s.medium), InvalidInput);
  EXPECT_THROW(s.lib.path(99), InvalidInput);
  EXPECT_THROW(s.lib.resolve(-1), InvalidInput);
}

// Setters for each of the twelve inheritable fields, and a reader of the resolved value.
struct Field {
  const char* name;
  std::function<void(ClassParams&, double)> set;
  std::function<double(const ResolvedParams&)> get;
};
std::vector<Field> fields() {
  return {
      {"neatness", [](ClassParams& p, double v) { p.neatness = v; },
       [](const ResolvedParams& r) { return r.neatness; }},
      {"batchLikelihood", [](ClassParams& p, double v) { p.batchLikelihood = v; },
       [](const ResolvedParams& r) { return r.batchLikelihood; }},
      {"notionalScale", [](ClassParams& p, double v) { p.notionalScale = v; },
       [](const ResolvedParams& r) { return r.notionalScale; }},
      {"facingAxis", [](ClassParams& p, double v) { p.facingAxis = static_cast<int>(std::lround(v * 5)); },
       [](const ResolvedParams& r) { return r.facingAxis / 5.0; }},
      {"containment", [](ClassParams& p, double v) { p.patterns.containment = v; },
       [](const ResolvedParams& r) { return r.patterns.containment; }},
      {"positional", [](ClassParams& p, double v) { p.patterns.positional = v; },
       [](const ResolvedParams& r) { return r.patterns.positional; }},
      {"defaultOrientation", [](ClassParams& p, double v) { p.patterns.defaultOrientation = v; },
       [](const ResolvedParams& r) { return r.patterns.defaultOrientation; }},
      {"orientationConformity", [](ClassParams& p, double v) { p.patterns.orientationConformity = v; },
       [](const ResolvedParams& r) { return r.patterns.orientationConformity; }},
      {"boundaryAlignment", [](ClassParams& p, double v) { p.patterns.boundaryAlignment = v; },
       [](const ResolvedParams& r) { return r.patterns.boundaryAlignment; }},
      {"disruption", [](ClassParams& p, double v) { p.patterns.disruption = v; },
       [](const ResolvedParams& r) { return r.patterns.disruption; }},
      {"attractor", [](ClassParams& p, double v) { p.patterns.attractor = v; },
       [](const ResolvedParams& r) { return r.patterns.attractor; }},
      {"facing", [](ClassParams& p, double v) { p.patterns.facing = v; },
       [](const ResolvedParams& r) { return r.patterns.facing; }},
  };
}

TEST(Library, EveryParameterIsInheritedAndOverridden) {
  const ResolvedParams defaults;
  for (const Field& f : fields()) {
    // Values distinct from the defaults and each other, valid for every field (facing axis 2 and 3).
    ClassParams top, over;
    f.set(top, 0.4);
    f.set(over, 0.6);
    Library lib;
    const int a = lib.addClass(Library::kRoot, "a", top);
    const int inherits = lib.addClass(a, "inherits");
    const int overrides = lib.addClass(a, "overrides", over);
    const int deepItem = lib.addItem(lib.addClass(inherits, "deeper"), "item", kShape);
    const int overItem = lib.addItem(overrides, "item", kShape);
    EXPECT_EQ(f.get(lib.resolve(Library::kRoot)), f.get(defaults)) << f.name;
    EXPECT_NE(f.get(defaults), 0.4) << f.name;
    EXPECT_DOUBLE_EQ(f.get(lib.resolve(a)), 0.4) << f.name;
    EXPECT_DOUBLE_EQ(f.get(lib.resolve(inherits)), 0.4) << f.name;
    EXPECT_DOUBLE_EQ(f.get(lib.resolve(deepItem)), 0.4) << f.name;
    EXPECT_DOUBLE_EQ(f.get(lib.resolve(overrides)), 0.6) << f.name;
    EXPECT_DOUBLE_EQ(f.get(lib.resolve(overItem)), 0.6) << f.name;
    // Setting one field leaves every other at its default.
    for (const Field& g : fields()) {
      if (std::string(g.name) != f.name) {
        EXPECT_EQ(g.get(lib.resolve(overItem)), g.get(defaults)) << g.name;
      }
    }
  }
}

TEST(Library, BadNamesAndParents) {
  Library lib;
  const int a = lib.addClass(Library::kRoot, "stationery");
  const int pen = lib.addItem(a, "pen", kShape);
  const std::size_t before = lib.nodeCount();
  expectInvalid([&] { lib.addClass(a, ""); }, {"'stationery'", "empty"});
  expectInvalid([&] { lib.addClass(a, "a/b"); }, {"'stationery/a/b'", "'/'"});
  expectInvalid([&] { lib.addClass(a, "pen"); }, {"'stationery/pen'", "sibling"});
  expectInvalid([&] { lib.addItem(a, "pen", kShape); }, {"'stationery/pen'", "sibling"});
  expectInvalid([&] { lib.addClass(pen, "cap"); }, {"'stationery/pen/cap'", "item"});
  expectInvalid([&] { lib.addItem(pen, "cap", kShape); }, {"'stationery/pen/cap'", "item"});
  expectInvalid([&] { lib.addClass(42, "x"); }, {"42"});
  expectInvalid([&] { lib.addClass(-1, "x"); }, {"-1"});
  EXPECT_EQ(lib.nodeCount(), before);
  EXPECT_EQ(lib.itemCount(a), 1u);
  // The same name under another parent is fine.
  EXPECT_NO_THROW(lib.addClass(Library::kRoot, "pen"));
}

TEST(Library, BadShapes) {
  Library lib;
  const int a = lib.addClass(Library::kRoot, "books");
  for (const Vec3& size : {Vec3{0, 1, 1}, Vec3{1, -1, 1}, Vec3{1, 1, NAN}, Vec3{INFINITY, 1, 1}})
    expectInvalid([&] { lib.addItem(a, "novel", {size, {}, {}}); }, {"'books/novel'", "size"});
  expectInvalid([&] { lib.addItem(a, "novel", {{1, 1, 1}, {NAN, 0, 0}, {}}); }, {"'books/novel'", "centre offset"});
  expectInvalid(
      [&] {
        lib.addItem(a, "novel", {{1, 1, 1}, {}, {{0, 0, 0}, {0, INFINITY, 0}}});
      },
      {"'books/novel'", "hull point 1"});
  EXPECT_EQ(lib.nodeCount(), 2u);
  EXPECT_EQ(lib.itemCount(a), 0u);
}

TEST(Library, BadParameters) {
  Library lib;
  const int a = lib.addClass(Library::kRoot, "books");
  auto expectBad = [&](const ClassParams& p, const char* field) {
    expectInvalid([&] { lib.addClass(a, "shelf", p); }, {"'books/shelf'", field});
    expectInvalid([&] { lib.addItem(a, "novel", kShape, p); }, {"'books/novel'", field});
  };
  for (double v : {-1.0, kNaN, kInf}) {
    ClassParams p;
    p.edgeWeight = v;
    expectBad(p, "edge weight");
  }
  for (double v : {-0.1, 1.5, kNaN}) {
    ClassParams p;
    p.neatness = v;
    expectBad(p, "neatness");
    ClassParams q;
    q.batchLikelihood = v;
    expectBad(q, "batch likelihood");
  }
  for (double v : {0.0, -1.0, kNaN, kInf}) {
    ClassParams p;
    p.notionalScale = v;
    expectBad(p, "notional scale");
  }
  for (int v : {-1, 6}) {
    ClassParams p;
    p.facingAxis = v;
    expectBad(p, "facing axis");
  }
  const char* names[] = {"containment",        "positional", "default orientation", "orientation conformity",
                         "boundary alignment", "disruption", "attractor",           "facing"};
  const std::vector<Field> all = fields();
  for (std::size_t i = 0; i < 8; ++i)
    for (double v : {-1.0, kNaN, kInf}) {
      ClassParams p;
      all[i + 4].set(p, v);
      expectBad(p, names[i]);
    }
  EXPECT_EQ(lib.nodeCount(), 2u);
  // The ends of each range are accepted.
  ClassParams edges;
  edges.edgeWeight = 0, edges.neatness = 1, edges.batchLikelihood = 0, edges.facingAxis = 5;
  edges.patterns.facing = 0;
  EXPECT_NO_THROW(lib.addClass(a, "ok", edges));
}

}  // namespace
}  // namespace clutter

namespace clutter {
namespace {

TEST(Library, ScaleAndYawRangesAreCheckedNamingTheClassAndInherited) {
  auto range = [](double lo, double hi) { return std::optional<std::array<double, 2>>(std::array<double, 2>{lo, hi}); };
  auto withScale = [&](double lo, double hi) {
    ClassParams p;
    p.scaleRange = range(lo, hi);
    return p;
  };
  auto withYaw = [&](double lo, double hi) {
    ClassParams p;
    p.yawRange = range(lo, hi);
    return p;
  };
  Library lib;
  expectInvalid([&] { lib.addClass(Library::kRoot, "books", withScale(1.2, 0.8)); },
                {"'books'", "scale range", "low end must not exceed"});
  expectInvalid([&] { lib.addClass(Library::kRoot, "books", withScale(0, 1)); }, {"'books'", "both ends must be > 0"});
  expectInvalid([&] { lib.addClass(Library::kRoot, "books", withScale(0.5, kInf)); }, {"'books'", "finite"});
  expectInvalid([&] { lib.addClass(Library::kRoot, "books", withYaw(kNaN, 3)); }, {"'books'", "yaw range", "finite"});
  expectInvalid([&] { lib.addClass(Library::kRoot, "books", withYaw(-200, 170)); }, {"'books'", "at most 360 degrees"});
  const int books = lib.addClass(Library::kRoot, "books", withYaw(-30, 30));
  const int novel = lib.addItem(books, "novel", kShape, withScale(0.9, 1.1));
  const int atlas = lib.addItem(books, "atlas", kShape);
  EXPECT_EQ(*lib.resolve(novel).yawRange, (std::array<double, 2>{-30, 30}));
  EXPECT_EQ(*lib.resolve(novel).scaleRange, (std::array<double, 2>{0.9, 1.1}));
  EXPECT_FALSE(lib.resolve(atlas).scaleRange.has_value());
  EXPECT_FALSE(lib.resolve(Library::kRoot).yawRange.has_value());
  const int maps = lib.addClass(Library::kRoot, "maps", withYaw(720, 740));
  EXPECT_EQ(*lib.resolve(maps).yawRange, (std::array<double, 2>{0, 20})) << "a range is of headings: one turn";
}

}  // namespace
}  // namespace clutter
