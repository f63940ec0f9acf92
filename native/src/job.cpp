#include "job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "allocation.h"
#include "batches.h"
#include "clutter/errors.h"
#include "detail/format.h"
#include "detail/parallel.h"
#include "placement.h"
#include "region_map.h"

namespace clutter {

void JobSettings::validate() const {
  analysis.validate();
  const std::vector<std::string> problems = settingProblems(jobSchema(), *this);
  if (!problems.empty()) throw InvalidInput(problems.front());
  if (count.has_value() == volume.has_value()) throw InvalidInput("give exactly one of count and volume");
  if (count && (*count < 0 || *count > kMaxItemCount))
    throw InvalidInput("count is " + std::to_string(*count) + "; it must lie in [0, " + std::to_string(kMaxItemCount) +
                       "]");
  if (volume && !(std::isfinite(*volume) && *volume >= 0)) throw InvalidInput("volume must be finite and >= 0");
  budgetFor(0.5, minimumBudget, maximumBudget);  // throws for bad bounds
  if (retries < 0) throw InvalidInput("retries must be >= 0");
  if (!(finalSettleSeconds >= 0) || !(finalTolerance > 0)) throw InvalidInput("final settle settings must be positive");
}

namespace {

// The placed items' neighbourhood grid cell: twice the median item's largest side in the world,
// so a settle's query covers a few cells whatever the scene's unit.
template <class Scale>
double neighbourhoodCell(const Library& library, const Scale& worldScale) {
  std::vector<double> sides;
  for (std::size_t n = 0; n < library.nodeCount(); ++n) {
    const int node = static_cast<int>(n);
    if (!library.isItem(node)) continue;
    const Vec3& s = library.shape(node).size;
    sides.push_back(std::max({s.x, s.y, s.z}) * worldScale(node));
  }
  if (sides.empty()) return PhysicsSettings{}.gridCell;
  std::nth_element(sides.begin(), sides.begin() + static_cast<std::ptrdiff_t>(sides.size() / 2), sides.end());
  const double cell = 2 * sides[sides.size() / 2];
  return cell > 0 && std::isfinite(cell) ? cell : PhysicsSettings{}.gridCell;
}

using Clock = std::chrono::steady_clock;
// Items in a row with no pose before a region counts as full, where its map still shows room: it
// then takes fewer than about one item in five. At 3, a run of bad luck ended regions half full,
// and asking for more placed fewer: on the shared room (bench/room_bench.py, seeds 1-3 summed), 3
// placed 583 at 400 asked and 521 at 1,000; 10 placed 762 and 725, at much the same share moved
// by Bullet (1.05% at 400, against 1.03%), with one item cutting in (seed 3 at 400, not traced).
// Seed 1 at 1,000: 174 at 3, 294 at 10, 332 at 20.
constexpr int kFullAfter = 10;
constexpr const char* kNoRoom = "region full: its map has no room for it";
constexpr int kFinalPasses = 2;  // settles after the first final settle
constexpr int kFitSamples = 64;  // points that find a region's widest inscribed circle
// Narrower than this a region is a shelf's lip or rail: a pen fits on it, but no one puts one
// there, and Bullet rolls it off. The shared furniture's surfaces are 8 cm across or more, its
// lips and rails under 4 cm: 116 of the shop's 178 regions, which took 45% of its settle steps.
constexpr double kMinSurfaceWidth = 0.05;  // m
constexpr std::size_t kFallbacks = 4;      // other regions an item may go to (see the placement loop)
// Where each stage's progress ends. The final settle's share is small, since on a few hundred items
// it takes a moment and a pass it skips jumps to its end; on many thousands it reports its steps.
constexpr double kAnalysisDone = 0.05, kPlacementDone = 0.9, kTopUpDone = 0.92;
double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

std::array<double, 16> originMatrix(const Pose& pose, const Vec3& centreOffset, double scale) {
  // The box centre is origin + R * (offset * scale), so origin = centre - R * offset * scale.
  const Vec3 origin = pose.position - pose.rotation.rotate(centreOffset * scale);
  const Vec3 x = pose.rotation.rotate({scale, 0, 0}), y = pose.rotation.rotate({0, scale, 0}),
             z = pose.rotation.rotate({0, 0, scale});
  return {x.x, y.x, z.x, origin.x, x.y, y.y, z.y, origin.y, x.z, y.z, z.z, origin.z, 0, 0, 0, 1};
}

// The area a box covers lying as it lies: the product of its two most horizontal extents.
double footprintArea(const OrientedBox& b) {
  const int vertical = b.verticalAxis();
  return 4 * b.halfExtents[(vertical + 1) % 3] * b.halfExtents[(vertical + 2) % 3];
}

// Fixed clutter stands on the scene: one farther than this from every object is a mistake (a
// matrix in other units), and beyond about 3e8 m it is past the integer cells of ODE's hash space.
constexpr double kFixedReach = 1000;  // m

void checkFixedReach(const std::vector<SceneObject>& furniture, const JobSettings& settings) {
  Bounds scene;
  for (const SceneObject& o : furniture)
    for (const Vec3& v : o.mesh.vertices) scene.extend(v);
  for (std::size_t i = 0; i < settings.fixed.size(); ++i) {
    const Vec3& c = settings.fixed[i].first.box.centre;
    double gap = 0;
    for (int k = 0; k < 3; ++k) gap = std::max({gap, scene.min[k] - c[k], c[k] - scene.max[k]});
    if (!(gap <= kFixedReach))
      throw InvalidInput(
          "fixed item " + std::to_string(i) +
          detail::format(" lies %g m from the scene's objects; fixed clutter must lie within %g m of them", gap,
                         kFixedReach));
  }
}

// Items of a class's subtree.
void itemsUnder(const Library& library, int node, std::vector<int>& out) {
  if (library.isItem(node)) {
    out.push_back(node);
    return;
  }
  for (int c : library.children(node)) itemsUnder(library, c, out);
}

}  // namespace

void dropRegionsNoItemFits(SceneAnalysis& analysis, const std::vector<SceneObject>& furniture, const Library& library,
                           const TagSet& tags, const AnalysisSettings& settings) {
  for (AnalysedRegion& r : analysis.regions) {
    const std::string& object = furniture[r.region.objectIndex].name;
    std::vector<int> items;
    for (int node : tags.compositionFor(object, r.region.firstPolygon, library).nodes) itemsUnder(library, node, items);
    const RegionShape shape = regionShape(r.region);
    Random random(deriveSeed(settings.seed, 0xF170000ull ^ (static_cast<std::uint64_t>(r.region.objectIndex) << 32) ^
                                                r.region.firstPolygon));
    double across = 0;  // twice the widest inscribed circle's radius found
    for (int k = 0; k < kFitSamples && r.sampler; ++k) {
      const Vec3 p = r.sampler->sample(random);
      across = std::max(across, 2 * shape.nearestEdge(p.x, p.y, nullptr));
    }
    const double along =
        std::hypot(r.region.bounds.max.x - r.region.bounds.min.x, r.region.bounds.max.y - r.region.bounds.min.y);
    const bool fits = std::any_of(items.begin(), items.end(), [&](int item) {
      const std::array<double, 3> d = sortedComponents(library.shape(item).size * library.worldScale(item));
      return d[0] < r.clearance && d[1] <= across && d[2] <= along;
    });
    if (across < kMinSurfaceWidth)
      r.score.dropReason = detail::format("%g cm across, under %g cm: a lip or a rail, not a surface",
                                          std::round(1000 * across) / 10, 100 * kMinSurfaceWidth);
    else if (!fits)
      r.score.dropReason = "no item of its composition fits on it";
  }
  moveDropped(analysis);
}

namespace {

// Steps 1 to 4 on a scene in notional units: regions and weights, then the tags' attraction and
// overrides, and with a library the regions no item fits on.
SceneAnalysis analyseInNotionalUnits(const std::vector<SceneObject>& objects, const TagSet& tags,
                                     const Library* library, const AnalysisSettings& settings,
                                     std::vector<std::string>& warnings, Context* context) {
  SceneAnalysis analysis = analyseScene(objects, settings, context);
  checkCancelled(context);
  applyTags(analysis, objects, tags, settings.weighting);
  tags.warnUnmatched(objects, analysis, warnings);
  if (library) dropRegionsNoItemFits(analysis, objects, *library, tags, settings);
  return analysis;
}

// An item's scale in the world, and whether it fits under a clearance.
struct ItemScale {
  const Library& library;
  double operator()(int item) const { return library.worldScale(item); }
  // Its box in the world at the least of its class's scale range, the smallest it is placed.
  Vec3 leastSize(int item) const {
    const auto& range = library.resolve(item).scaleRange;
    return library.shape(item).size * ((*this)(item) * (range ? (*range)[0] : 1.0));
  }
  // An item fits under a clearance when it can lie on its thinnest side there.
  bool fitsUnder(int item, double clearance) const {
    const Vec3& s = library.shape(item).size;
    return std::fmin(s.x, std::fmin(s.y, s.z)) * (*this)(item) < clearance;
  }
};

// One drawn item to place: its home region, its draw and its search budget.
struct ItemJob {
  std::size_t region;
  Draw draw;
  Budget budget;
  double neatness;  // its batch's O_N
};

// The batch's neatness O_N sets its budget (paper 4.3) and how much its conformity patterns weigh:
// in proportion to O_N, at the class's weights for the default O_N (C_N 0.5 of an untagged F_N 1),
// so a batch of neatness 0 is a scatter and one of neatness 1 keeps together twice as hard.
ItemBody neatBody(ItemBody body, double neatness) {
  const double k = neatness / (ResolvedParams{}.neatness * Tag{}.neatness);
  PatternWeights& w = body.params.patterns;
  w.positional *= k;
  w.orientationConformity *= k;
  w.boundaryAlignment *= k;
  return body;
}

// The warning for an amount beyond what the regions can hold, which is capped there.
std::string beyondCapacity(const std::string& amount, std::int64_t capacity) {
  return amount + " is more than the regions can hold (at most " + std::to_string(capacity) +
         " of this library's items), so " + std::to_string(capacity) + " are placed at most";
}

// 4b: each kept region's map (region_map.h) with the fixed clutter on it, and the items of its
// composition that fit under its clearance, which are all it is ever drawn.
class RegionMaps {
 public:
  // `maxPileHeight` in the scene's units bounds the piles on committed clutter (RegionMap).
  RegionMaps(const SceneAnalysis& analysis, const std::vector<SceneObject>& furniture, const Library& library,
             const TagSet& tags, const AnalysisSettings& settings, double maxPileHeight, const ItemScale& scale)
      : scale_(scale) {
    std::vector<Vec3> sizes;
    for (std::size_t n = 0; n < library.nodeCount(); ++n)
      if (library.isItem(static_cast<int>(n))) sizes.push_back(scale.leastSize(static_cast<int>(n)));
    const std::vector<AnalysedRegion>& regions = analysis.regions;
    items_.resize(regions.size());
    maps_.resize(regions.size());
    // Rays where the analysis measured clearance; none where it was told not to.
    const RayScene* rays = settings.clearanceRays > 0 ? analysis.rays.get() : nullptr;
    const double offset = rays ? 1e-5 * std::max(rays->bounds().diagonal(), 1e-9) : 0;
    for (std::size_t r = 0; r < regions.size(); ++r) {
      const Region& region = regions[r].region;
      std::vector<int> all;
      for (int node : tags.compositionFor(furniture[region.objectIndex].name, region.firstPolygon, library).nodes)
        itemsUnder(library, node, all);
      for (int item : all)
        if (scale.fitsUnder(item, regions[r].clearance)) items_[r].push_back(item);
    }
    detail::parallelFor(regions.size(), settings.threads, [&](std::size_t r) {
      const AnalysedRegion& a = regions[r];
      double margin = 0;  // the widest square roomFor looks for, which may hang over the edge
      for (int item : items_[r]) margin = std::max(margin, RegionMap::squareFor(scale.leastSize(item)));
      maps_[r].emplace(regionShape(a.region), a.region.bounds, regionMapCell(sizes, a.region.bounds), margin,
                       a.clearance, maxPileHeight, rays, offset);
    });
  }

