#pragma once
// The front door of the Clutter core, the one header a user includes: placeClutter, the whole job
// (data flow steps 1 to 7: regions, weights, allocation, draws, the placement of every item in
// turn, then a final settle that confirms all is at rest), and analyseForClutter, its steps 1 to 4;
// with the data they take and give. The headers it includes hold those types; everything else
// (the physics world, the Placer, region maps, rays) is native/src/'s, private.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "clutter/analysis.h"
#include "clutter/context.h"
#include "clutter/errors.h"
#include "clutter/library.h"
#include "clutter/physics_types.h"
#include "clutter/placement_types.h"
#include "clutter/pose.h"
#include "clutter/scene_object.h"
#include "clutter/setting_spec.h"
#include "clutter/tags.h"

namespace clutter {

struct JobSettings {
  AnalysisSettings analysis;
  std::optional<std::int64_t> count;  // exactly one of count and volume
  std::optional<double> volume;
  Budget minimumBudget{8, 8};
  Budget maximumBudget{35, 30};
  PhysicsSettings physics;
  PlacementSettings placement;
  int retries = 3;  // other picks of an item's class before it is rejected
  double finalSettleSeconds = 1.0;
  double finalTolerance = 0.01;                      // an item moving more in the final settle is reported
  std::vector<std::pair<Body, SettleResult>> fixed;  // clutter placed before (a redo keeps it), committed first

  void validate() const;
};

// The schema of what JobSettings adds to its analysis's: the keywords only place_clutter takes.
const std::vector<SettingSpec<JobSettings>>& jobSchema();

struct PlacedRecord {
  int item = -1;
  std::string itemPath;
  Pose pose;                           // the box centre's world pose
  std::array<double, 16> transform{};  // the item origin's world matrix, row-major, with scale
  double scale = 1;                    // world size over library size, as placed
  std::string regionObject;
  Index regionPolygon = 0;
  int batch = 0;
  Evaluation evaluation;
  int settleSteps = 0;
};

struct RejectedRecord {
  std::string itemPath;
  std::string regionObject;
  Index regionPolygon = 0;
  std::string reason;
};

// A region declared full during placement: at which drawn item (its index in placement order,
// top-up after the drawn ones), with how many items placed in all by then, and why.
struct FullRegion {
  std::string regionObject;
  Index regionPolygon = 0;
  std::size_t item = 0;
  std::size_t placed = 0;
  std::string why;
};

struct JobResult {
  std::vector<PlacedRecord> placed;
  std::vector<RejectedRecord> rejected;
  std::vector<FullRegion> fullRegions;  // in the order they were declared full
  std::vector<std::string> warnings;
  std::vector<int> unsettled;             // indices into placed that still moved in the final settle
  std::map<std::string, double> timings;  // seconds per phase
  std::vector<double> itemSeconds;        // placement time of each drawn item, in order
  std::int64_t candidatesEvaluated = 0;   // GA candidates scored, over all items
  std::int64_t candidatesSettled = 0;     // of which ODE settled
  std::int64_t posesPredicted = 0;        // poses the screening scored by prediction
  // GA searches, one for each region an item tried and each other pick it retried there, and of
  // them those that found no pose: a search that fails costs as much as one that places.
  std::int64_t searches = 0;
  std::int64_t searchesFailed = 0;
  PhysicsStats physics;  // of placement's settles (not the final settle)
  std::uint64_t seed = 0;
  SceneAnalysis analysis;
};

// Steps 1 to 4 as placeClutter runs them: the analysis, the tags' F_A and overrides (warning of
// those that match nothing), and with a library the regions no item fits on. Both run in
// notional units whatever scene_scale and wherever the scene lies (scene_units.h) and answer in
// the scene's, so Find Regions shows the regions Augment places on. Where they converted, the
// analysis's `rays` is null (SceneUnits::toScene). With a library it has the capacity that
// placeClutter caps a count at when nothing is fixed.
SceneAnalysis analyseForClutter(const std::vector<SceneObject>& objects, const TagSet& tags, const Library* library,
                                const AnalysisSettings& settings, std::vector<std::string>& warnings,
                                Context* context = nullptr);

JobResult placeClutter(std::vector<SceneObject> furniture, const Library& library, const TagSet& tags,
                       const JobSettings& settings, Context* context = nullptr);

}  // namespace clutter
