#pragma once
// The scene's units and place, and the notional frame the core works in: metres, near the origin.
// Every tolerance of the physics and the placement is measured in metres, and the ray tracer and
// the GA's genes are float32, so the job converts its input into this frame, runs there, and
// converts its output back. A scene in millimetres, centimetres or metres, or a million units from
// the origin, then gets the same clutter up to scale and offset. At scene_scale 1 near the origin
// the conversion is the identity and is skipped, so results stay bit for bit what they were.
// The settings are notional (AnalysisSettings::sceneScale): what converts is the scene's geometry,
// here for the analysis and in job.cpp for what the job adds (attractors, fixed clutter, poses).
#include <vector>

#include "clutter/analysis.h"
#include "clutter/geometry.h"
#include "clutter/scene_object.h"

namespace clutter {

class SceneUnits {
 public:
  // Notional coordinates farther than this from the origin (m) are moved near it.
  static constexpr double kNearOrigin = 1000.0;

  // scale: scene lengths per notional length (scene_scale), finite and > 0. The origin is the
  // objects' bounds centre rounded to whole notional lengths, on each axis where that centre lies
  // farther than kNearOrigin notional lengths from 0, else 0 there. Non-finite coordinates do
  // not count (the mesh check reports them).
  SceneUnits(const std::vector<SceneObject>& objects, double scale);

  bool identity() const { return scale_ == 1 && origin_.x == 0 && origin_.y == 0 && origin_.z == 0; }
  double scale() const { return scale_; }
  const Vec3& origin() const { return origin_; }  // the scene point at the notional origin

  Vec3 toNotional(const Vec3& scenePoint) const { return (scenePoint - origin_) / scale_; }
  Vec3 toScene(const Vec3& notionalPoint) const { return notionalPoint * scale_ + origin_; }

  // Each mesh is checked in the scene's units first, so an error quotes the user's values.
  std::vector<SceneObject> toNotional(const std::vector<SceneObject>& sceneObjects) const;

  // Every length, area, point and plane of the analysis back in scene units; the samplers are
  // rebuilt from `sceneObjects`, the objects as the caller gave them. The ray scene, in notional
  // units, is dropped (`rays` is null): rebuilding it more than doubled Find Regions' time on a
  // scene of 160,000 quads, for a ray scene that nothing outside the job queries.
  void toScene(SceneAnalysis& analysis, const std::vector<SceneObject>& sceneObjects) const;

 private:
  void toScene(AnalysedRegion& region, const std::vector<SceneObject>& sceneObjects) const;

  double scale_ = 1;
  Vec3 origin_;
};

}  // namespace clutter