  // What region r holds, of the items it may be drawn.
  std::int64_t capacity(std::size_t r) const {
    std::vector<Vec3> sizes;
    for (int item : items_[r]) sizes.push_back(scale_.leastSize(item));
    return maps_[r]->capacity(sizes);
  }
  // What each region holds, 0 where it has no weight: a count is capped at their sum.
  std::vector<std::int64_t> capacities(const SceneAnalysis& analysis) const {
    std::vector<std::int64_t> caps;
    for (std::size_t r = 0; r < analysis.regions.size(); ++r)
      caps.push_back(analysis.regions[r].score.weight > 0 ? capacity(r) : 0);
    return caps;
  }
  bool roomFor(std::size_t r, int item) const { return maps_[r]->roomFor(scale_.leastSize(item)); }
  const RegionMap& map(std::size_t r) const { return *maps_[r]; }
  // Whether any item region r may be drawn still has room on it.
  bool anyRoom(std::size_t r) const {
    return std::any_of(items_[r].begin(), items_[r].end(), [&](int item) { return roomFor(r, item); });
  }
  // A committed item, with its local `hull` (else its box), into every map it stands in: its
  // region's, and any it reaches over.
  void commit(const PhysicsWorld& world, int id, const std::vector<Vec3>& hull) {
    const OrientedBox& box = world.itemBox(id);
    std::vector<Vec3> points;
    for (const Vec3& p : hull) points.push_back(box.centre + box.rotation.rotate(p));
    if (hull.size() < 4) {
      const std::array<Vec3, 8> corners = box.corners();
      points.assign(corners.begin(), corners.end());
    }
    const bool carries = world.itemCarries(id);
    const RegionMap::Footprint footprint = RegionMap::Footprint::of(points);
    for (std::optional<RegionMap>& map : maps_) map->commit(footprint, id, carries);
  }

