#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "batches.h"
#include "clutter/errors.h"
#include "hull.h"
#include "physics.h"
#include "placement.h"
#include "region_map.h"
#include "scenes.h"
#include "visibility.h"

namespace clutter {
namespace {

// Rebuilds the result in a fresh world and checks it: nothing cuts into anything by more than
// 2 mm, nothing floats more than 2 mm above its support, and 2 more simulated seconds move no
// item more than 1 cm.
void expectPlausible(const std::vector<SceneObject>& furniture, const Library& lib, const JobResult& result) {
  PhysicsWorld world(furniture, PhysicsSettings{});
  for (const PlacedRecord& r : result.placed) {
    Body body;
    body.box = {r.pose.position, r.pose.rotation, test::halfExtentsOf(lib, r)};
    SettleResult at;
    at.pose = r.pose;
    world.commit(body, at);
  }
  for (std::size_t i = 0; i < result.placed.size(); ++i) {
    const int id = static_cast<int>(i);
    EXPECT_LE(world.contactDepth(id, {}), 0.002) << result.placed[i].itemPath << " #" << i << " cuts into something";
    EXPECT_GE(world.contactDepth(id, {0, 0, -0.002}), 0.0) << result.placed[i].itemPath << " #" << i << " floats";
  }
  const std::vector<int> moved = world.finalSettle(2.0, 0.01);
  EXPECT_TRUE(moved.empty()) << moved.size() << " items moved more than 1 cm in 2 more seconds";
}

JobSettings deskSettings(std::int64_t count) {
  JobSettings s;
  s.count = count;
  s.minimumBudget = {12, 12};
  s.maximumBudget = {12, 12};
  s.analysis.seed = 3;
  return s;
}

// Mean over batches of two or more of (summed box volumes) / (hull volume of their corners).
double meanBatchConformity(const Library& lib, const JobResult& r) {
  std::map<int, std::vector<Vec3>> corners;
  std::map<int, double> volume;
  for (const PlacedRecord& p : r.placed) {
    const OrientedBox box{p.pose.position, p.pose.rotation, test::halfExtentsOf(lib, p)};
    for (const Vec3& c : box.corners()) corners[p.batch].push_back(c);
    volume[p.batch] += box.volume();
  }
  double sum = 0;
  int n = 0;
  for (const auto& [batch, points] : corners) {
    if (points.size() < 16) continue;
    sum += std::min(1.0, volume[batch] / convexHullVolume(points));
    ++n;
  }
  return n ? sum / n : 1.0;
}

// A batch's spread: the mean plan distance of its items' centres from their centroid. Summed
// over the batches of two or more, with the count of their items, per run.
struct Spread {
  double sum = 0;
  std::size_t items = 0;
  void add(const JobResult& r) {
    std::map<std::pair<std::string, int>, std::vector<Vec3>> batches;
    for (const PlacedRecord& p : r.placed) batches[{p.regionObject, p.batch}].push_back(p.pose.position);
    for (const auto& [batch, centres] : batches) {
      if (centres.size() < 2) continue;
      Vec3 mean;
      for (const Vec3& c : centres) mean = mean + c * (1.0 / static_cast<double>(centres.size()));
      for (const Vec3& c : centres) sum += std::hypot(c.x - mean.x, c.y - mean.y);
      items += centres.size();
    }
  }
  double mean() const { return items ? sum / static_cast<double>(items) : 0.0; }
};

TEST(Job, Figure8DeskClutterFormsLoosePilesOnTheDesk) {
  const auto scene = test::deskScene();
  const Library lib = test::deskLibrary();
  TagSet tags;
  tags.defaultTag.composition = {{"books", 0.5}, {"papers", 0.4}, {"pens", 0.1}};
  // A random scatter of the same items: only containment counts.
  ClassParams none;
  none.patterns = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  Library flat;
  for (const char* cls : {"books", "papers", "pens"}) {
    ClassParams p = none;
    p.batchLikelihood = lib.resolve(lib.find(cls)).batchLikelihood;
    const int c = flat.addClass(Library::kRoot, cls, p);
    for (int child : lib.children(lib.find(cls))) flat.addItem(c, lib.name(child), lib.shape(child));
  }
  // Issue 24 measures figure 8 over four seeds, but four runs of 14 items are too few: seeds 1-4
  // gave a ratio of 0.41 on 280f5d5 and 0.61 after changes elsewhere that left seeds 1-12 at
  // 0.47 (0.50 from 9be1483 on; 0.40 since piles are squared to what they rest on and a
  // landing must hold 70% of its footprint on furniture; 0.46 since a pile is no taller than it is
  // wide; 0.43 since batches of a kind and kPresetShare 1; 0.38 since a neat batch keeps
  // together; 0.40 since woken items sleep until touched and a region takes 10 misses). An item
  // that will not rest in the final settle is taken out, as 4 pads of a pile were.
  constexpr std::uint64_t kSeeds = 12;
  std::size_t placed = 0;
  Spread ga, scatter;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    JobSettings settings = deskSettings(14);
    settings.analysis.seed = seed;
    const JobResult r = placeClutter(scene, lib, tags, settings);
    EXPECT_GE(r.placed.size(), 10u) << "seed " << seed;
    placed += r.placed.size();
    for (const PlacedRecord& p : r.placed) {
      EXPECT_GE(p.pose.position.x, 0.0);
      EXPECT_LE(p.pose.position.x, 1.2);
      EXPECT_GE(p.pose.position.y, 0.0);
      EXPECT_LE(p.pose.position.y, 0.6);
      EXPECT_GT(p.pose.position.z, 0.75) << p.itemPath << " is off the desk";
    }
    expectPlausible(scene, lib, r);
    ga.add(r);
    scatter.add(placeClutter(scene, flat, tags, settings));
  }
  EXPECT_GE(placed, 150u) << "of " << 14 * kSeeds;
  // Issue 24's figure 8: a batch spreads at most half as far as a scatter of the same items.
  const double ratio = ga.mean() / scatter.mean();
  std::printf("batch spread over %d seeds: GA %.3f m (%zu items), scatter %.3f m (%zu items), ratio %.2f\n",
              static_cast<int>(kSeeds), ga.mean(), ga.items, scatter.mean(), scatter.items, ratio);
  EXPECT_LE(ratio, 0.5);
}

TEST(Job, ANeaterBatchKeepsCloserTogether) {
  const auto scene = test::deskScene();
  const Library lib = test::deskLibrary();
  const auto conformity = [&](double neatness) {
    TagSet tags;
    tags.defaultTag.composition = {{"books", 0.5}, {"papers", 0.4}, {"pens", 0.1}};
    tags.defaultTag.neatness = neatness;
    double sum = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      JobSettings settings = deskSettings(14);
      settings.analysis.seed = seed;
      sum += meanBatchConformity(lib, placeClutter(scene, lib, tags, settings)) / 4;
    }
    return sum;
  };
  const double scatter = conformity(0), neat = conformity(1);
  std::printf("batch conformity over 4 seeds: neatness 0 %.3f, neatness 1 %.3f\n", scatter, neat);
  EXPECT_GT(neat, scatter + 0.05);
}

