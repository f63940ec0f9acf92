// What the module takes when nothing is given, read from the core's own default member
// initialisers; the settings' schema and its check; and the names of the choices and patterns:
// the add-on, the CLI and the stubs' test read them here, so each default has one owner.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "clutter/library.h"
#include "clutter/tags.h"
#include "convert.h"
#include "job.h"
#include "names.h"

namespace clutter::bindings {

namespace {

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

}  // namespace

void bindDefaults(py::module_& m) {
  py::list patterns;
  for (const PatternField& f : kPatterns) patterns.append(f.name);
  m.attr("PATTERN_NAMES") = py::tuple(patterns);
  py::dict choices;
  for (const py::handle& spec : settingsSchema())
    if (!spec["choices"].is_none()) {
      py::list values;
      for (const py::handle& c : spec["choices"]) values.append(c["name"]);
      choices[spec["name"]] = py::tuple(values);
    }
  py::list axes;
  for (const char* axis : kFacingAxes) axes.append(axis);
  choices["facing_axis"] = py::tuple(axes);
  m.attr("CHOICES") = choices;
  m.def(
      "defaults",
      [] {
        py::dict d;
        d["settings"] = settingsKeywords(JobSettings{}, true);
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
  m.def("settings_schema", &settingsSchema,
        R"doc(The settings of analyse_scene and place_clutter, one dict each in the core's order: name,
type ("real", "whole", "flag", "choice" or "range": a (minimum, maximum) pair), default, min and max
(None where unbounded; min_open and max_open when excluded), unit ("length", "area", "degrees",
"count" or None), choices (each a dict of name, label and help; None but for a choice), label and
help (the panel's and the CLI's), section (where the add-on offers it: "run", "surfaces",
"placement"; None for nowhere) and scope ("analysis": both calls take it; "placement":
place_clutter's alone).)doc");
  m.def(
      "check_settings",
      [](const py::dict& settings) {
        JobSettings job;
        return readSettings(settings, job, true);
      },
      py::arg("settings"),
      R"doc(Every problem of the settings keywords `settings` (a dict), as messages naming the setting:
unknown names, wrong types, values out of bounds; [] when place_clutter takes them all.)doc");
}

}  // namespace clutter::bindings