 private:
  const ItemScale& scale_;
  std::vector<std::optional<RegionMap>> maps_;
  std::vector<std::vector<int>> items_;
};

// The capacity analyseForClutter gives: the count a run with no fixed clutter is capped at.
std::int64_t holdingCapacity(const SceneAnalysis& analysis, const std::vector<SceneObject>& furniture,
                             const Library& library, const TagSet& tags, const AnalysisSettings& settings) {
  const ItemScale scale{library};
  // With no clutter committed the pile height bounds nothing.
  const RegionMaps maps(analysis, furniture, library, tags, settings, PlacementSettings{}.maxPileHeight, scale);
  const std::vector<std::int64_t> caps = maps.capacities(analysis);
  return std::accumulate(caps.begin(), caps.end(), std::int64_t{0});
}

// 5a: how much each kept region gets by weight: a count each, capped at what each region's map
// says it holds (a capped region's excess goes to the others by weight), or with a volume, a
// volume each.
void allocateAmounts(JobResult& result, const JobSettings& settings, const RegionMaps& maps,
                     std::vector<std::int64_t>& counts, std::vector<double>& volumes) {
  std::vector<double> weights;
  for (const AnalysedRegion& r : result.analysis.regions) weights.push_back(r.score.weight);
  if (weights.empty()) {
    result.warnings.push_back("no region can take clutter, so nothing was placed");
  } else if (settings.count) {
    const std::vector<std::int64_t> caps = maps.capacities(result.analysis);
    const std::int64_t capacity = std::accumulate(caps.begin(), caps.end(), std::int64_t{0});
    std::int64_t count = *settings.count;
    if (count > capacity) {
      result.warnings.push_back(beyondCapacity("count " + std::to_string(count), capacity));
      count = capacity;
    }
    counts = allocateCountsCapped(weights, count, caps);
  } else {
    volumes = allocateVolume(weights, *settings.volume);
  }
}

// 5b: each region's draws and batches, in region order, each with its batch's budget; what
// cannot be drawn under a region's clearance is rejected here.
std::vector<ItemJob> drawJobs(JobResult& result, const std::vector<SceneObject>& furniture, const Library& library,
                              const TagSet& tags, const JobSettings& settings, const ItemScale& scale,
                              const RegionMaps& maps, const std::vector<std::int64_t>& counts,
                              const std::vector<double>& volumes) {
  std::vector<ItemJob> jobs;
  std::int64_t capacity = 0;  // with a volume: the regions' own, at which each region's draws are capped
  bool capped = false;
  for (std::size_t r = 0; r < result.analysis.regions.size(); ++r) {
    const AnalysedRegion& region = result.analysis.regions[r];
    const std::string& object = furniture[region.region.objectIndex].name;
    const Tag& tag = tags.tagFor(object);
    const ResolvedComposition composition = tags.compositionFor(object, region.region.firstPolygon, library);
    auto fits = [&](int item) { return scale.fitsUnder(item, region.clearance); };
    Random random(deriveSeed(settings.analysis.seed, 0x5EED0000ull + r));
    std::vector<Draw> draws = counts.empty()
                                  ? drawItemsByVolume(composition, library, volumes[r], random, fits)
                                  : drawItems(composition, library, static_cast<std::size_t>(counts[r]), random, fits);
    if (counts.empty()) {
      const std::int64_t holds = maps.capacity(r);
      capacity += holds;
      if (static_cast<std::int64_t>(draws.size()) > holds) {
        draws.resize(static_cast<std::size_t>(holds));
        capped = true;
      }
    }
    carriersFirst(draws, library);
    const std::size_t wanted = counts.empty() ? draws.size() : static_cast<std::size_t>(counts[r]);
    for (std::size_t k = draws.size(); k < wanted; ++k)
      result.rejected.push_back(
          {"", object, region.region.firstPolygon, "no item of the composition fits the clearance"});
    // Budget per batch from its neatness O_N = mean(C_N) * F_N.
    std::map<int, std::pair<double, int>> neatness;
    for (const Draw& d : draws) {
      auto& n = neatness[d.batch];
      n.first += library.resolve(d.item).neatness;
      ++n.second;
    }
    for (const Draw& d : draws) {
      const auto& n = neatness[d.batch];
      const double o = n.first / n.second * tag.neatness;
      jobs.push_back({r, d, budgetFor(o, settings.minimumBudget, settings.maximumBudget), o});
    }
  }
  if (capped)
    result.warnings.push_back(beyondCapacity(detail::format("a volume of %g", *settings.volume, 0), capacity));
  return jobs;
}

// 6: the placement of the drawn items, one at a time, into `world`, with what one item's
// placement leaves for the next: batches, full regions and the regions' free area.
class PlacementPass {
 public:
  PlacementPass(JobResult& result, PhysicsWorld& world, Placer& placer, const PlacementSettings& placement,
                const std::vector<SceneObject>& furniture, const Library& library, const TagSet& tags,
                const JobSettings& settings, const ItemScale& scale, RegionMaps& maps, const std::vector<ItemJob>& jobs)
      : result_(result),
        world_(world),
        placer_(placer),
        placement_(placement),
        furniture_(furniture),
        library_(library),
        tags_(tags),
        settings_(settings),
        scale_(scale),
        maps_(maps) {
    const std::vector<AnalysedRegion>& regions = result.analysis.regions;
    for (std::size_t r = 0; r < regions.size(); ++r) {
      const AnalysedRegion& a = regions[r];
      sites_.push_back({&a.region, a.sampler.get(), regionShape(a.region), a.clearance, a.seenFrom, &maps.map(r)});
    }
    misses_.assign(regions.size(), 0);
    nextBatch_.assign(regions.size(), 0);
    for (const ItemJob& job : jobs) nextBatch_[job.region] = std::max(nextBatch_[job.region], job.draw.batch + 1);
    foreignMisses_ = misses_;
    for (const AnalysedRegion& r : regions) freeArea_.push_back(r.region.area);
    classes_.resize(regions.size());
    for (std::size_t r = 0; r < classes_.size(); ++r) {
      const Region& region = regions[r].region;
      compositions_.push_back(tags.compositionFor(furniture[region.objectIndex].name, region.firstPolygon, library));
      classes_[r] = compositions_.back().nodes;
    }
  }

