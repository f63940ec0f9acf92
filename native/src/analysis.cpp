#include "clutter/analysis.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "clutter/errors.h"
#include "detail/format.h"
#include "detail/parallel.h"
#include "shells.h"
#include "visibility.h"

namespace clutter {

namespace {

// The smallest hemisphere about the region's centroid that encloses the chosen bounds.
double hemisphereRadius(const Region& region, const Bounds& b) {
  const Vec3& c = region.centroid;
  const Vec3 far{std::fmax(c.x - b.min.x, b.max.x - c.x), std::fmax(c.y - b.min.y, b.max.y - c.y),
                 std::fmax(c.z - b.min.z, b.max.z - c.z)};
  return length(far);
}

// The furniture a region belongs to: its own object, joined with any furniture object of
// comparable size whose bounds contain the region (a carcass around separate drawer or shelf
// objects). Obstacles and room shells never join (`joins` is false for them), nor do much larger
// containers, or every hemisphere would sit outside the walls.
Bounds furnitureBounds(const Region& region, const std::vector<Bounds>& objects, const std::vector<bool>& joins) {
  constexpr double kAssemblyScale = 4.0;
  Bounds out = objects[region.objectIndex];
  const double limit = kAssemblyScale * std::max(out.diagonal(), region.bounds.diagonal());
  const Vec3& c = region.centroid;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Bounds& b = objects[i];
    if (i == region.objectIndex || !joins[i] || b.diagonal() > limit) continue;
    const double margin = 1e-6 * b.diagonal();
    if (c.x >= b.min.x - margin && c.x <= b.max.x + margin && c.y >= b.min.y - margin && c.y <= b.max.y + margin &&
        c.z >= b.min.z - margin && c.z <= b.max.z + margin)
      out.extend(b);
  }
  return out;
}

Bounds hemisphereBounds(HemisphereMode mode, const Region& region, const std::vector<Bounds>& objects,
                        const std::vector<bool>& joins, const Bounds& scene) {
  switch (mode) {
    case HemisphereMode::Local:
      return region.bounds;
    case HemisphereMode::Furniture:
      return furnitureBounds(region, objects, joins);
    case HemisphereMode::Scene:
      return scene;
  }
  return scene;
}

void addToRays(RayScene& rays, const SceneObject& o, const Context* context) {
  if (o.mesh.triangles.empty())
    rays.addMesh(o.mesh.vertices, triangulate(o.mesh, context), context);
  else
    rays.addMesh(o.mesh.vertices, o.mesh.triangles, context);  // not through ?:, which would copy them
}

// The shells' floor: their highest region no higher than the lowest furniture, else the scene's
// lowest point.
double floorLevel(const std::vector<AnalysedRegion>& regions, const std::vector<Bounds>& objects,
                  const std::vector<bool>& shell, double tolerance) {
  double lowest = INFINITY, furnitureLowest = INFINITY;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    lowest = std::fmin(lowest, objects[i].min.z);
    if (!shell[i]) furnitureLowest = std::fmin(furnitureLowest, objects[i].min.z);
  }
  if (!std::isfinite(furnitureLowest)) furnitureLowest = lowest;
  double level = -INFINITY;
  for (const AnalysedRegion& a : regions)
    if (shell[a.region.objectIndex] && a.region.centroid.z <= furnitureLowest + tolerance)
      level = std::fmax(level, a.region.centroid.z);
  return std::isfinite(level) ? level : lowest;
}

// Room shells carry no regions but their floor, and only when asked. Surfaces just above the
// floor under furniture that rises higher (foot bars, stretchers, a bottom board) carry nothing
// by default; a flat object's own top (a tray, a rug, a lone plane) is kept.
void dropShellAndLowRegions(const std::vector<AnalysedRegion>& regions, const std::vector<Bounds>& objects,
                            const std::vector<bool>& shell, double floor, double tolerance,
                            const AnalysisSettings& settings, std::vector<RegionScore>& scores) {
  const double minHeight = settings.minHeightAboveFloor;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (!scores[i].dropReason.empty()) continue;
    const double height = regions[i].region.centroid.z - floor;
    if (shell[regions[i].region.objectIndex]) {
      if (std::fabs(height) > tolerance)
        scores[i].dropReason = "part of a room shell (a wall's or ceiling's top), not furniture";
      else if (!settings.floorRegions)
        scores[i].dropReason = "the room's floor (floor_regions is off)";
    } else if (height < minHeight && objects[regions[i].region.objectIndex].max.z - floor > minHeight) {
      scores[i].dropReason =
          detail::format("height %.3g above the floor is below min_height_above_floor %.3g", height, minHeight);
    }
  }
}

}  // namespace