// A batch goes on in the kind of what was placed, not of what was drawn: a stick that stands on
// no face (too long to lie on the table, too thin to stand) is drawn, a retry places a book in its
// stead, and the next items, drawn after a stick from the root, must still be books, to pile.
TEST(Job, ABatchGoesOnInTheKindOfItsLastPlacedCarrier) {
  const std::vector<SceneObject> scene{{"table", test::box({0, 0, 0}, {0.6, 0.4, 0.75}), 1.0}};
  Library lib;
  ClassParams carrier, nothing;
  carrier.batchLikelihood = nothing.batchLikelihood = 1.0;
  nothing.carries = false;
  lib.addItem(lib.addClass(Library::kRoot, "sticks", nothing), "stick", {{0.02, 0.02, 2.0}, {0, 0, 1.0}, {}});
  lib.addItem(lib.addClass(Library::kRoot, "books", carrier), "book", {{0.2, 0.14, 0.03}, {0, 0, 0.015}, {}});
  lib.addItem(lib.addClass(Library::kRoot, "glasses", nothing), "glass", {{0.06, 0.06, 0.1}, {0, 0, 0.05}, {}});
  int afterBooks = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    JobSettings s = deskSettings(8);
    s.analysis.seed = seed;
    s.analysis.weighting.visibilityThreshold = 0.0;
    const JobResult r = placeClutter(scene, lib, TagSet{}, s);
    for (std::size_t i = 1; i < r.placed.size(); ++i) {
      const PlacedRecord &a = r.placed[i - 1], &b = r.placed[i];
      if (a.batch != b.batch || a.itemPath != "books/book") continue;
      ++afterBooks;
      EXPECT_EQ(b.itemPath, "books/book") << "seed " << seed << ", item " << i;
    }
  }
  EXPECT_GT(afterBooks, 5);
}

