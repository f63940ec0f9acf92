// What the module takes when nothing is given, read from the core's own default member
// initialisers, and the names of its choices and patterns: the add-on, the CLI and the stubs'
// test read them here, so each default has one owner.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "clutter/job.h"
#include "clutter/library.h"
#include "clutter/tags.h"
#include "convert.h"
#include "names.h"

namespace clutter::bindings {

namespace {

py::dict settingsDefaults() {
  const JobSettings job;
  py::dict d = analysisKeywords(job.analysis);
  d["seed"] = job.analysis.seed;
  d["population"] = py::make_tuple(job.minimumBudget.population, job.maximumBudget.population);
  d["generations"] = py::make_tuple(job.minimumBudget.generations, job.maximumBudget.generations);
  d["collision_shape"] = nameOf(kCollisionShapes, job.physics.shape);
  return d;
}

py::dict classDefaults() {
  const ResolvedParams root;
  py::dict patterns;
  for (const PatternField& f : kPatterns) patterns[f.name] = root.patterns.*(f.weight);
  py::dict d;
  d["edge_weight"] = py::none();  // the subtree's item count
  d["neatness"] = root.neatness;
  d["batch_likelihood"] = root.batchLikelihood;
  d["notional_scale"] = root.notionalScale;
  d["facing_axis"] = root.facingAxis < 0 ? py::object(py::none()) : py::str(kFacingAxes[root.facingAxis]);
  d["carries"] = root.carries ? py::object(py::bool_(*root.carries)) : py::object(py::none());  // none: the mesh says
  d["patterns"] = patterns;
  return d;
}

template <class Enum, std::size_t N>
py::tuple names(const Choice<Enum> (&choices)[N]) {
  return py::tuple(py::cast(choiceNames(choices)));
}

}  // namespace

void bindDefaults(py::module_& m) {
  py::list patterns;
  for (const PatternField& f : kPatterns) patterns.append(f.name);
  m.attr("PATTERN_NAMES") = py::tuple(patterns);
  py::dict choices;
  choices["visibility_use"] = names(kVisibilityUses);
  choices["hemisphere"] = names(kHemispheres);
  choices["collision_shape"] = names(kCollisionShapes);
  py::list axes;
  for (const char* axis : kFacingAxes) axes.append(axis);
  choices["facing_axis"] = py::tuple(axes);
  m.attr("CHOICES") = choices;
  m.def(
      "defaults",
      [] {
        py::dict d;
        d["settings"] = settingsDefaults();
        d["class"] = classDefaults();
        const Tag tag;
        d["tag"] = py::dict(py::arg("attraction") = tag.attraction, py::arg("neatness") = tag.neatness);
        const RegionOverride o;
        d["region_override"] = py::dict(py::arg("enabled") = o.enabled, py::arg("weight_scale") = o.weightScale);
        return d;
      },
      R"doc(The defaults of the core, a fresh dict each call: "settings" (every keyword of analyse_scene
and place_clutter that has one), "class" (a library node's parameters where neither it nor its
parents set them, with "patterns" in the paper's order), "tag" (a tag's attraction and neatness)
and "region_override" (an override's enabled and weight_scale).)doc");
}

}  // namespace clutter::bindings