void moveDropped(SceneAnalysis& analysis) {
  std::vector<AnalysedRegion> kept, dropped;
  for (AnalysedRegion& r : analysis.regions) {
    if (r.score.dropReason.empty()) {
      kept.push_back(std::move(r));
      continue;
    }
    r.score.weight = 0;  // as weighRegions leaves every region it drops
    r.sampler.reset();
    dropped.push_back(std::move(r));
  }
  auto byId = [](const AnalysedRegion& a, const AnalysedRegion& b) {
    return std::make_pair(a.region.objectIndex, a.region.firstPolygon) <
           std::make_pair(b.region.objectIndex, b.region.firstPolygon);
  };
  std::vector<AnalysedRegion> all;
  std::merge(std::make_move_iterator(analysis.dropped.begin()), std::make_move_iterator(analysis.dropped.end()),
             std::make_move_iterator(dropped.begin()), std::make_move_iterator(dropped.end()), std::back_inserter(all),
             byId);
  analysis.regions = std::move(kept);
  analysis.dropped = std::move(all);
}

std::vector<std::vector<Region>> findSceneRegions(const std::vector<SceneObject>& objects, double phiDegrees,
                                                  double weldTolerance, int threads, Context* context) {
  const double phi = phiDegrees * M_PI / 180.0;
  std::vector<std::vector<Region>> perObject(objects.size());
  detail::parallelFor(objects.size(), threads, [&](std::size_t i) {
    checkCancelled(context);
    const EdgeMesh edges(objects[i].mesh, weldTolerance, context);
    perObject[i] = findRegions(objects[i].mesh, edges, static_cast<Index>(i), phi, context);
  });
  return perObject;
}

namespace {

// What measuring the regions sees: every object for clearance, the objects less the room
// shells for visibility, and which objects' bounds join a region's hemisphere.
struct RegionViews {
  const RayScene& rays;
  const RayScene& seen;
  const std::vector<Bounds>& objectBounds;
  const std::vector<bool>& joins;
};

// Each kept region's sampler, visibility and clearance, on `settings.threads` threads.
void measureRegions(std::vector<AnalysedRegion>& all, std::vector<RegionScore>& scores,
                    const std::vector<SceneObject>& objects, const RegionViews& views, const AnalysisSettings& settings,
                    Context* context) {
  const Bounds& sceneBounds = views.seen.bounds().empty() ? views.rays.bounds() : views.seen.bounds();
  const double offset = 1e-5 * std::max(sceneBounds.diagonal(), 1e-9);
  const std::vector<Vec3> spiral = hemisphereSpiral(settings.weighting.visibilityRays);
  std::atomic<std::size_t> done{0};
  detail::parallelFor(all.size(), settings.threads, [&](std::size_t i) {
    if (!scores[i].dropReason.empty()) return;
    checkCancelled(context);
    AnalysedRegion& a = all[i];
    auto sampler = std::make_shared<RegionSampler>(objects[a.region.objectIndex].mesh, a.region, context);
    // Each region's streams depend on its stable id alone, not on scheduling.
    const std::uint64_t id = (static_cast<std::uint64_t>(a.region.objectIndex) << 32) | a.region.firstPolygon;
    Random random(deriveSeed(settings.seed, id));
    if (sampler->area() > 0) {
      const VisibilityQuery query{
          a.region.centroid,
          std::max(hemisphereRadius(a.region, hemisphereBounds(settings.hemisphere, a.region, views.objectBounds,
                                                               views.joins, sceneBounds)),
                   10 * offset),
          settings.weighting.visibilityRays, offset};
      const Sight sight = regionSight(views.seen, *sampler, a.region.normal, query, spiral, random);
      a.visibility = sight.visibility;
      a.clearance = regionClearance(views.rays, *sampler, settings.clearanceRays, offset, random);
      a.seenFrom = sight.seenFrom;
      if (&views.seen != &views.rays) {
        // Against the room too, which blocks the view from behind a wall that the visibility
        // leaves out; on a stream of its own, so the visibility and clearance draw as before.
        Random sideRandom(deriveSeed(settings.seed, ~id));
        a.seenFrom = regionSight(views.rays, *sampler, a.region.normal, query, spiral, sideRandom).seenFrom;
      }
    } else {
      a.visibility = 0;
    }
    if (settings.clearanceRays == 0) a.clearance = std::numeric_limits<double>::infinity();
    scores[i].visibility = a.visibility;
    a.sampler = std::move(sampler);
    setProgress(context, 0.5 + 0.5 * static_cast<double>(++done) / static_cast<double>(all.size()));
  });
}

// Where the ray tracer's 32-bit floats resolve a millimetre: beyond 2^14 m from the scene's centre
// they step 2 mm or more, and at 3e7 m, 4 m, so clutter floats, cuts in or finds no pose.
constexpr double kRayReach = 16384;  // m

// What the analysis can tell the caller of its input before it runs: objects beyond the ray
// tracer's reach, and given triangles that leave part of the polygons open (clutter finds no
// surface there: the triangles are what the rays and the physics see).
void warnOfInput(const std::vector<SceneObject>& objects, std::vector<std::string>& warnings) {
  std::size_t beyond = 0;
  double farthest = 0;
  const SceneObject* far = nullptr;
  for (const SceneObject& o : objects) {
    const Bounds b = o.mesh.bounds();
    if (b.empty()) continue;
    double reach = 0;
    for (int k = 0; k < 3; ++k) reach = std::max({reach, std::fabs(b.min[k]), std::fabs(b.max[k])});
    if (reach < kRayReach) continue;
    ++beyond;
    if (reach > farthest) {
      farthest = reach;
      far = &o;
    }
  }
  if (far)
    warnings.push_back(
        std::to_string(beyond) + " objects lie beyond " +
        detail::format("%g m of the scene's centre (the farthest, '", kRayReach, 0) + far->name +
        detail::format("', %g m out), where the ray tracer resolves only %g m: clutter on them may float, "
                       "cut in or find no pose",
                       farthest, std::ldexp(1.0, std::ilogb(farthest) - 23)));
  for (const SceneObject& o : objects) {
    const PolygonMesh& m = o.mesh;
    if (m.triangles.empty()) continue;
    const auto area = [&](const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * length(cross(b - a, c - a)); };
    double polygons = 0, triangles = 0;
    for (std::size_t p = 0; p < m.loopStart.size(); ++p) {
      Vec3 twice;  // Newell's sum: twice the vector area of a planar polygon
      for (Index i = 0; i < m.loopTotal[p]; ++i)
        twice = twice + cross(m.vertices[m.corner(p, i)], m.vertices[m.corner(p, (i + 1) % m.loopTotal[p])]);
      polygons += 0.5 * length(twice);
    }
    for (const Triangle& t : m.triangles) triangles += area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
    if (triangles < 0.99 * polygons)
      warnings.push_back(
          "object '" + o.name +
          detail::format("': its triangles cover %.0f%% of its polygons' area (%.0f%% left open): clutter "
                         "finds no surface there",
                         100 * triangles / polygons, 100 - 100 * triangles / polygons));
  }
}

}  // namespace

