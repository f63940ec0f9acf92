#include "clutter/scene_units.h"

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

AnalysisSettings SceneUnits::toNotional(AnalysisSettings settings) const {
  settings.weighting.sceneScale = 1;
  return settings;
}

JobSettings SceneUnits::toNotional(JobSettings settings) const {
  settings.analysis = toNotional(settings.analysis);
  for (Attractor& a : settings.placement.attractors) {
    a.centre = toNotional(a.centre);
    a.radius /= scale_;
    a.falloff /= scale_;
  }
  // Clutter kept from before (a redo): its world box, shape and rest pose, every length of them.
  for (auto& [body, settled] : settings.fixed) {
    body.box.centre = toNotional(body.box.centre);
    body.box.halfExtents = body.box.halfExtents / scale_;
    for (Vec3& p : body.hull) p = p / scale_;
    body.collider.radius /= scale_;
    body.collider.massCentre = body.collider.massCentre / scale_;
    settled.pose.position = toNotional(settled.pose.position);
    settled.penetration /= scale_;
    settled.supportMargin /= scale_;
    settled.supportHeight /= scale_;
    settled.lineMargin /= scale_;
    for (Pose& p : settled.wokenPoses) p.position = toNotional(p.position);
    for (Movement& m : settled.moved) m.translation /= scale_;
  }
  return settings;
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

void SceneUnits::toScene(JobResult& result, const std::vector<SceneObject>& sceneObjects) const {
  toScene(result.analysis, sceneObjects);
  for (PlacedRecord& p : result.placed) {
    p.pose.position = toScene(p.pose.position);
    p.scale *= scale_;
    // Row-major 4 x 4: the turn and the item's own scale grow by the scene's scale; the
    // translation is a point.
    std::array<double, 16>& m = p.transform;
    for (int row = 0; row < 3; ++row)
      for (int column = 0; column < 3; ++column) m[static_cast<std::size_t>(4 * row + column)] *= scale_;
    const Vec3 origin = toScene(Vec3{m[3], m[7], m[11]});
    m[3] = origin.x;
    m[7] = origin.y;
    m[11] = origin.z;
  }
}

}  // namespace clutter
