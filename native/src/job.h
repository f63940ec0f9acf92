#pragma once
// The job's own steps behind the front door (clutter.h): the regions no item fits on, and the
// conversion of what the job takes and gives between scene and notional units.
#include <vector>

#include "clutter/clutter.h"
#include "scene_units.h"

namespace clutter {

// A region no item of its composition can lie on is dropped: a drawer front's top edge, a back
// panel's strip. An item fits when its footprint lying on its largest side, a by b (a <= b),
// fits the region's widest inscribed circle across (a) and its extent along (b), and its
// thickness the clearance. placeClutter does this after the tags; analyse_scene with a library too.
void dropRegionsNoItemFits(SceneAnalysis& analysis, const std::vector<SceneObject>& furniture, const Library& library,
                           const TagSet& tags, const AnalysisSettings& settings);

// What the job takes and gives in scene units beyond the analysis's, as placeClutter converts it:
// the attractors and the fixed clutter (a redo's) into notional units, and every pose, matrix and
// world scale of the placed items, with the analysis, back into the scene's.
JobSettings toNotional(const SceneUnits& units, JobSettings settings);
void toScene(const SceneUnits& units, JobResult& result, const std::vector<SceneObject>& sceneObjects);

}  // namespace clutter