// An item that finds no pose on its home region and goes to another is in a batch of its own
// there, numbered after that region's draws, not in the batch of its draws that has its home
// batch's number: whose kind it then set. A stool too small for its share of glasses (one batch)
// spills them onto a table whose books each start a batch.
TEST(Job, AFallbackJoinsNoBatchOfItsNewRegion) {
  const std::vector<SceneObject> scene{{"stool", test::box({0, 0, 0}, {0.2, 0.2, 0.5}), 1.0},
                                       {"table", test::box({1, 0, 0}, {2.2, 0.8, 0.75}), 1.0}};
  Library lib;
  ClassParams together, alone;
  together.batchLikelihood = 1.0;
  together.carries = false;
  alone.batchLikelihood = 0.0;
  lib.addItem(lib.addClass(Library::kRoot, "glasses", together), "glass", {{0.08, 0.08, 0.1}, {0, 0, 0.05}, {}});
  lib.addItem(lib.addClass(Library::kRoot, "books", alone), "book", {{0.2, 0.14, 0.03}, {0, 0, 0.015}, {}});
  TagSet tags;
  tags.objectTags["stool"].composition = {{"glasses", 1.0}};
  tags.objectTags["stool"].attraction = 30.0;  // its share beyond what it holds
  tags.objectTags["table"].composition = {{"books", 0.999}, {"glasses", 0.001}};
  int spilled = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    JobSettings s = deskSettings(20);
    s.analysis.seed = seed;
    s.analysis.weighting.visibilityThreshold = 0.0;
    const JobResult r = placeClutter(scene, lib, tags, s);
    ASSERT_TRUE(r.rejected.empty()) << "seed " << seed;
    std::set<int> books, glasses;  // the table's batches
    for (const PlacedRecord& p : r.placed)
      if (p.regionObject == "table") (p.itemPath == "books/book" ? books : glasses).insert(p.batch);
    spilled += !glasses.empty();
    EXPECT_LE(glasses.size(), 1u) << "seed " << seed << ": the stool's one batch spills as one";
    // A top-up's books come in batches after it; a spill in one of the table's draws shares its number.
    for (int g : glasses) EXPECT_EQ(books.count(g), 0u) << "seed " << seed << ": a spilled glass is in a book's batch";
  }
  EXPECT_EQ(spilled, 3) << "glasses must go from the stool to the table in every run for the test to say anything";
}

// A batch's first item starts part of its search on its kin, the placed items of its class that
// carry it: books drawn one batch each still go on each other's piles.
TEST(Job, ABatchsFirstItemGoesOnItsKin) {
  const std::vector<SceneObject> scene{{"table", test::box({0, 0, 0}, {1.2, 0.8, 0.75}), 1.0}};
  Library lib;
  ClassParams alone;
  alone.batchLikelihood = 0.0;
  lib.addItem(lib.addClass(Library::kRoot, "books", alone), "book", {{0.2, 0.14, 0.03}, {0, 0, 0.015}, {}});
  int piled = 0, placed = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    JobSettings s = deskSettings(8);
    s.analysis.seed = seed;
    s.analysis.weighting.visibilityThreshold = 0.0;
    const JobResult r = placeClutter(scene, lib, TagSet{}, s);
    for (const PlacedRecord& p : r.placed) {
      ++placed;
      piled += p.pose.position.z > 0.75 + 0.03;  // its centre above a book's top: on another book
    }
  }
  std::printf("%d of %d books on books\n", piled, placed);
  EXPECT_GT(piled, placed / 4);
}

// Figure 7: ten books of test::rowLibrary on a shelf, drawn to an attractor at `end`.
JobResult figure7(const std::vector<SceneObject>& scene, const Library& lib, const Vec3& end) {
  JobSettings s;
  s.count = 10;
  s.minimumBudget = {35, 30};
  s.maximumBudget = {35, 30};
  s.analysis.seed = 7;
  s.placement.attractors = {{end, 0.0, 0.15}};
  return placeClutter(scene, lib, TagSet{}, s);
}

