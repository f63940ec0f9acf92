// The schema of the settings JobSettings adds to its analysis's (setting_spec.h).
#include "job.h"

namespace clutter {

namespace {

using Spec = SettingSpec<JobSettings>;
constexpr double kMaxBudget = 100000;

std::vector<Spec> makeSchema() {
  return {
      {"population",
       SettingKind::Range,
       "count",
       1,
       kMaxBudget,
       false,
       false,
       "placement",
       "Population",
       "candidate poses per generation of the genetic search",
       {},
       [](const JobSettings& s, int part) {
         return static_cast<double>((part ? s.maximumBudget : s.minimumBudget).population);
       },
       [](JobSettings& s, int part, double v) {
         assignSetting((part ? s.maximumBudget : s.minimumBudget).population, v);
       }},
      {"generations",
       SettingKind::Range,
       "count",
       1,
       kMaxBudget,
       false,
       false,
       "placement",
       "Generations",
       "generations of the genetic search",
       {},
       [](const JobSettings& s, int part) {
         return static_cast<double>((part ? s.maximumBudget : s.minimumBudget).generations);
       },
       [](JobSettings& s, int part, double v) {
         assignSetting((part ? s.maximumBudget : s.minimumBudget).generations, v);
       }},
      {"collision_shape",
       SettingKind::Choice,
       "",
       0,
       0,
       false,
       false,
       "placement",
       "Collision Shape",
       "each item's shape in the physics settle: auto follows its mesh (a box where it fills its box, a cylinder "
       "where it is round, its convex hull otherwise); box or hull use that shape for every item",
       {{"auto", static_cast<int>(CollisionShape::Auto), "Auto",
         "Follows each item: a box where it fills its box, a cylinder where it is round, its convex hull otherwise"},
        {"box", static_cast<int>(CollisionShape::Box), "Box", "Every item as its bounding box"},
        {"hull", static_cast<int>(CollisionShape::ConvexHull), "Convex Hull",
         "Every item as the convex hull of its mesh"}},
       CLUTTER_SETTING_FIELD(JobSettings, physics.shape)},
  };
}

}  // namespace

const std::vector<SettingSpec<JobSettings>>& jobSchema() {
  static const std::vector<Spec> schema = makeSchema();
  return schema;
}

}  // namespace clutter