SceneAnalysis analyseScene(const std::vector<SceneObject>& objects, const AnalysisSettings& settings,
                           Context* context) {
  settings.validate();
  if (objects.empty()) throw InvalidInput("the scene has no objects");
  for (const SceneObject& o : objects) {
    o.mesh.validate(o.name);
    if (!std::isfinite(o.attraction) || o.attraction < 0)
      throw InvalidInput("object '" + o.name + "': attraction must be finite and >= 0");
  }
  if (context) context->restartProgress();

  std::vector<std::vector<Region>> perObject =
      findSceneRegions(objects, settings.phiDegrees, settings.weldTolerance, settings.threads, context);
  std::vector<Bounds> objectBounds(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) objectBounds[i] = objects[i].mesh.bounds();
  checkCancelled(context);
  setProgress(context, 0.3);
  constexpr double kShellTolerance = 0.02;  // feet sunk into a floor, a gap under a ceiling
  const std::vector<bool> shell = findRoomShells(objectBounds, kShellTolerance);
  std::vector<bool> joins(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) joins[i] = !shell[i] && objects[i].attraction > 0;

  std::vector<AnalysedRegion> all;
  for (auto& list : perObject)
    for (Region& r : list) {
      AnalysedRegion a;
      a.score.area = r.area;
      a.score.attraction = objects[r.objectIndex].attraction;
      a.region = std::move(r);
      all.push_back(std::move(a));
    }
  std::vector<RegionScore> scores(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) scores[i] = all[i].score;
  dropSmallRegions(scores, settings.weighting);
  const double floor = floorLevel(all, objectBounds, shell, kShellTolerance);
  dropShellAndLowRegions(all, objectBounds, shell, floor, kShellTolerance, settings, scores);

  // One ray scene of ALL geometry, so that one object can hide another's regions, for clearance
  // and later queries. Visibility leaves the room shells out, so that a room changes no verdict.
  auto scene = std::make_shared<RayScene>();
  for (const SceneObject& o : objects) addToRays(*scene, o, context);
  scene->commit(context);
  std::shared_ptr<RayScene> seen = scene;
  if (std::find(shell.begin(), shell.end(), true) != shell.end()) {
    seen = std::make_shared<RayScene>();
    for (std::size_t i = 0; i < objects.size(); ++i)
      if (!shell[i]) addToRays(*seen, objects[i], context);
    seen->commit(context);
  }
  checkCancelled(context);
  setProgress(context, 0.5);
  measureRegions(all, scores, objects, {*scene, *seen, objectBounds, joins}, settings, context);
  checkCancelled(context);
  weighRegions(scores, settings.weighting);

  SceneAnalysis result;
  result.rays = std::move(scene);
  result.floorLevel = floor;
  for (std::size_t i = 0; i < shell.size(); ++i)
    if (shell[i]) result.shells.push_back(static_cast<Index>(i));
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i].score = scores[i];
    if (scores[i].dropReason.empty()) {
      result.regions.push_back(std::move(all[i]));
    } else {
      all[i].sampler.reset();
      result.dropped.push_back(std::move(all[i]));
    }
  }
  warnOfInput(objects, result.warnings);
  if (result.regions.empty()) result.warnings.push_back("no region passed the area and visibility thresholds");
  setProgress(context, 1.0);
  return result;
}

}  // namespace clutter
