#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <set>

#include "clutter/analysis.h"
#include "clutter/job.h"
#include "clutter/errors.h"
#include "clutter/tags.h"
#include "convert.h"

namespace clutter::bindings {

namespace {

struct PyRegion {
  AnalysedRegion data;
  std::string objectName;
};

struct PyAnalysis {
  std::vector<std::shared_ptr<PyRegion>> regions, dropped;
  std::vector<std::string> warnings;
  std::vector<std::string> shells;  // names of the objects recognised as room shells
  double floorLevel = 0;
  std::uint64_t seed = 0;
};

const std::set<std::string> kObjectKeys{"name", "vertices", "loop_start", "loop_total", "loops", "triangles",
                                        "attraction"};

SceneObject toObject(const py::handle& item, std::size_t index) {
  if (!py::isinstance<py::dict>(item) && !py::hasattr(item, "keys"))
    throw InvalidInput("objects[" + std::to_string(index) + "] must be a mapping (dict)");
  const py::dict d = py::dict(py::reinterpret_borrow<py::object>(item));
  SceneObject o;
  if (!d.contains("name") || !py::isinstance<py::str>(d["name"]))
    throw InvalidInput("objects[" + std::to_string(index) + "] needs a 'name' string");
  o.name = d["name"].cast<std::string>();
  for (const auto& kv : d) {
    const std::string key = py::str(kv.first).cast<std::string>();
    if (!kObjectKeys.count(key)) throw InvalidInput("object '" + o.name + "': unknown key '" + key + "'");
  }
  const std::string prefix = "object '" + o.name + "': ";
  for (const char* key : {"vertices", "loop_start", "loop_total", "loops"})
    if (!d.contains(key)) throw InvalidInput(prefix + "missing '" + key + "'");
  o.mesh.vertices = toPoints(d["vertices"], prefix + "vertices");
  o.mesh.loopStart = toIndices(d["loop_start"], prefix + "loop_start", 1);
  o.mesh.loopTotal = toIndices(d["loop_total"], prefix + "loop_total", 1);
  o.mesh.loops = toIndices(d["loops"], prefix + "loops", 1);
  if (d.contains("triangles") && !d["triangles"].is_none()) {
    const std::vector<Index> flat = toIndices(d["triangles"], prefix + "triangles", 2, 3);
    o.mesh.triangles.resize(flat.size() / 3);
    for (std::size_t t = 0; t < o.mesh.triangles.size(); ++t)
      o.mesh.triangles[t] = {flat[3 * t], flat[3 * t + 1], flat[3 * t + 2]};
  }
  if (d.contains("attraction")) {
    o.attraction = toReal(d["attraction"], prefix + "attraction");
  }
  return o;
}

VisibilityUse toVisibilityUse(const std::string& s) {
  if (s == "auto") return VisibilityUse::Automatic;
  if (s == "dismiss") return VisibilityUse::Dismiss;
  if (s == "weight") return VisibilityUse::Weight;
  throw InvalidInput("visibility_use must be 'auto', 'dismiss' or 'weight', got '" + s + "'");
}

HemisphereMode toHemisphere(const std::string& s) {
  if (s == "local") return HemisphereMode::Local;
  if (s == "furniture") return HemisphereMode::Furniture;
  if (s == "scene") return HemisphereMode::Scene;
  throw InvalidInput("hemisphere must be 'local', 'furniture' or 'scene', got '" + s + "'");
}

}  // namespace

std::vector<SceneObject> toObjects(const py::object& objectsArg) {
  if (py::isinstance<py::str>(objectsArg) || py::isinstance<py::dict>(objectsArg) ||
      !py::isinstance<py::sequence>(objectsArg))
    throw InvalidInput("objects must be a sequence of mappings, one per object");
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(objectsArg);
  std::vector<SceneObject> objects;
  std::set<std::string> names;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    objects.push_back(toObject(seq[i], i));
    if (!names.insert(objects.back().name).second)
      throw InvalidInput("object name '" + objects.back().name + "' is used twice; names must be unique");
  }
  return objects;
}

