#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "allocation.h"
#include "clutter/errors.h"
#include "convert.h"
#include "job.h"
#include "names.h"

namespace clutter::bindings {

namespace {

py::object simpleNamespace(const py::dict& fields) {
  return py::module_::import("types").attr("SimpleNamespace")(**fields);
}

// item_shapes: what each item's mesh says, per item path.
py::dict itemShapes(const py::object& libraryArg) {
  const Library library = toLibrary(libraryArg);
  py::dict out;
  static const char* kinds[] = {"box", "cylinder", "hull"};
  for (std::size_t node = 0; node < library.nodeCount(); ++node) {
    const int n = static_cast<int>(node);
    if (!library.isItem(n)) continue;
    const ShapeFacts& f = library.facts(n);
    py::list carry;
    for (const bool c : library.carries(n)) carry.append(c);
    py::dict d;
    d["collider"] = kinds[static_cast<int>(f.collider.kind)];
    d["axis"] = f.collider.axis;
    d["radius"] = f.collider.radius;
    d["may_lie"] = f.collider.mayLie;
    d["mass_centre"] = vectorArray(f.collider.massCentre);
    d["hull_fill"] = f.hullFill;
    d["top_cover"] = py::cast(std::vector<double>(f.topCover.begin(), f.topCover.end()));
    d["carries"] = carry;
    out[py::str(library.path(n))] = d;
  }
  return out;
}

void bindItemShapes(py::module_& m) {
  m.def("item_shapes", &itemShapes, py::arg("library"),
        R"doc(What each item's mesh says, as place_clutter measures it: {item path: {collider ("box",
"cylinder" or "hull"), axis, radius, may_lie, mass_centre (about the box centre), hull_fill,
top_cover (per die face up: +z, -z, +x, -x, +y, -y), carries (per die face, after the class's
carries parameter)}}.)doc");
}

// place_clutter's count and volume, exactly one of them given.
void setAmount(JobSettings& settings, const py::object& countArg, const py::object& volumeArg) {
  if (!countArg.is_none())
    settings.count =
        static_cast<std::int64_t>(toWhole(countArg, "count", 0, static_cast<std::uint64_t>(kMaxItemCount)));
  if (!volumeArg.is_none()) {
    settings.volume = toReal(volumeArg, "volume");
    if (!(std::isfinite(*settings.volume) && *settings.volume >= 0))
      throw InvalidInput("volume must be finite and >= 0");
  }
  if (settings.count.has_value() == settings.volume.has_value())
    throw InvalidInput("give exactly one of count and volume");
}

std::vector<Attractor> toAttractors(const py::object& attractorsArg) {
  if (!py::isinstance<py::sequence>(attractorsArg) || py::isinstance<py::str>(attractorsArg))
    throw InvalidInput("attractors must be a sequence of mappings");
  std::vector<Attractor> attractors;
  for (const py::handle& a : py::reinterpret_borrow<py::sequence>(attractorsArg)) {
    const py::dict d = asDict(a, "each attractor");
    checkKeys(d, {"centre", "radius", "falloff"}, "an attractor");
    if (!d.contains("centre")) throw InvalidInput("an attractor needs a centre");
    Attractor at;
    at.centre = toVec3(d["centre"], "an attractor's centre");
    if (d.contains("radius")) at.radius = toFinite(d["radius"], "an attractor's radius");
    if (d.contains("falloff")) at.falloff = toFinite(d["falloff"], "an attractor's falloff");
    if (at.radius < 0 || !(at.falloff > 0)) throw InvalidInput("an attractor needs radius >= 0 and falloff > 0");
    attractors.push_back(at);
  }
  return attractors;
}

py::object wrapPlaced(const PlacedRecord& r) {
  py::dict p;
  p["item_path"] = r.itemPath;
  py::array_t<double> matrix({4, 4});
  std::copy(r.transform.begin(), r.transform.end(), matrix.mutable_data());
  p["matrix"] = matrix;
  p["position"] = vectorArray(r.pose.position);
  py::array_t<double> q(4);
  q.mutable_data()[0] = r.pose.rotation.w;
  q.mutable_data()[1] = r.pose.rotation.x;
  q.mutable_data()[2] = r.pose.rotation.y;
  q.mutable_data()[3] = r.pose.rotation.z;
  p["rotation"] = q;
  p["region"] = py::make_tuple(r.regionObject, r.regionPolygon);
  p["batch"] = r.batch;
  p["fitness"] = r.evaluation.fitness;
  py::dict terms;
  for (const PatternField& f : kPatterns) terms[f.name] = r.evaluation.scores.*(f.score);
  p["terms"] = terms;
  p["settle_steps"] = r.settleSteps;
  p["scale"] = r.scale;
  return simpleNamespace(p);
}

