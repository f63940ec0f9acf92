#pragma once
// Steps 1 to 4 of the data flow for a whole scene: regions per object, visibility and clearance
// against every object, then weights and drops.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clutter/context.h"
#include "clutter/mesh.h"
#include "clutter/regions.h"
#include "clutter/scene_object.h"
#include "clutter/setting_spec.h"
#include "clutter/weighting.h"

namespace clutter {

class RayScene;  // visibility.h, private: the rays the analysis keeps for later queries

// The visibility hemisphere is centred on the region's centroid and is the smallest one that
// encloses the bounds of the region itself, of its furniture (its object, joined with any
// object of comparable size whose bounds contain the region, such as the carcass around a
// separate drawer; never an obstacle of attraction 0 nor a room shell), or of the whole scene
// (room shells left out).
enum class HemisphereMode { Local, Furniture, Scene };

struct AnalysisSettings {
  double phiDegrees = 10.0;
  WeightingSettings weighting;
  HemisphereMode hemisphere = HemisphereMode::Furniture;
  int clearanceRays = 16;
  bool floorRegions = false;  // keep the room's floor as a region
  // Scene lengths per notional length: the front door's (analyseForClutter and placeClutter convert
  // the scene by it, scene_units.h). Everything below them, analyseScene too, runs in notional units
  // and never reads it, so the lengths and areas of the schema are notional and take no conversion.
  double sceneScale = 1.0;
  double minHeightAboveFloor = 0.1;  // notional; lower surfaces drop
  double weldTolerance = 1e-6;       // relative to each object's bounding-box diagonal
  std::uint64_t seed = 0;
  int threads = 0;  // 0: one per core

  void validate() const;  // throws InvalidInput for the first of settingProblems(analysisSchema(), *this)
};

// The schema of AnalysisSettings, the keywords analyse_scene and place_clutter both take.
const std::vector<SettingSpec<AnalysisSettings>>& analysisSchema();

struct AnalysedRegion {
  Region region;
  // NaN where not measured (regions dropped for their area before any ray was cast).
  double visibility = std::numeric_limits<double>::quiet_NaN();
  double clearance = std::numeric_limits<double>::quiet_NaN();
  // Where the region is seen from against every object, room shells included (regionSight's
  // seenFrom): the side that clutter facing out faces.
  Vec3 seenFrom{0, 0, 0};
  RegionScore score;
  std::shared_ptr<const RegionSampler> sampler;  // kept regions only
};

struct SceneAnalysis {
  std::vector<AnalysedRegion> regions;  // kept, by object then first polygon
  std::vector<AnalysedRegion> dropped;  // with score.dropReason
  std::vector<std::string> warnings;
  std::shared_ptr<const RayScene> rays;  // all the scene's geometry, for later ray queries; null once
                                         // converted back from notional units (scene_units.h)
  std::vector<Index> shells;             // objects recognised as room shells (shells.h), ascending
  double floorLevel = 0;                 // the shells' floor, else the scene's lowest point
  // The most items of the library the kept regions hold side by side, the count placeClutter caps
  // a run with no fixed clutter at; analyseForClutter (clutter.h) gives it with a library.
  std::optional<std::int64_t> capacity;
};

// Regions of every object (welded, flood-filled), objects in parallel; result per object.
std::vector<std::vector<Region>> findSceneRegions(const std::vector<SceneObject>& objects, double phiDegrees,
                                                  double weldTolerance, int threads, Context* context = nullptr);

// Moves the kept regions that now have a drop reason to `dropped`, with weight 0 and no sampler,
// keeping `dropped` ordered by object then first polygon: the one way a later step drops a region.
void moveDropped(SceneAnalysis& analysis);

SceneAnalysis analyseScene(const std::vector<SceneObject>& objects, const AnalysisSettings& settings,
                           Context* context = nullptr);

}  // namespace clutter