TEST(Job, Figure7BooksStandInARowWithSpinesOut) {
  const auto scene = test::shelfScene();
  const Library lib = test::rowLibrary();
  const JobResult r = figure7(scene, lib, {0.0, 0.15, 1.0});
  ASSERT_EQ(r.placed.size(), 10u) << (r.rejected.empty() ? "" : r.rejected[0].reason);
  std::vector<double> xs, yaws;
  for (const PlacedRecord& p : r.placed) {
    EXPECT_GE(p.pose.position.x, 0.0);
    EXPECT_LE(p.pose.position.x, 0.9);
    EXPECT_GT(p.pose.position.z, 1.0) << "on the shelf";
    const Vec3 up = p.pose.rotation.rotate({0, 0, 1}), spine = p.pose.rotation.rotate({0, -1, 0});
    EXPECT_GT(up.z, 0.95) << "standing";
    EXPECT_LT(spine.y, -0.8) << "spine facing out, away from the back wall";
    xs.push_back(p.pose.position.x);
    yaws.push_back(std::atan2(spine.y, spine.x));
  }
  // A row: yaws agree, and the books stand close together along the shelf.
  double mean = 0;
  for (double y : yaws) mean += y / yaws.size();
  double spread = 0;
  for (double y : yaws) spread = std::max(spread, std::fabs(y - mean));
  EXPECT_LT(spread * 180 / M_PI, 20.0);
  std::sort(xs.begin(), xs.end());
  double gaps = 0;
  for (std::size_t i = 1; i < xs.size(); ++i) gaps += xs[i] - xs[i - 1] - 0.03;
  EXPECT_LT(gaps / (xs.size() - 1), 0.03) << "mean gap between neighbours";
  expectPlausible(scene, lib, r);
}

TEST(Job, Figure7SpinesFaceTheRoomBesideASideWall) {
  // At the shelf's end, by the side wall, the nearest wall is the side one: the spines must face
  // the side the shelf is seen from (-y), not away from that wall (-x).
  const auto scene = test::cornerShelfScene();
  const Library lib = test::rowLibrary();
  const JobResult r = figure7(scene, lib, {1.2, 2.35, 1.0});
  ASSERT_EQ(r.placed.size(), 10u) << (r.rejected.empty() ? "" : r.rejected[0].reason);
  for (const PlacedRecord& p : r.placed) {
    const Vec3 up = p.pose.rotation.rotate({0, 0, 1}), spine = p.pose.rotation.rotate({0, -1, 0});
    EXPECT_GT(up.z, 0.95) << "standing";
    const double off = std::acos(std::clamp(-spine.y / std::hypot(spine.x, spine.y), -1.0, 1.0));
    EXPECT_LT(off * 180 / M_PI, 20.0) << "spine facing the room, at x = " << p.pose.position.x;
  }
  // Issue 24's figure 7: a row with a mean gap of at most 1 cm (6 mm today), at the shelf's end by
  // the side wall (x = 1.2), within two books' thickness (3 cm each). The first book stops 5.4 cm
  // from the wall (centre); before woken items slept until touched, an eighth squeezed into the
  // 3.9 cm left beside it.
  std::vector<double> xs;
  for (const PlacedRecord& p : r.placed) xs.push_back(p.pose.position.x);
  std::sort(xs.begin(), xs.end());
  EXPECT_LE((xs.back() - xs.front() - 0.03 * static_cast<double>(xs.size() - 1)) / static_cast<double>(xs.size() - 1),
            0.01)
      << "mean gap between neighbours";
  EXPECT_GT(xs.back(), 1.2 - 0.06) << "the row ends by the side wall";
  expectPlausible(scene, lib, r);
}

TEST(Job, ScreenedSearchIsNearSettlingEveryCandidate) {
  // One run's items depend on each other (each lands among the earlier ones), so a single run's
  // mean is noisy: compare over several seeds. A rejected item counts as fitness 0.
  const auto scene = test::deskScene();
  const Library lib = test::deskLibrary();
  TagSet tags;
  tags.defaultTag.composition = {{"books", 0.5}, {"papers", 0.5}};
  double screenedSum = 0, everySum = 0;
  std::int64_t settled = 0, evaluated = 0;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    JobSettings screened = deskSettings(8);
    screened.analysis.seed = seed;
    JobSettings every = screened;
    every.placement.screening = false;
    const JobResult a = placeClutter(scene, lib, tags, screened);
    const JobResult b = placeClutter(scene, lib, tags, every);
    auto total = [](const JobResult& r) {
      double f = 0;
      for (const PlacedRecord& p : r.placed) f += p.evaluation.fitness;
      return f / static_cast<double>(r.placed.size() + r.rejected.size());
    };
    std::printf("seed %llu: mean final fitness screened %.4f, settling every candidate %.4f\n",
                static_cast<unsigned long long>(seed), total(a), total(b));
    screenedSum += total(a);
    everySum += total(b);
    settled += a.candidatesSettled;
    evaluated += a.candidatesEvaluated;
    // Every candidate that can land is settled; some cannot (on a mug, which carries nothing).
    EXPECT_LE(b.candidatesSettled, b.candidatesEvaluated);
    EXPECT_GE(b.candidatesSettled, 0.9 * b.candidatesEvaluated);
    expectPlausible(scene, lib, a);
  }
  std::printf("over the seeds: screened %.4f, settling every candidate %.4f (%.1f%%); screened settled %lld of %lld\n",
              screenedSum / 4, everySum / 4, 100 * screenedSum / everySum, static_cast<long long>(settled),
              static_cast<long long>(evaluated));
  EXPECT_GE(screenedSum, 0.98 * everySum);
  EXPECT_LE(10 * settled, evaluated);
}