  // Places drawn item `j` on its region, or on a fallback, or rejects it with the last reason.
  void place(std::size_t j, const ItemJob& job, Context* context) {
    current_ = j;
    std::vector<std::size_t> freest(freeArea_.size());
    for (std::size_t r = 0; r < freest.size(); ++r) freest[r] = r;
    std::stable_sort(freest.begin(), freest.end(),
                     [&](std::size_t a, std::size_t b) { return freeArea_[a] > freeArea_[b]; });
    std::vector<std::size_t> tries{job.region};
    for (std::size_t r : freest)
      if (tries.size() <= kFallbacks && r != job.region && misses_[r] < kFullAfter && foreignMisses_[r] < kFullAfter &&
          holds(r, job.draw.item) && scale_.fitsUnder(job.draw.item, result_.analysis.regions[r].clearance))
        tries.push_back(r);
    std::string lastReason;
    bool placed = false;
    for (std::size_t t = 0; t < tries.size() && !placed; ++t) {
      const std::size_t r = tries[t];
      if (misses_[r] >= kFullAfter) {
        lastReason = "region full";
        continue;
      }
      if (mapRefuses(r, job.draw.item, lastReason)) continue;
      placed = placeOn(j, job, t, r, lastReason, context);
      countTry(r, t == 0, placed);
    }
    if (!placed) {
      const Region& home = result_.analysis.regions[job.region].region;
      result_.rejected.push_back({library_.path(job.draw.item), furniture_[home.objectIndex].name, home.firstPolygon,
                                  lastReason.empty() ? "no eligible item to retry with" : lastReason});
    }
  }

