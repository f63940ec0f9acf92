// The schema of AnalysisSettings (setting_spec.h), and its check.
#include <string>

#include "clutter/analysis.h"
#include "clutter/errors.h"

namespace clutter {

namespace {

using Spec = SettingSpec<AnalysisSettings>;
constexpr double kMaxRays = 100000;
// The largest seed: Blender's IntProperty, which holds the panel's, is a C int.
constexpr double kMaxSeed = 2147483647;

std::vector<Spec> makeSchema() {
  const std::string weighting = std::to_string(kWeightingRays);
  return {
      {"phi_degrees", SettingKind::Real, "degrees", 0, 90, true, true, "surfaces", "Phi (\u00b0)",
       "in degrees: a face belongs to a surface when it tilts less than this from level", {},
       CLUTTER_SETTING_FIELD(AnalysisSettings, phiDegrees)},
      {"min_area", SettingKind::Real, "area", 0, kUnbounded, false, false, "surfaces", "Min Area (m\u00b2)",
       "smallest surface kept, in m\u00b2 (at scene scale 1; the threshold is this times the scene scale squared)",
       {}, CLUTTER_SETTING_FIELD(AnalysisSettings, weighting.notionalMinArea)},
      {"scene_scale", SettingKind::Real, "", 0, kUnbounded, true, false, "surfaces", "Scene Scale",
       "scene units per metre: 1 for a scene modelled in metres, 100 for one in centimetres", {},
       CLUTTER_SETTING_FIELD(AnalysisSettings, weighting.sceneScale)},
      {"visibility_rays", SettingKind::Whole, "count", 0, kMaxRays, false, false, "surfaces", "Visibility Rays",
       "rays from around each surface that measure how much of it can be seen; 0 skips it", {},
       CLUTTER_SETTING_FIELD(AnalysisSettings, weighting.visibilityRays)},
      {"visibility_threshold", SettingKind::Real, "", 0, 1, false, false, "surfaces", "Visibility Threshold",
       "surfaces hit by fewer than this fraction of their visibility rays are dismissed (0 to 1)", {},
       CLUTTER_SETTING_FIELD(AnalysisSettings, weighting.visibilityThreshold)},
      {"visibility_use", SettingKind::Choice, "", 0, 0, false, false, "surfaces", "Visibility Use",
       "how visibility counts: dismiss (it only drops hidden surfaces), weight (it also scales their share of "
       "items) or auto (weight from " + weighting + " rays on)",
       {{"auto", static_cast<int>(VisibilityUse::Automatic), "Auto", "Weight from " + weighting + " rays on, else only dismiss"},
        {"dismiss", static_cast<int>(VisibilityUse::Dismiss), "Dismiss", "Visibility only dismisses hidden surfaces"},
        {"weight", static_cast<int>(VisibilityUse::Weight), "Weight",
         "Visibility also scales each surface's share of items"}},
       CLUTTER_SETTING_FIELD(AnalysisSettings, weighting.use)},
      {"hemisphere", SettingKind::Choice, "", 0, 0, false, false, "surfaces", "Hemisphere",
       "where the visibility rays start: on a dome around the surface (local), around its piece of furniture, or "
       "around the whole scene",
       {{"local", static_cast<int>(HemisphereMode::Local), "Local", "Rays from a dome just around the surface"},
        {"furniture", static_cast<int>(HemisphereMode::Furniture), "Furniture",
         "Rays from a dome around the surface's furniture"},
        {"scene", static_cast<int>(HemisphereMode::Scene), "Scene", "Rays from a dome around the whole scene"}},
       CLUTTER_SETTING_FIELD(AnalysisSettings, hemisphere)},
      {"clearance_rays", SettingKind::Whole, "count", 0, kMaxRays, false, false, "surfaces", "Clearance Rays",
       "upward rays per surface that measure the free height above it (what fits under a shelf)", {},
       CLUTTER_SETTING_FIELD(AnalysisSettings, clearanceRays)},
      {"floor_regions", SettingKind::Flag, "", 0, 0, false, false, "surfaces", "Floor Regions",
       "also put clutter on the room's floor (walls' and ceilings' tops never take any)", {},
       CLUTTER_SETTING_FIELD(AnalysisSettings, floorRegions)},
      {"min_height_above_floor", SettingKind::Real, "length", 0, kUnbounded, false, false, "surfaces",
       "Min Height (m)",
       "in m (times the scene scale): surfaces lower than this above the floor, such as foot bars, are dismissed; "
       "0 keeps them",
       {}, CLUTTER_SETTING_FIELD(AnalysisSettings, minHeightAboveFloor)},
      {"weld_tolerance", SettingKind::Real, "", 0, 0.1, false, true, "", "Weld Tolerance",
       "vertices closer than this fraction of their object's diagonal are welded, so seams split for UVs join up",
       {}, CLUTTER_SETTING_FIELD(AnalysisSettings, weldTolerance)},
      {"threads", SettingKind::Whole, "count", 0, 1024, false, false, "placement", "Threads",
       "threads for the analysis and the genetic search (0: one per core); the result does not depend on it", {},
       CLUTTER_SETTING_FIELD(AnalysisSettings, threads)},
      {"seed", SettingKind::Whole, "", 0, kMaxSeed, false, false, "run", "Seed",
       "random seed: the same scene, settings and seed give the same result, bit for bit", {},
       CLUTTER_SETTING_FIELD(AnalysisSettings, seed)},
  };
}

}  // namespace

const std::vector<SettingSpec<AnalysisSettings>>& analysisSchema() {
  static const std::vector<Spec> schema = makeSchema();
  return schema;
}

void AnalysisSettings::validate() const {
  const std::vector<std::string> problems = settingProblems(analysisSchema(), *this);
  if (!problems.empty()) throw InvalidInput(problems.front());
}

}  // namespace clutter