TEST(Job, ScreenedSearchMatchesSettlingEveryCandidateItemByItem) {
  // Whole runs drift apart after their first different choice, so here both searches place each
  // item on the same world, and the screened winner is committed: a paired comparison.
  const auto scene = test::deskScene();
  const Library lib = test::deskLibrary();
  std::vector<std::string> warnings;
  const ResolvedComposition composition = resolveComposition({{"books", 0.5}, {"papers", 0.5}}, "desk", lib, warnings);
  double screenedSum = 0, everySum = 0;
  std::int64_t settled = 0, evaluated = 0;
  int worse = 0, better = 0;
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    AnalysisSettings analysisSettings;
    analysisSettings.seed = seed;
    const SceneAnalysis analysis = analyseScene(scene, analysisSettings, nullptr);
    const auto deskTop = std::max_element(analysis.regions.begin(), analysis.regions.end(),
                                          [](const auto& a, const auto& b) { return a.region.area < b.region.area; });
    ASSERT_NE(deskTop, analysis.regions.end());
    const AnalysedRegion& top = *deskTop;
    ASSERT_NEAR(top.region.area, 1.2 * 0.6, 1e-6) << "the desk top";
    const RegionSite site{&top.region, top.sampler.get(), regionShape(top.region), top.clearance};
    PhysicsWorld world(scene, PhysicsSettings{});
    PlacementSettings every;
    every.screening = false;
    Placer screenedPlacer(world, *analysis.rays, PlacementSettings{}), everyPlacer(world, *analysis.rays, every);
    Random random(seed);
    const std::vector<Draw> draws = drawItems(composition, lib, 8, random, [](int) { return true; });
    std::map<int, std::vector<int>> batches;
    for (std::size_t j = 0; j < draws.size(); ++j) {
      const ItemBody body = itemBody(lib, draws[j].item, 1.0);
      std::vector<OrientedBox> mates;
      for (int id : batches[draws[j].batch]) mates.push_back(world.itemBox(id));
      const BatchState batch(std::move(mates));
      const std::uint64_t itemSeed = seed * 100 + j;
      const PlacementOutcome a = screenedPlacer.place(body, site, batch, {12, 12}, itemSeed);
      const PlacementOutcome b = everyPlacer.place(body, site, batch, {12, 12}, itemSeed);
      const double fa = a.placed ? a.evaluation.fitness : 0, fb = b.placed ? b.evaluation.fitness : 0;
      screenedSum += fa;
      everySum += fb;
      worse += fa < fb - 0.02;
      better += fa > fb + 0.02;
      settled += a.candidatesSettled;
      evaluated += a.candidatesEvaluated;
      // Every candidate that can land is settled; some cannot (on a mug, which carries nothing).
      EXPECT_LE(b.candidatesSettled, b.candidatesEvaluated);
      EXPECT_GE(b.candidatesSettled, 0.9 * b.candidatesEvaluated);
      if (a.placed) batches[draws[j].batch].push_back(world.commit(a.spawn, a.settled));
    }
  }
  std::printf(
      "item by item: screened %.4f, settling every candidate %.4f (%.1f%%); screened worse by > 0.02 on %d "
      "items, better on %d; settled %lld of %lld\n",
      screenedSum, everySum, 100 * screenedSum / everySum, worse, better, static_cast<long long>(settled),
      static_cast<long long>(evaluated));
  EXPECT_GE(screenedSum, 0.98 * everySum);
  EXPECT_LE(10 * settled, evaluated);
}