  // 6b: each item rejected so far is drawn again, from the composition of the freest region not
  // yet full, until every region is full: a full shelf's share goes where there is room. A placed
  // one takes its rejection's place, so that placed and rejected still add up to the count.
  void topUp(std::size_t drawn, Context* context) {
    std::vector<RejectedRecord> rejected = std::move(result_.rejected);
    result_.rejected.clear();
    std::vector<bool> drawable(freeArea_.size(), true);  // false: nothing of its composition fits
    std::size_t k = 0;
    for (; k < rejected.size(); ++k) {
      checkCancelled(context);
      setProgress(context, static_cast<double>(k) / static_cast<double>(rejected.size()));
      std::optional<ItemJob> job;
      while (!job) {
        std::optional<std::size_t> freest;
        for (std::size_t r = 0; r < freeArea_.size(); ++r)
          if (drawable[r] && misses_[r] < kFullAfter && (!freest || freeArea_[r] > freeArea_[*freest])) freest = r;
        if (!freest) break;
        job = topUpJob(*freest, drawn + k);
        if (!job) drawable[*freest] = false;
      }
      if (!job) break;  // every region is full
      current_ = drawn + k;
      std::string reason;
      if (mapRefuses(job->region, job->draw.item, reason)) {
        result_.rejected.push_back(rejected[k]);
        continue;
      }
      const bool placed = placeOn(drawn + k, *job, 0, job->region, reason, context);
      countTry(job->region, true, placed);
      if (!placed) result_.rejected.push_back(rejected[k]);
    }
    result_.rejected.insert(result_.rejected.end(), rejected.begin() + static_cast<std::ptrdiff_t>(k), rejected.end());
  }

  const std::vector<int>& worldIds() const { return worldIds_; }

 private:
  // Whether region r's map has no room for the item, so that it spends no search there; with no
  // room for any item it may be drawn, the region is full for everyone.
  bool mapRefuses(std::size_t r, int item, std::string& lastReason) {
    if (maps_.roomFor(r, item)) return false;
    lastReason = kNoRoom;
    if (!maps_.anyRoom(r)) {
      declareFull(r, "its map has room for none of its items");
      misses_[r] = foreignMisses_[r] = kFullAfter;
    }
    return true;
  }

  // A try on region r: its own items fill it; others that fail there only stop it taking more others.
  void countTry(std::size_t r, bool own, bool placed) {
    if (placed) {
      misses_[r] = foreignMisses_[r] = 0;
      return;
    }
    if (own && misses_[r] + 1 == kFullAfter)
      declareFull(r, std::to_string(kFullAfter) + " of its items in a row found no pose");
    ++(own ? misses_[r] : foreignMisses_[r]);
  }

  // Records region r as full (once), before its misses say so.
  void declareFull(std::size_t r, std::string why) {
    if (misses_[r] >= kFullAfter) return;
    const Region& region = result_.analysis.regions[r].region;
    result_.fullRegions.push_back(
        {furniture_[region.objectIndex].name, region.firstPolygon, current_, result_.placed.size(), std::move(why)});
  }

  // One item drawn for region r, in a batch of its own (after the region's last), as drawJobs
  // would; nullopt when nothing of the composition fits its clearance.
  std::optional<ItemJob> topUpJob(std::size_t r, std::size_t j) {
    const AnalysedRegion& region = result_.analysis.regions[r];
    Random random(deriveSeed(settings_.analysis.seed, 0x70900000ull + j));
    const std::vector<Draw> draws = drawItems(compositions_[r], library_, 1, random,
                                              [&](int item) { return scale_.fitsUnder(item, region.clearance); });
    if (draws.empty()) return std::nullopt;
    Draw draw = draws[0];
    draw.batch = nextBatch_[r]++;
    const double neatness =
        library_.resolve(draw.item).neatness * tags_.tagFor(furniture_[region.region.objectIndex].name).neatness;
    return ItemJob{r, draw, budgetFor(neatness, settings_.minimumBudget, settings_.maximumBudget), neatness};
  }

  // A job's batch on region r: its draw's on its home region; elsewhere one of its own there, after
  // r's draws, which the items of its home batch that go to r share. Before, a fallback took the
  // batch of r's draws with its home batch's number: unrelated items, whose kind it then set.
  int batchOn(std::size_t r, const ItemJob& job) {
    if (r == job.region) return job.draw.batch;
    const auto [spill, added] = spills_.try_emplace({r, job.region, job.draw.batch}, nextBatch_[r]);
    if (added) ++nextBatch_[r];
    return spill->second;
  }

  // Whether region r's composition holds the item's class.
  bool holds(std::size_t r, int item) const {
    return std::any_of(classes_[r].begin(), classes_[r].end(), [&](int cls) { return isOf(item, cls); });
  }

  // The class a job's picks come from in its home region r: the kind of its batch there, batchNo
  // (batchKind of the last placed item), where the batch has placed one, else the draw's class.
  // The draws chose each kind from the item drawn before, and a retry may have placed another
  // pick: after a glass drawn and a book placed in its stead, the next draw was anything. On the
  // shared room at 150, seeds 1-6, items on their own kind went from 21 to 27 with this.
  int pickClass(std::size_t r, int batchNo, const ItemJob& job) const {
    const auto last = batchLast_.find({r, batchNo});
    return last == batchLast_.end() ? job.draw.classNode : batchKind(library_, last->second.first, last->second.second);
  }

