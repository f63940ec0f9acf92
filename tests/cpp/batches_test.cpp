#include "batches.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "clutter/errors.h"

namespace clutter {
namespace {

// Books (3 items of 0.001 m^3) and pens (2 items of 0.0001 m^3), both with batch likelihood `b`.
struct Fixture {
  Library lib;
  int books, pens;
  ResolvedComposition composition;
  explicit Fixture(double b, double booksWeight = 0.5) {
    ClassParams p;
    p.batchLikelihood = b;
    books = lib.addClass(Library::kRoot, "books", p);
    pens = lib.addClass(Library::kRoot, "pens", p);
    for (const char* n : {"novel", "atlas", "diary"}) lib.addItem(books, n, {{0.1, 0.1, 0.1}, {}, {}});
    for (const char* n : {"biro", "pencil"}) lib.addItem(pens, n, {{0.1, 0.01, 0.1}, {}, {}});
    composition = {{books, pens}, {booksWeight, 1 - booksWeight}};
  }
  int classOf(int item) const { return lib.parent(item); }
};

const std::function<bool(int)> kAll = [](int) { return true; };

TEST(Batches, LikelihoodZeroMakesEveryItemItsOwnBatch) {
  const Fixture f(0.0);
  Random r(1);
  const auto d = drawItems(f.composition, f.lib, 200, r, kAll);
  ASSERT_EQ(d.size(), 200u);
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(d[i].batch, static_cast<int>(i));
    EXPECT_TRUE(f.lib.isItem(d[i].item));
    EXPECT_EQ(f.classOf(d[i].item), d[i].classNode);
  }
}

TEST(Batches, LikelihoodOneMakesOneBatchFromOneClass) {
  const Fixture f(1.0);
  Random r(2);
  const auto d = drawItems(f.composition, f.lib, 100, r, kAll);
  ASSERT_EQ(d.size(), 100u);
  std::map<int, int> items;
  for (const Draw& x : d) {
    EXPECT_EQ(x.batch, 0);
    EXPECT_EQ(x.classNode, d[0].classNode);
    ++items[x.item];
  }
  EXPECT_GT(items.size(), 1u);  // the items still vary within the class
}

// The default composition is the root. A batch of items that carry is still of one kind (books
// with books, to pile), while one of items that carry nothing (pens, here) draws from the root;
// a composition class that is an item makes batches of that item.
TEST(Batches, ABatchOfCarriersFromTheRootIsOfOneKind) {
  Fixture f(0.8);
  ClassParams glass;
  glass.carries = false;
  const int glasses = f.lib.addClass(Library::kRoot, "glasses", glass);
  for (const char* n : {"tumbler", "flute"}) f.lib.addItem(glasses, n, {{0.08, 0.08, 0.1}, {}, {}});
  Random r(8);
  const auto d = drawItems({{Library::kRoot}, {1.0}}, f.lib, 4000, r, kAll);
  ASSERT_EQ(d.size(), 4000u);
  int afterBooks = 0, mixed = 0;
  for (std::size_t i = 1; i < d.size(); ++i) {
    EXPECT_EQ(d[i].classNode, Library::kRoot);
    if (d[i].batch != d[i - 1].batch) continue;
    const int before = f.classOf(d[i - 1].item);
    if (before != glasses) {
      ++afterBooks;
      EXPECT_EQ(f.classOf(d[i].item), before) << "draw " << i;
    } else {
      mixed += f.classOf(d[i].item) != glasses;
    }
  }
  EXPECT_GT(afterBooks, 1000);
  EXPECT_GT(mixed, 50);
  const int atlas = f.lib.find("books/atlas");
  for (const Draw& x : drawItems({{atlas}, {1.0}}, f.lib, 50, r, kAll)) EXPECT_EQ(x.item, atlas);
}

// A batch of a kind that piles (boxes, which carry) goes on as the same item half the time, else
// as any of its kind: of the books (3 items) after a book, 1/2 + 1/6 are that book, against a
// third for a pick from the kind alone. One batch here, of books or pens, from the root.
TEST(Batches, ABatchOfCarriersGoesOnAsTheSameItemHalfTheTime) {
  Fixture f(1.0);
  for (const std::uint64_t seed : {9, 10}) {
    Random r(seed);
    const auto d = drawItems({{Library::kRoot}, {1.0}}, f.lib, 6000, r, kAll);
    int same = 0;
    for (std::size_t i = 1; i < d.size(); ++i) same += d[i].item == d[i - 1].item;
    const double items = static_cast<double>(f.lib.children(f.classOf(d[0].item)).size());
    EXPECT_NEAR(static_cast<double>(same) / (d.size() - 1), 0.5 + 0.5 / items, 0.03) << "seed " << seed;
  }
}

// Sheets: a pad that carries others and a sticky note that carries nothing, beside glasses that
// carry nothing. A batch of sheets stays of sheets after the sticky note too, since its kind piles
// (before, the draw after a sticky note came from the root: a glass as often as a sheet), and
// carriersFirst puts each batch's pads first, so that what follows may go on them.
TEST(Batches, ABatchOfAKindThatPilesKeepsToItsKindWithItsCarriersFirst) {
  Library lib;
  ClassParams likely, none;
  likely.batchLikelihood = 0.8;
  none.carries = false;
  const int sheets = lib.addClass(Library::kRoot, "sheets", likely);
  const int pad = lib.addItem(sheets, "pad", {{0.2, 0.3, 0.01}, {}, {}});
  const int sticky = lib.addItem(sheets, "sticky", {{0.08, 0.08, 0.01}, {}, {}}, none);
  const int glasses = lib.addClass(Library::kRoot, "glasses", none);
  for (const char* n : {"tumbler", "flute"}) lib.addItem(glasses, n, {{0.08, 0.08, 0.1}, {}, {}}, likely);
  EXPECT_TRUE(piles(lib, sheets));
  EXPECT_FALSE(piles(lib, glasses));
  EXPECT_EQ(batchKind(lib, sticky, Library::kRoot), sheets);
  EXPECT_EQ(batchKind(lib, lib.find("glasses/flute"), Library::kRoot), Library::kRoot);
  Random r(11);
  std::vector<Draw> d = drawItems({{Library::kRoot}, {1.0}}, lib, 4000, r, kAll);
  ASSERT_EQ(d.size(), 4000u);
  const auto padsAfterSticky = [&] {
    int afterSticky = 0, pads = 0;
    for (std::size_t i = 1; i < d.size(); ++i)
      if (d[i].batch == d[i - 1].batch && d[i - 1].item == sticky) {
        ++afterSticky;
        pads += d[i].item == pad;
        EXPECT_EQ(lib.parent(d[i].item), sheets) << "draw " << i;
      }
    EXPECT_GT(afterSticky, 100);
    return pads;
  };
  EXPECT_GT(padsAfterSticky(), 100);
  const std::vector<Draw> drawn = d;
  carriersFirst(d, lib);
  EXPECT_EQ(padsAfterSticky(), 0);
  // Each batch keeps its items and its place.
  ASSERT_EQ(d.size(), drawn.size());
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(d[i].batch, drawn[i].batch);
  std::map<std::pair<int, int>, int> before, after;
  for (std::size_t i = 0; i < d.size(); ++i)
    ++before[{drawn[i].batch, drawn[i].item}], ++after[{d[i].batch, d[i].item}];
  EXPECT_EQ(before, after);
}

TEST(Batches, LikelihoodHalfGivesGeometricBatchesOfMeanTwo) {
  const Fixture f(0.5, 0.8);
  Random r(3);
  const std::size_t n = 20000;
  const auto d = drawItems(f.composition, f.lib, n, r, kAll);
  ASSERT_EQ(d.size(), n);
  const int batches = d.back().batch + 1;
  EXPECT_NEAR(static_cast<double>(n) / batches, 2.0, 0.1);
  // Batches number consecutively, share their class, and start with a class picked by weight.
  int books = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool starts = i == 0 || d[i].batch != d[i - 1].batch;
    if (starts) {
      EXPECT_EQ(d[i].batch, i == 0 ? 0 : d[i - 1].batch + 1);
      books += d[i].classNode == f.books;
    } else {
      EXPECT_EQ(d[i].classNode, d[i - 1].classNode);
    }
  }
  EXPECT_NEAR(static_cast<double>(books) / batches, 0.8, 0.02);
}