// The analysis keywords shared by analyse_scene and place_clutter; unknown ones are errors.
AnalysisSettings toAnalysisSettings(const py::kwargs& kwargs) {
  AnalysisSettings s;
  for (const auto& kv : kwargs) {
    const std::string key = py::str(kv.first).cast<std::string>();
    const py::handle v = kv.second;
    auto real = [&] { return toReal(v, key); };
    auto text = [&] {
      if (!py::isinstance<py::str>(v)) throw InvalidInput(key + " must be a string");
      return v.cast<std::string>();
    };
    auto whole = [&] { return static_cast<int>(toWhole(v, key, 0, 1000000000)); };
    if (key == "phi_degrees")
      s.phiDegrees = real();
    else if (key == "min_area")
      s.weighting.notionalMinArea = real();
    else if (key == "scene_scale")
      s.weighting.sceneScale = real();
    else if (key == "visibility_rays")
      s.weighting.visibilityRays = whole();
    else if (key == "visibility_threshold")
      s.weighting.visibilityThreshold = real();
    else if (key == "visibility_use")
      s.weighting.use = toVisibilityUse(text());
    else if (key == "hemisphere")
      s.hemisphere = toHemisphere(text());
    else if (key == "clearance_rays")
      s.clearanceRays = whole();
    else if (key == "floor_regions") {
      s.floorRegions = toBool(v, "floor_regions");
    } else if (key == "min_height_above_floor")
      s.minHeightAboveFloor = real();
    else if (key == "weld_tolerance")
      s.weldTolerance = real();
    else if (key == "threads")
      s.threads = whole();
    else
      throw InvalidInput("unknown setting '" + key + "'");
  }
  return s;
}

py::object wrapAnalysis(SceneAnalysis result, const std::vector<SceneObject>& objects, std::uint64_t seed) {
  PyAnalysis out;
  out.seed = seed;
  out.warnings = result.warnings;
  out.floorLevel = result.floorLevel;
  for (Index i : result.shells) out.shells.push_back(objects[i].name);
  auto wrap = [&](std::vector<AnalysedRegion>& from, std::vector<std::shared_ptr<PyRegion>>& to) {
    for (AnalysedRegion& a : from) {
      auto r = std::make_shared<PyRegion>();
      r->objectName = objects[a.region.objectIndex].name;
      r->data = std::move(a);
      to.push_back(std::move(r));
    }
  };
  wrap(result.regions, out.regions);
  wrap(result.dropped, out.dropped);
  return py::cast(std::move(out));
}

namespace {

py::object analyse(const py::object& objectsArg, const py::object& tagsArg, const py::object& libraryArg,
                   const py::object& seedArg, const py::object& contextArg, const py::kwargs& kwargs) {
  const std::uint64_t seed = toSeed(seedArg);
  Context* context = toContext(contextArg);
  const std::vector<SceneObject> objects = toObjects(objectsArg);
  const TagSet tags = toTags(tagsArg);
  const std::optional<Library> library =
      libraryArg.is_none() ? std::nullopt : std::optional<Library>(toLibrary(libraryArg));
  AnalysisSettings settings = toAnalysisSettings(kwargs);
  settings.seed = seed;
  std::vector<std::string> warnings;
  tags.validate(library ? &*library : nullptr, warnings);
  SceneAnalysis result;
  {
    py::gil_scoped_release release;
    result = analyseScene(objects, settings, context);
    applyTags(result, objects, tags, settings.weighting);
    tags.warnUnmatched(objects, result, warnings);
    if (library) dropRegionsNoItemFits(result, objects, *library, tags, settings);
  }
  result.warnings.insert(result.warnings.begin(), warnings.begin(), warnings.end());
  return wrapAnalysis(std::move(result), objects, seed);
}

}  // namespace