  // Whether `item` is of class `cls` (or is it).
  bool isOf(int item, int cls) const {
    for (int n = item; n >= 0; n = library_.parent(n))
      if (n == cls) return true;
    return false;
  }

  // Try `t` of item `j`, on region `r`: the item, then on its own region other picks of its class.
  bool placeOn(std::size_t j, const ItemJob& job, std::size_t t, std::size_t r, std::string& lastReason,
               Context* context) {
    const AnalysedRegion& region = result_.analysis.regions[r];
    const std::string& object = furniture_[region.region.objectIndex].name;
    Random picks(deriveSeed(settings_.analysis.seed, 0xA11C0000ull + j + (t << 40)));
    const auto fits = [&](int candidate) { return scale_.fitsUnder(candidate, region.clearance); };
    // Elsewhere the item itself, once; at home its picks and retries keep to its batch's kind.
    const int batchNo = batchOn(r, job);
    const int cls = t == 0 ? pickClass(r, batchNo, job) : job.draw.classNode;
    int item = job.draw.item;
    if (!isOf(item, cls)) {
      const int pick = library_.pickItem(cls, picks, fits);
      if (pick >= 0) item = pick;
    }
    const int retries = t == 0 ? settings_.retries : 0;
    for (int attempt = 0; attempt <= retries && item >= 0; ++attempt) {
      const ItemBody body = neatBody(itemBody(library_, item, scale_(item)), job.neatness);
      std::vector<OrientedBox> mates;
      std::vector<char> carrying;
      for (int id : batchMembers_[{r, batchNo}]) {
        mates.push_back(world_.itemBox(id));
        carrying.push_back(world_.itemCarries(id));
      }
      std::vector<OrientedBox> kin;
      for (const auto& [id, placed] : regionPlaced_[r])
        if (library_.parent(placed) == library_.parent(item) && world_.itemCarries(id))
          kin.push_back(world_.itemBox(id));
      const BatchState batch(std::move(mates), job.neatness, std::move(kin), std::move(carrying));
      const std::uint64_t seed = deriveSeed(
          settings_.analysis.seed, (static_cast<std::uint64_t>(j) << 8) | static_cast<unsigned>(attempt) | (t << 48));
      // A fallback, or a region where the last item found no pose, is a second chance: it gets
      // fewer settles before it is given up. A retry is another pick, which may fit where the
      // first did not: it gets the full count.
      const bool second = t > 0 || (attempt == 0 && misses_[r] > 0);
      const int giveUp = second ? placement_.failedSettlesOnSecondChance : 0;
      const PlacementOutcome outcome = placer_.place(body, sites_[r], batch, job.budget, seed, context, giveUp);
      result_.candidatesEvaluated += outcome.candidatesEvaluated;
      result_.candidatesSettled += outcome.candidatesSettled;
      result_.posesPredicted += outcome.posesPredicted;
      ++result_.searches;
      result_.searchesFailed += outcome.placed ? 0 : 1;
      if (!outcome.placed) {
        lastReason = outcome.reason;
        // Retry with another pick of the same class.
        item = library_.pickItem(cls, picks, fits);
        continue;
      }
      // Piles are of one kind: an item on another kind carries nothing, so that a pad on a
      // storage box takes no sticky note or glass. A kind holds its subkinds: in a class of
      // stationery, a book on its pads still carries.
      Body spawn = outcome.spawn;
      const int under =
          placer_.itemUnder({outcome.settled.pose.position, outcome.settled.pose.rotation, spawn.box.halfExtents});
      if (const auto u = placedItems_.find(under);
          u != placedItems_.end() && !isOf(item, library_.parent(u->second)) && !isOf(u->second, library_.parent(item)))
        spawn.carries.fill(false);
      const int id = world_.commit(spawn, outcome.settled);
      placedItems_[id] = item;
      maps_.commit(world_, id, outcome.spawn.hull);
      batchMembers_[{r, batchNo}].push_back(id);
      batchLast_[{r, batchNo}] = {item, job.draw.classNode};
      regionPlaced_[r].push_back({id, item});
      freeArea_[r] -= footprintArea(world_.itemBox(id));
      result_.placed.push_back(record(item, object, region, batchNo, outcome));
      worldIds_.push_back(id);
      return true;
    }
    return false;
  }

  // The record of a placed item; its pose and matrix are written after the final settle.
  PlacedRecord record(int item, const std::string& object, const AnalysedRegion& region, int batchNo,
                      const PlacementOutcome& outcome) const {
    PlacedRecord record;
    record.item = item;
    record.itemPath = library_.path(item);
    record.regionObject = object;
    record.regionPolygon = region.region.firstPolygon;
    record.batch = batchNo;
    record.evaluation = outcome.evaluation;
    record.settleSteps = outcome.settled.steps;
    record.scale = outcome.scale;
    return record;
  }