TEST(Job, DeterministicForASeed) {
  const auto scene = test::deskScene();
  const Library lib = test::deskLibrary();
  const JobResult a = placeClutter(scene, lib, TagSet{}, deskSettings(6));
  const JobResult b = placeClutter(scene, lib, TagSet{}, deskSettings(6));
  ASSERT_GT(a.placed.size(), 0u);
  ASSERT_EQ(a.placed.size(), b.placed.size());
  for (std::size_t i = 0; i < a.placed.size(); ++i) {
    EXPECT_EQ(a.placed[i].itemPath, b.placed[i].itemPath);
    EXPECT_EQ(std::memcmp(a.placed[i].transform.data(), b.placed[i].transform.data(), sizeof(double) * 16), 0);
  }
}

TEST(Job, SameResultWhateverTheThreadCount) {
  // The screening's predictions run on several threads and are taken in population order.
  JobSettings one = deskSettings(6), two = deskSettings(6);
  one.placement.threads = 1;
  two.placement.threads = 2;
  TagSet tags;
  tags.defaultTag.composition = {{"books", 0.5}, {"papers", 0.5}};
  const JobResult a = placeClutter(test::deskScene(), test::deskLibrary(), tags, one);
  const JobResult b = placeClutter(test::deskScene(), test::deskLibrary(), tags, two);
  ASSERT_GT(a.placed.size(), 0u);
  ASSERT_EQ(a.placed.size(), b.placed.size());
  EXPECT_EQ(a.posesPredicted, b.posesPredicted);
  for (std::size_t i = 0; i < a.placed.size(); ++i)
    EXPECT_EQ(std::memcmp(a.placed[i].transform.data(), b.placed[i].transform.data(), sizeof(double) * 16), 0) << i;
}

TEST(Job, CancelAndBadSettings) {
  Context cancelled;
  cancelled.cancel();
  EXPECT_THROW(placeClutter(test::deskScene(), test::deskLibrary(), TagSet{}, deskSettings(3), &cancelled), Cancelled);
  JobSettings both = deskSettings(3);
  both.volume = 1.0;
  EXPECT_THROW(placeClutter(test::deskScene(), test::deskLibrary(), TagSet{}, both), InvalidInput);
  TagSet unknown;
  unknown.defaultTag.composition = {{"no/such/class", 1.0}};
  EXPECT_THROW(placeClutter(test::deskScene(), test::deskLibrary(), unknown, deskSettings(3)), InvalidInput);
}

// Two desks; the second tagged F_A = 2. Count 0: only the analysis and the draws run.
TEST(Job, TagAttractionReachesTheWeightsOnceAsAnalyseSceneShowsThem) {
  std::vector<SceneObject> scene = test::deskScene();
  scene.push_back(scene.front());
  scene.back().name = "desk2";
  for (Vec3& v : scene.back().mesh.vertices) v.x += 3;
  TagSet tags;
  tags.objectTags["desk2"].attraction = 2.0;
  const JobResult r = placeClutter(scene, test::deskLibrary(), tags, deskSettings(0));
  SceneAnalysis shown = analyseScene(scene, deskSettings(0).analysis);
  applyTags(shown, scene, tags, deskSettings(0).analysis.weighting);
  ASSERT_EQ(r.analysis.regions.size(), shown.regions.size());
  double top[2] = {0, 0};
  for (std::size_t i = 0; i < shown.regions.size(); ++i) {
    EXPECT_EQ(r.analysis.regions[i].score.weight, shown.regions[i].score.weight);
    const AnalysedRegion& region = r.analysis.regions[i];
    top[region.region.objectIndex] = std::max(top[region.region.objectIndex], region.score.weight);
  }
  EXPECT_DOUBLE_EQ(top[0], 1.0);  // the moved copy's area may differ in the last bit
  EXPECT_DOUBLE_EQ(top[1], 2.0);  // doubled once, not twice
}

TEST(Job, CompositionWarningIsGivenOnceNamingTheTag) {
  std::vector<SceneObject> scene = test::deskScene();
  scene.push_back(scene.front());
  scene.back().name = "desk2";
  for (Vec3& v : scene.back().mesh.vertices) v.x += 3;
  TagSet tags;
  tags.defaultTag.composition = {{"books", 1}, {"papers", 1}};
  const JobResult r = placeClutter(scene, test::deskLibrary(), tags, deskSettings(0));
  std::vector<std::string> normalised;
  for (const std::string& w : r.warnings)
    if (w.find("normalised") != std::string::npos) normalised.push_back(w);
  ASSERT_EQ(normalised.size(), 1u);
  EXPECT_NE(normalised[0].find("'default'"), std::string::npos) << normalised[0];
}