TEST(Batches, IneligibleItemsAreNeverDrawnAndEmptyClassesSkipped) {
  const Fixture f(0.3);
  Random r(4);
  const int biro = f.lib.find("pens/biro");
  const auto noBiro = drawItems(f.composition, f.lib, 500, r, [&](int i) { return i != biro; });
  ASSERT_EQ(noBiro.size(), 500u);
  for (const Draw& x : noBiro) EXPECT_NE(x.item, biro);
  // No pen at all: every batch comes from books.
  const auto noPens = drawItems(f.composition, f.lib, 300, r, [&](int i) { return f.classOf(i) != f.pens; });
  ASSERT_EQ(noPens.size(), 300u);
  for (const Draw& x : noPens) EXPECT_EQ(x.classNode, f.books);
  EXPECT_TRUE(drawItems(f.composition, f.lib, 10, r, [](int) { return false; }).empty());
  EXPECT_TRUE(drawItems(f.composition, f.lib, 0, r, kAll).empty());
  // An empty function accepts everything.
  EXPECT_EQ(drawItems(f.composition, f.lib, 7, r, nullptr).size(), 7u);
}

TEST(Batches, ByVolumeStopsOnceTheVolumeIsReached) {
  const Fixture f(0.5);
  Random r(5);
  auto volumeOf = [&](int item) {
    const Vec3& s = f.lib.shape(item).size;
    return s.x * s.y * s.z;
  };
  for (double target : {0.0005, 0.01, 0.05}) {
    const auto d = drawItemsByVolume(f.composition, f.lib, target, r, kAll);
    ASSERT_FALSE(d.empty());
    double total = 0;
    for (const Draw& x : d) total += volumeOf(x.item);
    EXPECT_GE(total, target);
    EXPECT_LT(total - volumeOf(d.back().item), target);
  }
  EXPECT_TRUE(drawItemsByVolume(f.composition, f.lib, 0.0, r, kAll).empty());
  EXPECT_TRUE(drawItemsByVolume(f.composition, f.lib, 1.0, r, [](int) { return false; }).empty());
  EXPECT_THROW(drawItemsByVolume(f.composition, f.lib, -1.0, r, kAll), InvalidInput);
  EXPECT_THROW(drawItemsByVolume(f.composition, f.lib, NAN, r, kAll), InvalidInput);
  EXPECT_THROW(drawItemsByVolume(f.composition, f.lib, INFINITY, r, kAll), InvalidInput);
}