  JobResult& result_;
  PhysicsWorld& world_;
  Placer& placer_;
  const PlacementSettings& placement_;
  const std::vector<SceneObject>& furniture_;
  const Library& library_;
  const TagSet& tags_;
  const JobSettings& settings_;
  const ItemScale& scale_;
  RegionMaps& maps_;
  std::vector<RegionSite> sites_;
  std::vector<int> worldIds_;                                             // per placed record
  std::size_t current_ = 0;                                               // the item being placed
  std::map<std::pair<std::size_t, int>, std::vector<int>> batchMembers_;  // (region, batch) -> world ids
  std::map<int, int> placedItems_;  // world id -> library item, of the items placed here
  // (region, batch) -> the library item placed last and the composition class of its draw
  std::map<std::pair<std::size_t, int>, std::pair<int, int>> batchLast_;
  std::vector<int> nextBatch_;  // per region, the number of the next batch of its own
  // (fallback region, home region, home batch) -> the batch on the fallback region (batchOn)
  std::map<std::tuple<std::size_t, std::size_t, int>, int> spills_;
  std::map<std::size_t, std::vector<std::pair<int, int>>> regionPlaced_;  // region -> (world id, item), as placed
  // Its own items in a row that found no pose, per region: at kFullAfter the region is full, and
  // the rest of its items go elsewhere or are rejected at once instead of each spending a search
  // on it. foreignMisses counts others' items that failed there as a fallback.
  std::vector<int> misses_, foreignMisses_;
  // Where an item finds no pose on its own region it may go to one of kFallbacks others that
  // hold its class, the freest first (area less the footprints placed on it): a shelf's
  // clearance or a full desk is no reason to drop it.
  std::vector<double> freeArea_;
  std::vector<ResolvedComposition> compositions_;  // per region
  std::vector<std::vector<int>> classes_;          // their nodes
};

// 7: a final settle of everything confirms it rests; the output takes its final poses. What
// moved is settled again where it came to; what still moves then is taken out and reported,
// up to kFinalPasses times, so no item is written that is not at rest.
void settleAndWrite(JobResult& result, PhysicsWorld& world, const std::vector<int>& worldIds, const Library& library,
                    const JobSettings& settings, Context* context) {
  checkCancelled(context);
  const auto settle = [&](int pass) {
    constexpr double kEach = (1 - kTopUpDone) / (1 + kFinalPasses);
    const ProgressSpan span(context, kTopUpDone + pass * kEach, kTopUpDone + (pass + 1) * kEach);
    return world.finalSettle(settings.finalSettleSeconds, settings.finalTolerance, context);
  };
  std::vector<int> moved = settle(0);
  const std::vector<int> unsettledIds = moved;
  std::vector<char> removed(world.itemCount(), 0);  // 1: did not come to rest, 2: turned out of its range
  // A settle may push an item out of its class's yaw range: it is taken out, and the next pass
  // settles what it held.
  const auto removeTurned = [&] {
    bool any = false;
    for (std::size_t i = 0; i < result.placed.size(); ++i) {
      const int id = worldIds[i];
      if (removed[static_cast<std::size_t>(id)] ||
          withinYawRange(library.resolve(result.placed[i].item).yawRange, world.itemPose(id).rotation))
        continue;
      world.remove(id);
      removed[static_cast<std::size_t>(id)] = 2;
      any = true;
    }
    return any;
  };
  bool changed = removeTurned() || !moved.empty();
  for (int pass = 0; pass < kFinalPasses && changed; ++pass) {
    moved = settle(pass + 1);
    for (int id : moved) {
      world.remove(id);
      removed[static_cast<std::size_t>(id)] = 1;
    }
    changed = removeTurned() || !moved.empty();
  }
  std::vector<PlacedRecord> written;
  for (std::size_t i = 0; i < result.placed.size(); ++i) {
    PlacedRecord& record = result.placed[i];
    if (const char why = removed[static_cast<std::size_t>(worldIds[i])]) {
      result.rejected.push_back({record.itemPath, record.regionObject, record.regionPolygon,
                                 why == 1 ? "did not come to rest in the final settle"
                                          : "turned out of its class's yaw range in the final settle"});
      continue;
    }
    record.pose = world.itemPose(worldIds[i]);
    record.transform = originMatrix(record.pose, library.shape(record.item).centreOffset, record.scale);
    if (std::find(unsettledIds.begin(), unsettledIds.end(), worldIds[i]) != unsettledIds.end())
      result.unsettled.push_back(static_cast<int>(written.size()));
    written.push_back(std::move(record));
  }
  result.placed = std::move(written);
  if (!result.unsettled.empty())
    result.warnings.push_back(std::to_string(result.unsettled.size()) +
                              " items moved in the final settle, and came to rest where they are written");
  const std::size_t dropped = std::count(removed.begin(), removed.end(), 1);
  if (dropped)
    result.warnings.push_back(std::to_string(dropped) +
                              " items did not come to rest in the final settle and were removed");
  const std::size_t turned = std::count(removed.begin(), removed.end(), 2);
  if (turned)
    result.warnings.push_back(std::to_string(turned) +
                              " items were turned out of their class's yaw range in the final settle and were removed");
}

JobResult placeInNotionalUnits(const std::vector<SceneObject>& furniture, const Library& library, const TagSet& tags,
                               const JobSettings& settings, Context* context) {
  JobResult result;
  result.seed = settings.analysis.seed;
  tags.validate(&library, result.warnings);
  if (library.itemCount(Library::kRoot) == 0) throw InvalidInput("the clutter library has no items");
  checkFixedReach(furniture, settings);
  if (context) context->restartProgress();

  // 1-4: regions and weights, then the tags' attraction and overrides (once, as Find Regions).
  auto start = Clock::now();
  {
    const ProgressSpan first(context, 0.0, kAnalysisDone);  // the analysis reports its own 0 to 1
    result.analysis = analyseInNotionalUnits(furniture, tags, &library, settings.analysis, result.warnings, context);
  }
  result.timings["regions"] = seconds(start);
  setProgress(context, kAnalysisDone);

  // 5: the world with the fixed clutter, the regions' maps, then allocation, draws and batches.
  start = Clock::now();
  const ItemScale scale{library};
  PhysicsSettings physics = settings.physics;
  physics.gridCell = neighbourhoodCell(library, scale);
  PhysicsWorld world(furniture, physics);
  for (const auto& [spawn, settled] : settings.fixed) world.commit(spawn, settled);
  RegionMaps maps(result.analysis, furniture, library, tags, settings.analysis, settings.placement.maxPileHeight,
                  scale);
  for (std::size_t id = 0; id < settings.fixed.size(); ++id)
    maps.commit(world, static_cast<int>(id), settings.fixed[id].first.hull);
  std::vector<std::int64_t> counts;
  std::vector<double> volumes;
  allocateAmounts(result, settings, maps, counts, volumes);
  const std::vector<ItemJob> jobs = drawJobs(result, furniture, library, tags, settings, scale, maps, counts, volumes);
  result.timings["allocation"] = seconds(start);

  // 6: placement, one item at a time.
  start = Clock::now();
  const RayScene& rays = *result.analysis.rays;  // the analysis's, of the same geometry
  Placer placer(world, rays, settings.placement);
  PlacementPass pass(result, world, placer, settings.placement, furniture, library, tags, settings, scale, maps, jobs);
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    checkCancelled(context);
    const auto itemStart = Clock::now();
    pass.place(j, jobs[j], context);
    result.itemSeconds.push_back(seconds(itemStart));
    setProgress(context, kAnalysisDone + (kPlacementDone - kAnalysisDone) * static_cast<double>(j + 1) /
                                             static_cast<double>(jobs.size()));
  }
  {
    const ProgressSpan span(context, kPlacementDone, kTopUpDone);
    pass.topUp(jobs.size(), context);
  }
  result.timings["placement"] = seconds(start);
  result.physics = world.stats();

