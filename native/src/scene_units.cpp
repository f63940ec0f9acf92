#include "scene_units.h"

#include <cmath>
#include <memory>

#include "clutter/regions.h"

namespace clutter {

SceneUnits::SceneUnits(const std::vector<SceneObject>& objects, double scale) : scale_(scale) {
  Bounds bounds;
  for (const SceneObject& o : objects)
    for (const Vec3& v : o.mesh.vertices)
      if (std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) bounds.extend(v);
  if (bounds.empty()) return;
  const Vec3 centre = bounds.centre();
  auto originAlong = [&](double c) {
    return std::fabs(c / scale_) <= kNearOrigin ? 0.0 : std::round(c / scale_) * scale_;
  };
  origin_ = {originAlong(centre.x), originAlong(centre.y), originAlong(centre.z)};
}

std::vector<SceneObject> SceneUnits::toNotional(const std::vector<SceneObject>& sceneObjects) const {
  std::vector<SceneObject> out = sceneObjects;
  for (SceneObject& o : out) {
    o.mesh.validate(o.name);
    for (Vec3& v : o.mesh.vertices) v = toNotional(v);
  }
  return out;
}

void SceneUnits::toScene(AnalysedRegion& a, const std::vector<SceneObject>& sceneObjects) const {
  Region& r = a.region;
  r.area *= scale_ * scale_;
  a.score.area *= scale_ * scale_;
  r.centroid = toScene(r.centroid);
  r.planeOffset = r.planeOffset * scale_ + dot(r.normal, origin_);
  if (!r.bounds.empty()) r.bounds = {toScene(r.bounds.min), toScene(r.bounds.max)};
  for (auto& loop : r.boundaryLoops)
    for (Vec3& p : loop) p = toScene(p);
  a.clearance *= scale_;  // NaN (not measured) and infinity (no ray hit) stay as they are
  if (a.sampler) a.sampler = std::make_shared<RegionSampler>(sceneObjects[r.objectIndex].mesh, r);
}

void SceneUnits::toScene(SceneAnalysis& analysis, const std::vector<SceneObject>& sceneObjects) const {
  for (AnalysedRegion& a : analysis.regions) toScene(a, sceneObjects);
  for (AnalysedRegion& a : analysis.dropped) toScene(a, sceneObjects);
  analysis.floorLevel = analysis.floorLevel * scale_ + origin_.z;
  analysis.rays.reset();  // in notional units; the job's placement used it there
}

}  // namespace clutter
