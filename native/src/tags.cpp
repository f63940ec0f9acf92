#include "clutter/tags.h"

#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "clutter/errors.h"

namespace clutter {

namespace {

// Weights summing to 1 within this are taken as they are: Blender's single-precision weights
// sum to 1 only within about 1e-7, and the draw is proportional to them either way.
constexpr double kSumTolerance = 1e-6;

std::string number(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

void checkTag(const Tag& tag, const std::string& tagName, const Library* library, std::vector<std::string>& warnings) {
  if (!std::isfinite(tag.attraction) || tag.attraction < 0)
    throw InvalidInput("tag '" + tagName + "': attraction is " + number(tag.attraction) +
                       "; it must be finite and >= 0");
  if (!(tag.neatness >= 0 && tag.neatness <= 1))
    throw InvalidInput("tag '" + tagName + "': neatness is " + number(tag.neatness) + "; it must be in [0, 1]");
  if (library) resolveComposition(tag.composition, tagName, *library, warnings);
}

std::string overrideName(const RegionOverride& o) {
  return "region override " + o.object + ":" + std::to_string(o.firstPolygon);
}

}  // namespace

ResolvedComposition resolveComposition(const Composition& composition, const std::string& tagName,
                                       const Library& library, std::vector<std::string>& warnings) {
  ResolvedComposition out;
  if (composition.empty()) {
    if (library.itemCount(Library::kRoot) > 0 && !library.drawable(Library::kRoot))
      throw InvalidInput("tag '" + tagName + "': every edge weight of the library is 0, so no item can be drawn");
    out.nodes.push_back(Library::kRoot);
    out.weights.push_back(1.0);
    return out;
  }
  double largest = 0;
  bool anyDrawable = false;
  for (const auto& [path, weight] : composition) {
    if (!std::isfinite(weight) || weight < 0)
      throw InvalidInput("tag '" + tagName + "': class '" + path + "' has weight " + number(weight) +
                         "; weights must be finite and >= 0");
    const int node = library.find(path);
    if (node < 0) {
      std::string classes;  // the paths it could have named
      for (std::size_t n = 0; n < library.nodeCount(); ++n)
        if (!library.isItem(static_cast<int>(n)) && static_cast<int>(n) != Library::kRoot)
          classes += (classes.empty() ? "" : ", ") + library.path(static_cast<int>(n));
      throw InvalidInput("tag '" + tagName + "': unknown class path '" + path +
                         "' in the library (classes: " + (classes.empty() ? "none" : classes) + ")");
    }
    if (library.itemCount(node) == 0)
      warnings.push_back("tag '" + tagName + "': class '" + path + "' holds no items, so it draws nothing");
    else if (!library.drawable(node))
      warnings.push_back("tag '" + tagName + "': every edge weight under class '" + path +
                         "' is 0, so it draws nothing");
    else if (weight > 0)
      anyDrawable = true;
    out.nodes.push_back(node);
    out.weights.push_back(weight);
    largest = std::fmax(largest, weight);
  }
  if (!(largest > 0))
    throw InvalidInput("tag '" + tagName + "': every composition weight is 0, so nothing can be drawn");
  if (!anyDrawable)
    throw InvalidInput("tag '" + tagName +
                       "': no class of its composition has an item it can draw (no items, or "
                       "every edge weight 0)");
  // Summed over the largest, so that weights near the largest double cannot sum to infinity.
  double sum = 0;
  for (double w : out.weights) sum += w / largest;
  if (std::fabs(sum * largest - 1.0) > kSumTolerance) {
    for (double& w : out.weights) w = w / largest / sum;
    warnings.push_back("tag '" + tagName + "': composition weights sum to " + number(sum * largest) +
                       ", normalised to 1");
  }
  return out;
}

const Tag& TagSet::tagFor(const std::string& object) const {
  const auto it = objectTags.find(object);
  return it == objectTags.end() ? defaultTag : it->second;
}

const RegionOverride* TagSet::overrideFor(const std::string& object, Index firstPolygon) const {
  for (const RegionOverride& o : regionOverrides)
    if (o.object == object && o.firstPolygon == firstPolygon) return &o;
  return nullptr;
}

void TagSet::validate(const Library* library, std::vector<std::string>& warnings) const {
  checkTag(defaultTag, "default", library, warnings);
  for (const auto& [name, tag] : objectTags) checkTag(tag, name, library, warnings);
  for (const RegionOverride& o : regionOverrides) {
    const std::string id = overrideName(o);
    if (!std::isfinite(o.weightScale) || o.weightScale < 0)
      throw InvalidInput(id + ": weight scale is " + number(o.weightScale) + "; it must be finite and >= 0");
    if (o.composition && library) resolveComposition(*o.composition, id, *library, warnings);
    // overrideFor returns the first match, so a later duplicate would be silently ignored.
    if (overrideFor(o.object, o.firstPolygon) != &o)
      warnings.push_back(id + ": given more than once; only the first is used");
  }
}

void TagSet::warnUnmatched(const std::vector<SceneObject>& objects, const SceneAnalysis& analysis,
                           std::vector<std::string>& warnings) const {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < objects.size(); ++i) index[objects[i].name] = i;
  for (const auto& [name, tag] : objectTags)
    if (!index.count(name))
      warnings.push_back("the tag of '" + name + "' matches no object of the scene; it is unused");
  for (const RegionOverride& o : regionOverrides) {
    const auto it = index.find(o.object);
    if (it == index.end()) {
      warnings.push_back(overrideName(o) + " matches no object of the scene; it is unused");
      continue;
    }
    bool found = false;
    for (const auto* list : {&analysis.regions, &analysis.dropped})
      for (const AnalysedRegion& r : *list)
        found |= r.region.objectIndex == it->second && r.region.firstPolygon == o.firstPolygon;
    if (!found)
      warnings.push_back(overrideName(o) + " matches no region: no region of '" + o.object + "' has polygon " +
                         std::to_string(o.firstPolygon) + " as its lowest; it is unused");
  }
}

ResolvedComposition TagSet::compositionFor(const std::string& object, Index firstPolygon,
                                           const Library& library) const {
  std::vector<std::string> given;  // by validate, once per tag; a region must not repeat them
  const RegionOverride* o = overrideFor(object, firstPolygon);
  if (o && o->composition) return resolveComposition(*o->composition, overrideName(*o), library, given);
  return resolveComposition(tagFor(object).composition, objectTags.count(object) ? object : "default", library, given);
}

void applyTags(SceneAnalysis& analysis, const std::vector<SceneObject>& objects, const TagSet& tags,
               const WeightingSettings& weighting) {
  auto objectOf = [&](const AnalysedRegion& r) -> const std::string& { return objects[r.region.objectIndex].name; };
  // Weighing again drops the regions F_A makes 0 and rescales by the largest area left, exactly
  // as if F_A had been in the object's attraction from the start.
  std::vector<RegionScore> scores;
  for (AnalysedRegion& r : analysis.regions) {
    r.score.attraction *= tags.tagFor(objectOf(r)).attraction;
    scores.push_back(r.score);
  }
  weighRegions(scores, weighting);
  for (std::size_t i = 0; i < analysis.regions.size(); ++i) {
    AnalysedRegion& r = analysis.regions[i];
    r.score = std::move(scores[i]);
    const RegionOverride* o =
        r.score.dropReason.empty() ? tags.overrideFor(objectOf(r), r.region.firstPolygon) : nullptr;
    if (o) {
      if (!o->enabled) r.score.dropReason = "turned off by a region override";
      r.score.weight *= o->weightScale;
      if (r.score.dropReason.empty() && !(r.score.weight > 0))
        r.score.dropReason = "weight scaled to 0 by a region override";
    }
  }
  moveDropped(analysis);
}

}  // namespace clutter