  // 7: the final settle, and the records written in the poses it leaves.
  start = Clock::now();
  settleAndWrite(result, world, pass.worldIds(), library, settings, context);
  result.timings["final_settle"] = seconds(start);
  setProgress(context, 1.0);
  return result;
}

}  // namespace

SceneAnalysis analyseForClutter(const std::vector<SceneObject>& objects, const TagSet& tags, const Library* library,
                                const AnalysisSettings& settings, std::vector<std::string>& warnings,
                                Context* context) {
  settings.validate();
  const auto analyse = [&](const std::vector<SceneObject>& notional, const AnalysisSettings& inNotional) {
    SceneAnalysis analysis = analyseInNotionalUnits(notional, tags, library, inNotional, warnings, context);
    if (library) analysis.capacity = holdingCapacity(analysis, notional, *library, tags, inNotional);
    return analysis;
  };
  const SceneUnits units(objects, settings.sceneScale);
  if (units.identity()) return analyse(objects, settings);
  SceneAnalysis analysis = analyse(units.toNotional(objects), settings);
  units.toScene(analysis, objects);
  return analysis;
}

JobSettings toNotional(const SceneUnits& units, JobSettings settings) {
  const double scale = units.scale();
  for (Attractor& a : settings.placement.attractors) {
    a.centre = units.toNotional(a.centre);
    a.radius /= scale;
    a.falloff /= scale;
  }
  // Clutter kept from before (a redo): its world box, shape and rest pose, every length of them.
  for (auto& [body, settled] : settings.fixed) {
    body.box.centre = units.toNotional(body.box.centre);
    body.box.halfExtents = body.box.halfExtents / scale;
    for (Vec3& p : body.hull) p = p / scale;
    body.collider.radius /= scale;
    body.collider.massCentre = body.collider.massCentre / scale;
    settled.pose.position = units.toNotional(settled.pose.position);
    settled.penetration /= scale;
    settled.supportMargin /= scale;
    settled.supportHeight /= scale;
    settled.lineMargin /= scale;
    for (Pose& p : settled.wokenPoses) p.position = units.toNotional(p.position);
    for (Movement& m : settled.moved) m.translation /= scale;
  }
  return settings;
}

void toScene(const SceneUnits& units, JobResult& result, const std::vector<SceneObject>& sceneObjects) {
  units.toScene(result.analysis, sceneObjects);
  const double scale = units.scale();
  for (PlacedRecord& p : result.placed) {
    p.pose.position = units.toScene(p.pose.position);
    p.scale *= scale;
    // Row-major 4 x 4: the turn and the item's own scale grow by the scene's scale; the
    // translation is a point.
    std::array<double, 16>& m = p.transform;
    for (int row = 0; row < 3; ++row)
      for (int column = 0; column < 3; ++column) m[static_cast<std::size_t>(4 * row + column)] *= scale;
    const Vec3 origin = units.toScene(Vec3{m[3], m[7], m[11]});
    m[3] = origin.x;
    m[7] = origin.y;
    m[11] = origin.z;
  }
}

JobResult placeClutter(std::vector<SceneObject> furniture, const Library& library, const TagSet& tags,
                       const JobSettings& settings, Context* context) {
  settings.validate();
  const SceneUnits units(furniture, settings.analysis.sceneScale);
  if (units.identity()) return placeInNotionalUnits(furniture, library, tags, settings, context);
  JobResult result =
      placeInNotionalUnits(units.toNotional(furniture), library, tags, toNotional(units, settings), context);
  toScene(units, result, furniture);
  return result;
}

}  // namespace clutter