// What placement cost: candidates, settles and solver steps.
py::dict countersOf(const JobResult& result) {
  const PhysicsStats& ps = result.physics;
  return py::dict(py::arg("candidates_evaluated") = result.candidatesEvaluated,
                  py::arg("candidates_settled") = result.candidatesSettled,
                  py::arg("poses_predicted") = result.posesPredicted, py::arg("searches") = result.searches,
                  py::arg("searches_failed") = result.searchesFailed, py::arg("settles") = ps.settles,
                  py::arg("settle_steps") = ps.steps, py::arg("body_steps") = ps.bodySteps, py::arg("woken") = ps.woken,
                  py::arg("context") = ps.context, py::arg("unrested") = ps.unrested,
                  py::arg("contacts") = ps.contacts);
}

py::object wrapJobResult(JobResult result, const std::vector<SceneObject>& objects, std::uint64_t seed) {
  py::list placed;
  for (const PlacedRecord& r : result.placed) placed.append(wrapPlaced(r));
  py::list rejected;
  for (const RejectedRecord& r : result.rejected)
    rejected.append(simpleNamespace(py::dict(py::arg("item_path") = r.itemPath,
                                             py::arg("region") = py::make_tuple(r.regionObject, r.regionPolygon),
                                             py::arg("reason") = r.reason)));
  py::list full;
  for (const FullRegion& f : result.fullRegions)
    full.append(
        simpleNamespace(py::dict(py::arg("object") = f.regionObject, py::arg("polygon") = f.regionPolygon,
                                 py::arg("item") = f.item, py::arg("placed") = f.placed, py::arg("why") = f.why)));
  py::dict out;
  out["placed"] = placed;
  out["rejected"] = rejected;
  out["full_regions"] = full;
  out["warnings"] = result.warnings;
  out["unsettled"] = result.unsettled;
  out["timings"] = result.timings;
  out["counters"] = countersOf(result);
  out["seed"] = result.seed;
  out["analysis"] = wrapAnalysis(std::move(result.analysis), objects, seed);
  return simpleNamespace(out);
}

// The arguments are checked in this order, so that of several bad ones the first is named.
py::object place(const py::object& objectsArg, const py::object& libraryArg, const py::object& tagsArg,
                 const py::object& countArg, const py::object& volumeArg, const py::object& attractorsArg,
                 const py::object& contextArg, const py::object& fixedArg, const py::kwargs& kwargs) {
  JobSettings settings = toSettings(kwargs, true);
  Context* context = toContext(contextArg);
  setAmount(settings, countArg, volumeArg);
  const std::vector<SceneObject> objects = toObjects(objectsArg);
  const Library library = toLibrary(libraryArg);
  const TagSet tags = toTags(tagsArg);
  settings.placement.threads = settings.analysis.threads;  // one knob for the whole call
  settings.fixed = toFixed(fixedArg, library);
  settings.placement.attractors = toAttractors(attractorsArg);
  JobResult result;
  {
    py::gil_scoped_release release;
    result = placeClutter(objects, library, tags, settings, context);
  }
  return wrapJobResult(std::move(result), objects, settings.analysis.seed);
}

void bindPlaceClutter(py::module_& m) {
  m.def("place_clutter", &place, py::arg("objects"), py::arg("library"), py::arg("tags") = py::none(), py::kw_only(),
        py::arg("count") = py::none(), py::arg("volume") = py::none(), py::arg("attractors") = py::tuple(),
        py::arg("context") = py::none(), py::arg("fixed") = py::tuple(),
        R"doc(Place clutter on the scene's regions; see clutter_native.pyi for the input formats. The
settings are keywords: every one of settings_schema(), with its defaults().

Returns a namespace with placed (records with item_path, matrix, position, rotation, region, batch,
fitness, terms, settle_steps, scale), rejected (item_path, region, reason), full_regions (object,
polygon, item, placed, why: each region declared full, in order), warnings, unsettled,
timings, counters (what placement cost: candidates, settles, solver steps), seed and analysis. Raises ValueError for bad input and Cancelled when cancelled.)doc");
}

}  // namespace

void bindPlacement(py::module_& m) {
  bindItemShapes(m);
  bindPlaceClutter(m);
}

}  // namespace clutter::bindings