TEST(Batches, SameSeedSameDraws) {
  const Fixture f(0.5);
  Random a(77), b(77), c(78);
  const auto da = drawItems(f.composition, f.lib, 300, a, kAll);
  const auto db = drawItems(f.composition, f.lib, 300, b, kAll);
  const auto dc = drawItems(f.composition, f.lib, 300, c, kAll);
  bool differs = false;
  for (std::size_t i = 0; i < da.size(); ++i) {
    EXPECT_EQ(da[i].item, db[i].item);
    EXPECT_EQ(da[i].batch, db[i].batch);
    EXPECT_EQ(da[i].classNode, db[i].classNode);
    differs |= da[i].item != dc[i].item;
  }
  EXPECT_TRUE(differs);
}

TEST(Batches, BadCompositionThrows) {
  const Fixture f(0.5);
  Random r(6);
  EXPECT_THROW(drawItems({{f.books}, {}}, f.lib, 1, r, kAll), InvalidInput);
  EXPECT_THROW(drawItems({{99}, {1.0}}, f.lib, 1, r, kAll), InvalidInput);
  EXPECT_THROW(drawItems({{f.books}, {-1.0}}, f.lib, 1, r, kAll), InvalidInput);
}

TEST(Batches, BudgetInterpolatesByNeatness) {
  const Budget lo{10, 20}, hi{30, 100};
  auto expectBudget = [](Budget b, int population, int generations) {
    EXPECT_EQ(b.population, population);
    EXPECT_EQ(b.generations, generations);
  };
  expectBudget(budgetFor(0, lo, hi), 10, 20);
  expectBudget(budgetFor(1, lo, hi), 30, 100);
  expectBudget(budgetFor(0.5, lo, hi), 20, 60);
  expectBudget(budgetFor(0.33, lo, hi), 17, 46);  // 16.6 and 46.4 round to nearest
  expectBudget(budgetFor(-3, lo, hi), 10, 20);
  expectBudget(budgetFor(7, lo, hi), 30, 100);
  expectBudget(budgetFor(0.5, lo, lo), 10, 20);
  EXPECT_THROW(budgetFor(0.5, hi, lo), InvalidInput);
  EXPECT_THROW(budgetFor(0.5, {10, 200}, hi), InvalidInput);
  EXPECT_THROW(budgetFor(0.5, {0, 20}, hi), InvalidInput);
  EXPECT_THROW(budgetFor(0.5, {1, 1}, {1, 0}), InvalidInput);
  EXPECT_THROW(budgetFor(NAN, lo, hi), InvalidInput);
}

}  // namespace
}  // namespace clutter