TEST(Job, ItemsTallerThanTheClearanceAreNeverChosen) {
  // A cubby 0.1 high: only the pad and the pen fit lying down... and the books lie flat too.
  PolygonMesh cubby;
  test::addBox(cubby, {0, 0, 0}, {0.6, 0.4, 0.02});
  test::addBox(cubby, {0, 0, 0.08}, {0.6, 0.4, 0.1});
  Library lib;
  const int c = lib.addClass(Library::kRoot, "things");
  lib.addItem(c, "tall", {{0.1, 0.1, 0.3}, {0, 0, 0.15}, {}});  // fits nowhere: 0.1 > 0.06
  lib.addItem(c, "flat", {{0.1, 0.1, 0.02}, {0, 0, 0.01}, {}});
  JobSettings s = deskSettings(4);
  s.analysis.weighting.visibilityThreshold = 0.0;
  const std::vector<SceneObject> scene{{"cubby", cubby, 1.0}};
  const JobResult r = placeClutter(scene, lib, TagSet{}, s);
  int under = 0;
  for (const PlacedRecord& p : r.placed) {
    if (p.regionObject == "cubby" && p.pose.position.z < 0.08) {
      EXPECT_EQ(p.itemPath, "things/flat");
      ++under;
    }
  }
  EXPECT_GT(under, 0) << "something must be placed under the lid for the test to say anything";
}

// Issue 21's table: 1.5 x 2.2 m at 1 m, with two open bins (0.56 x 0.42 x 0.21 m, 1 cm walls)
// standing on it, and two shelves elsewhere; and a library of cans.
constexpr double kBinWidth = 0.56, kBinDepth = 0.42;
const std::array<std::array<double, 2>, 2> kBinCorners{{{0.2, 0.2}, {0.8, 1.2}}};
std::vector<SceneObject> tableWithTwoBins() {
  std::vector<SceneObject> scene{{"table", test::box({0, 0, 0}, {1.5, 2.2, 1.0}), 1.0}};
  for (std::size_t k = 0; k < kBinCorners.size(); ++k) {
    const double x = kBinCorners[k][0], y = kBinCorners[k][1], z = 1.0, h = 0.21, t = 0.01;
    PolygonMesh bin;
    test::addBox(bin, {x, y, z}, {x + kBinWidth, y + kBinDepth, z + t});
    test::addBox(bin, {x, y, z}, {x + t, y + kBinDepth, z + h});
    test::addBox(bin, {x + kBinWidth - t, y, z}, {x + kBinWidth, y + kBinDepth, z + h});
    test::addBox(bin, {x, y, z}, {x + kBinWidth, y + t, z + h});
    test::addBox(bin, {x, y + kBinDepth - t, z}, {x + kBinWidth, y + kBinDepth, z + h});
    scene.push_back({"bin" + std::to_string(k), bin, 1.0});
  }
  scene.push_back({"shelf", test::box({3, 0, 0}, {3.8, 0.3, 1.0}), 1.0});
  scene.push_back({"shelf2", test::box({5, 0, 0}, {5.8, 0.3, 1.0}), 1.0});
  return scene;
}
Library cans() {
  Library lib;
  lib.addItem(lib.addClass(Library::kRoot, "food"), "can", {{0.07, 0.07, 0.1}, {0, 0, 0.05}, {}});
  return lib;
}
bool inABin(double x, double y) {
  return std::any_of(kBinCorners.begin(), kBinCorners.end(), [&](const auto& c) {
    return x > c[0] && x < c[0] + kBinWidth && y > c[1] && y < c[1] + kBinDepth;
  });
}

TEST(Job, ATableWithTwoOpenBinsOnItKeepsItsFreeTop) {
  // One number of clearance, the least of its rays, dropped the whole top as "no item fits" once
  // a ray started under a bin. The region's map keeps the free height per cell instead.
  const std::vector<SceneObject> scene = tableWithTwoBins();
  const Library lib = cans();
  JobSettings s = deskSettings(0);
  std::vector<std::string> warnings;
  const SceneAnalysis a = analyseForClutter(scene, TagSet{}, &lib, s.analysis, warnings);
  const auto top = std::find_if(a.regions.begin(), a.regions.end(), [](const AnalysedRegion& r) {
    return r.region.objectIndex == 0 && std::fabs(r.region.centroid.z - 1.0) < 1e-6;
  });
  ASSERT_NE(top, a.regions.end()) << "the table top is dropped";
  // Its free part (the top less the bins' footprints) is open on the map: room for a can lying
  // down, on the table itself, over at least 80% of it.
  const RegionMap map(regionShape(top->region), top->region.bounds,
                      regionMapCell({{0.07, 0.07, 0.1}}, top->region.bounds), 0, top->clearance, 0.5, a.rays.get(),
                      1e-5 * a.rays->bounds().diagonal());
  double open = 0;
  for (int row = 0; row < map.rows(); ++row)
    for (int column = 0; column < map.columns(); ++column) {
      const RegionMap::Cell& c = map.at(column, row);
      if (c.standing != RegionMap::kOutside && std::fabs(c.support - 1.0) < 1e-3 && c.ceiling - c.support > 0.07)
        open += map.cellSize() * map.cellSize();
    }
  const double free = 1.5 * 2.2 - 2 * kBinWidth * kBinDepth;
  EXPECT_GE(open, 0.8 * free);
  EXPECT_LE(open, 1.01 * free) << "cells under a bin count as open";
}

