#include "clutter/analysis.h"

#include <cmath>
#include <limits>

#include "clutter/errors.h"
#include "clutter/visibility.h"
#include "detail/parallel.h"

namespace clutter {

void AnalysisSettings::validate() const {
  if (!(phiDegrees > 0 && phiDegrees < 90))
    throw InvalidInput("phi_degrees must lie strictly between 0 and 90, got " + std::to_string(phiDegrees));
  if (!(weighting.notionalMinArea >= 0) || !std::isfinite(weighting.notionalMinArea))
    throw InvalidInput("min_area must be finite and >= 0");
  if (!(weighting.sceneScale > 0) || !std::isfinite(weighting.sceneScale))
    throw InvalidInput("scene_scale must be finite and > 0");
  if (!(weighting.visibilityThreshold >= 0 && weighting.visibilityThreshold <= 1))
    throw InvalidInput("visibility_threshold must lie in [0, 1]");
  if (weighting.visibilityRays < 0 || weighting.visibilityRays > 100000)
    throw InvalidInput("visibility_rays must lie in [0, 100000]");
  if (clearanceRays < 0 || clearanceRays > 100000) throw InvalidInput("clearance_rays must lie in [0, 100000]");
  if (threads < 0 || threads > 1024) throw InvalidInput("threads must lie in [0, 1024] (0: one per core)");
  if (!(weldTolerance >= 0 && weldTolerance < 0.1)) throw InvalidInput("weld_tolerance must lie in [0, 0.1)");
}

namespace {

// The smallest hemisphere about the region's centroid that encloses the chosen bounds.
double hemisphereRadius(const Region& region, const Bounds& b) {
  const Vec3& c = region.centroid;
  const Vec3 far{std::fmax(c.x - b.min.x, b.max.x - c.x), std::fmax(c.y - b.min.y, b.max.y - c.y),
                 std::fmax(c.z - b.min.z, b.max.z - c.z)};
  return length(far);
}

// The furniture a region belongs to: its own object, joined with any object of comparable size
// whose bounds contain the region (a carcass around separate drawer or shelf objects). Much
// larger containers, such as a room shell, are left out, or every hemisphere would sit outside
// the walls.
Bounds furnitureBounds(const Region& region, const std::vector<Bounds>& objects) {
  constexpr double kAssemblyScale = 4.0;
  Bounds out = objects[region.objectIndex];
  const double limit = kAssemblyScale * std::max(out.diagonal(), region.bounds.diagonal());
  const Vec3& c = region.centroid;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Bounds& b = objects[i];
    if (i == region.objectIndex || b.diagonal() > limit) continue;
    const double margin = 1e-6 * b.diagonal();
    if (c.x >= b.min.x - margin && c.x <= b.max.x + margin && c.y >= b.min.y - margin && c.y <= b.max.y + margin &&
        c.z >= b.min.z - margin && c.z <= b.max.z + margin)
      out.extend(b);
  }
  return out;
}

Bounds hemisphereBounds(HemisphereMode mode, const Region& region, const std::vector<Bounds>& objects,
                        const Bounds& scene) {
  switch (mode) {
    case HemisphereMode::Local: return region.bounds;
    case HemisphereMode::Furniture: return furnitureBounds(region, objects);
    case HemisphereMode::Scene: return scene;
  }
  return scene;
}

}  // namespace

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

  // One ray scene of ALL geometry, so that one object can hide another's regions.
  auto scene = std::make_shared<RayScene>();
  RayScene& rays = *scene;
  for (const SceneObject& o : objects) {
    if (o.mesh.triangles.empty())
      rays.addMesh(o.mesh.vertices, triangulate(o.mesh));
    else
      rays.addMesh(o.mesh.vertices, o.mesh.triangles);  // not through ?:, which would copy them
  }
  rays.commit(context);
  checkCancelled(context);
  setProgress(context, 0.5);

  const Bounds& sceneBounds = rays.bounds();
  const double offset = 1e-5 * std::max(sceneBounds.diagonal(), 1e-9);
  const std::vector<Vec3> spiral = hemisphereSpiral(settings.weighting.visibilityRays);
  std::atomic<std::size_t> done{0};
  detail::parallelFor(all.size(), settings.threads, [&](std::size_t i) {
    if (!scores[i].dropReason.empty()) return;
    checkCancelled(context);
    AnalysedRegion& a = all[i];
    auto sampler = std::make_shared<RegionSampler>(objects[a.region.objectIndex].mesh, a.region);
    // Each region's stream depends on its stable id alone, not on scheduling.
    Random random(deriveSeed(settings.seed, (static_cast<std::uint64_t>(a.region.objectIndex) << 32) |
                                                a.region.firstPolygon));
    if (sampler->area() > 0) {
      const VisibilityQuery query{
          a.region.centroid,
          std::max(hemisphereRadius(a.region, hemisphereBounds(settings.hemisphere, a.region, objectBounds, sceneBounds)),
                   10 * offset),
          settings.weighting.visibilityRays, offset};
      a.visibility = regionVisibility(rays, *sampler, a.region.normal, query, spiral, random);
      a.clearance = regionClearance(rays, *sampler, settings.clearanceRays, offset, random);
    } else {
      a.visibility = 0;
    }
    if (settings.clearanceRays == 0) a.clearance = std::numeric_limits<double>::infinity();
    scores[i].visibility = a.visibility;
    a.sampler = std::move(sampler);
    setProgress(context, 0.5 + 0.5 * static_cast<double>(++done) / static_cast<double>(all.size()));
  });
  checkCancelled(context);
  weighRegions(scores, settings.weighting);

  SceneAnalysis result;
  result.rays = std::move(scene);
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i].score = scores[i];
    if (scores[i].dropReason.empty()) {
      result.regions.push_back(std::move(all[i]));
    } else {
      all[i].sampler.reset();
      result.dropped.push_back(std::move(all[i]));
    }
  }
  if (result.regions.empty()) result.warnings.push_back("no region passed the area and visibility thresholds");
  setProgress(context, 1.0);
  return result;
}

}  // namespace clutter
