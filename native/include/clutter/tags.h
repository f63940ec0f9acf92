#pragma once
// Furniture tags (paper 3.1): which clutter a piece of furniture attracts, and how much.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "clutter/analysis.h"
#include "clutter/library.h"
#include "clutter/mesh.h"

namespace clutter {

using Composition = std::vector<std::pair<std::string, double>>;  // class path -> weight

struct Tag {
  Composition composition;  // empty: the whole library, weighted by item count
  double attraction = 1.0;  // F_A >= 0
  double neatness = 1.0;    // F_N in [0, 1]
};

// A composition checked against the library: class nodes with weights summing to 1.
struct ResolvedComposition {
  std::vector<int> nodes;
  std::vector<double> weights;
};

// Throws InvalidInput for a negative or non-finite weight, an unknown class path (naming the
// path and `tagName`), or a composition none of whose classes can draw an item; a class that
// cannot (no items, or every edge weight under it 0) gets a warning, and weights that do not sum
// to 1 are normalised with a warning appended.
ResolvedComposition resolveComposition(const Composition& composition, const std::string& tagName,
                                       const Library& library, std::vector<std::string>& warnings);

// A per-region change, keyed by the region's stable id.
struct RegionOverride {
  std::string object;
  Index firstPolygon = 0;
  bool enabled = true;
  std::optional<Composition> composition;
  double weightScale = 1.0;  // >= 0
};

struct TagSet {
  Tag defaultTag;                         // for untagged furniture
  std::map<std::string, Tag> objectTags;  // by furniture object name
  std::vector<RegionOverride> regionOverrides;

  const Tag& tagFor(const std::string& object) const;
  const RegionOverride* overrideFor(const std::string& object, Index firstPolygon) const;
  // Checks every tag and override: attraction >= 0, neatness in [0, 1], weight scale >= 0 and,
  // given a library, the compositions as above, each warned about once. An analysis alone has
  // no library, and needs none: it reads no composition.
  void validate(const Library* library, std::vector<std::string>& warnings) const;
  // Appends a warning for each object tag naming no object, and each region override naming no
  // region (kept or dropped) of `analysis`: a typo would otherwise change nothing, silently.
  void warnUnmatched(const std::vector<SceneObject>& objects, const SceneAnalysis& analysis,
                     std::vector<std::string>& warnings) const;
  // The composition a region draws from: its override's, else its object's tag's. No warnings:
  // validate gave them, once per tag.
  ResolvedComposition compositionFor(const std::string& object, Index firstPolygon, const Library& library) const;
};

// The one place tags change an analysis, shared by analyse_scene and placeClutter so that Find
// Regions shows the weights Augment uses. Each region's attraction is its object's base (1 for
// furniture, 0 for obstacles) times its tag's F_A, and the regions are weighed again; then the
// region overrides turn regions off or scale their weights. Regions that drop move to
// analysis.dropped, which stays ordered by object then first polygon. Call validate first.
void applyTags(SceneAnalysis& analysis, const std::vector<SceneObject>& objects, const TagSet& tags,
               const WeightingSettings& weighting);

}  // namespace clutter