TEST(Job, ItemsGoOnATableBesideTheBinsOnItAndNeverUnderThem) {
  const std::vector<SceneObject> scene = tableWithTwoBins();
  const Library lib = cans();
  const JobResult r = placeClutter(scene, lib, TagSet{}, deskSettings(40));
  int beside = 0;
  for (const PlacedRecord& p : r.placed) {
    if (p.regionObject != "table") continue;
    const Vec3& c = p.pose.position;
    if (inABin(c.x, c.y))
      EXPECT_GT(c.z, 1.01) << "a can stands under a bin";
    else
      ++beside;  // on the table's free top, or piled on the cans that stand there
  }
  EXPECT_GE(beside, 10) << "of " << r.placed.size() << " placed";
  expectPlausible(scene, lib, r);
}

// A sofa's three seat cushions (0.6 x 0.55 m, crowned 4 cm over 0.56 m) on a base, and a back
// cushion behind each whose front bulges 10 cm over the seat's rear, from 1 mm over its edge to
// 3 cm over the seat.
std::vector<SceneObject> sofa() {
  std::vector<SceneObject> scene{{"base", test::box({0, 0, 0.3}, {1.8, 0.8, 0.52}), 1.0}};
  for (int k = 0; k < 3; ++k) {
    PolygonMesh seat = test::grid(12, 1.0, 0.0, false);
    for (Vec3& p : seat.vertices) {
      const double u = p.x, v = p.y;
      p = {0.6 * (k + u), 0.55 * v, 0.56 + 0.04 * (1 - (2 * u - 1) * (2 * u - 1)) * (1 - (2 * v - 1) * (2 * v - 1))};
    }
    scene.push_back({"cushion" + std::to_string(k), seat, 1.0});
    const double x0 = 0.6 * k + 0.01, x1 = 0.6 * (k + 1) - 0.01;
    PolygonMesh back = test::box({x0, 0.55, 0.561}, {x1, 0.8, 0.95});
    // The bulge: addBox's corners (bit 0 x, bit 1 y, bit 2 z) with its underside sloping up forward.
    const Index b = static_cast<Index>(back.vertices.size());
    for (int i = 0; i < 8; ++i) {
      const bool rear = i & 2;
      back.vertices.push_back({(i & 1) ? x1 : x0, rear ? 0.55 : 0.45, (i & 4) ? 0.95 : (rear ? 0.561 : 0.59)});
    }
    for (const auto& f :
         {std::array<Index, 4>{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {1, 3, 7, 5}, {3, 2, 6, 7}, {2, 0, 4, 6}})
      test::addPolygon(back, {b + f[0], b + f[1], b + f[2], b + f[3]});
    scene.push_back({"back" + std::to_string(k), back, 1.0});
  }
  return scene;
}

TEST(Job, EachSeatOfASofaUnderItsLeaningBackGetsItems) {
  // Under one number of clearance, the least of 16 rays, a ray that started under the back's
  // bulge dropped the seat as "no item fits" (a clearance of a few mm).
  const std::vector<SceneObject> scene = sofa();
  const Library lib = test::deskLibrary();
  TagSet tags;
  tags.defaultTag.composition = {{"books", 0.6}, {"pens", 0.4}};
  JobSettings s = deskSettings(24);
  s.analysis.weighting.visibilityThreshold = 0;
  const JobResult r = placeClutter(scene, lib, tags, s);
  std::map<std::string, int> on;
  for (const PlacedRecord& p : r.placed) ++on[p.regionObject];
  for (const char* seat : {"cushion0", "cushion1", "cushion2"}) EXPECT_GE(on[seat], 1) << seat;
  expectPlausible(scene, lib, r);
}

}  // namespace
}  // namespace clutter