void bindAnalysis(py::module_& m) {
  py::class_<PyRegion, std::shared_ptr<PyRegion>>(m, "Region", "A connected set of upward-facing polygons of one object.")
      .def_property_readonly("object_index", [](const PyRegion& r) { return r.data.region.objectIndex; })
      .def_property_readonly("object_name", [](const PyRegion& r) { return r.objectName; })
      .def_property_readonly("first_polygon", [](const PyRegion& r) { return r.data.region.firstPolygon; })
      .def_property_readonly("id", [](const PyRegion& r) { return py::make_tuple(r.objectName, r.data.region.firstPolygon); },
                             "Stable id: (object name, lowest polygon index).")
      .def_property_readonly("polygons",
                             [](const PyRegion& r) {
                               const auto& p = r.data.region.polygons;
                               py::array_t<std::int64_t> out(static_cast<py::ssize_t>(p.size()));
                               std::copy(p.begin(), p.end(), out.mutable_data());
                               return out;
                             })
      .def_property_readonly("area", [](const PyRegion& r) { return r.data.region.area; })
      .def_property_readonly("normal", [](const PyRegion& r) { return vectorArray(r.data.region.normal); })
      .def_property_readonly("centroid", [](const PyRegion& r) { return vectorArray(r.data.region.centroid); })
      .def_property_readonly("plane_offset", [](const PyRegion& r) { return r.data.region.planeOffset; })
      .def_property_readonly("bounds_min", [](const PyRegion& r) { return vectorArray(r.data.region.bounds.min); })
      .def_property_readonly("bounds_max", [](const PyRegion& r) { return vectorArray(r.data.region.bounds.max); })
      .def_property_readonly("boundary_loops",
                             [](const PyRegion& r) {
                               py::list loops;
                               for (const auto& loop : r.data.region.boundaryLoops) loops.append(pointsArray(loop));
                               return loops;
                             })
      .def_property_readonly("visibility", [](const PyRegion& r) { return r.data.visibility; })
      .def_property_readonly("clearance", [](const PyRegion& r) { return r.data.clearance; })
      .def_property_readonly("weight", [](const PyRegion& r) { return r.data.score.weight; })
      .def_property_readonly("drop_reason",
                             [](const PyRegion& r) -> py::object {
                               if (r.data.score.dropReason.empty()) return py::none();
                               return py::str(r.data.score.dropReason);
                             })
      .def("__repr__", [](const PyRegion& r) {
        return "<Region " + r.objectName + ":" + std::to_string(r.data.region.firstPolygon) +
               " area=" + std::to_string(r.data.region.area) + " z=" + std::to_string(r.data.region.centroid.z) +
               " visibility=" + std::to_string(r.data.visibility) + " weight=" + std::to_string(r.data.score.weight) +
               (r.data.score.dropReason.empty() ? "" : " dropped: " + r.data.score.dropReason) + ">";
      });

  py::class_<PyAnalysis>(m, "SceneAnalysis")
      .def_readonly("regions", &PyAnalysis::regions, "Regions kept, ordered by object then first polygon.")
      .def_readonly("dropped", &PyAnalysis::dropped, "Regions dismissed, each with its drop_reason.")
      .def_readonly("warnings", &PyAnalysis::warnings)
      .def_readonly("shells", &PyAnalysis::shells,
                    "Names of the objects recognised as room shells: they occlude clearance rays only.")
      .def_readonly("floor_level", &PyAnalysis::floorLevel,
                    "Height of the room shells' floor, else of the scene's lowest point.")
      .def_readonly("seed", &PyAnalysis::seed)
      .def(
          "sample_points",
          [](const PyAnalysis& a, const py::object& regionArg, const py::object& countArg, const py::object& seedArg) {
            const py::int_ index = toInteger(regionArg, "region");
            if (index < py::int_(0) || index >= py::int_(a.regions.size()))
              throw InvalidInput("region " + py::repr(index).cast<std::string>() + " is out of range: there are " +
                                 std::to_string(a.regions.size()) + " kept regions");
            const std::size_t region = index.cast<std::size_t>();
            const std::size_t count = toWhole(countArg, "count", 0, 100000000);
            const std::uint64_t seed = toSeed(seedArg);
            const RegionSampler& sampler = *a.regions[region]->data.sampler;
            if (!(sampler.area() > 0)) throw InvalidInput("region " + std::to_string(region) + " has no area");
            std::vector<Vec3> points(count);
            {
              py::gil_scoped_release release;
              Random random(seed);
              for (Vec3& p : points) p = sampler.sample(random);
            }
            return pointsArray(points);
          },
          py::arg("region"), py::arg("count"), py::arg("seed") = 0,
          "Uniform random points (count, 3) on kept region number `region`.");

  m.def("analyse_scene", &analyse, py::arg("objects"), py::kw_only(), py::arg("tags") = py::none(),
        py::arg("library") = py::none(), py::arg("seed") = 0, py::arg("context") = py::none(),
        R"doc(Find, weigh and filter the regions of a whole scene.

Each object is a mapping with keys name (str), vertices ((N, 3) float, world space),
loop_start and loop_total ((P,) int), loops ((L,) int vertex index per loop), optional
triangles ((T, 3) int) and optional attraction (float >= 0: 1 for furniture, the default, 0 for
an obstacle). Regions are found per object; visibility and clearance are traced against all
objects. tags, as for place_clutter, apply each tag's F_A and the region overrides just as
place_clutter does, so the weights are the ones it allocates by. library, as for place_clutter,
also drops the regions no item of their composition fits on, as place_clutter does; without it
compositions are not read.
Settings (keywords, defaults): phi_degrees=10, min_area=0.01, scene_scale=1, visibility_rays=16,
visibility_threshold=0.1, visibility_use='auto', hemisphere='furniture', clearance_rays=16,
floor_regions=False, min_height_above_floor=0.1, weld_tolerance=1e-6, threads=0 (0: one per
core; results do not depend on it). Room shells (a room object, floor, ceiling, wall slabs) are
recognised, left out of visibility and carry no region but the floor with floor_regions.
Raises ValueError for bad input and Cancelled when the context is cancelled.)doc");
}

}  // namespace clutter::bindings
