#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>

#include "clutter/analysis.h"
#include "clutter/errors.h"
#include "clutter/tags.h"
#include "convert.h"
#include "job.h"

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
  std::optional<std::int64_t> capacity;
  std::uint64_t seed = 0;
};

}  // namespace

py::object wrapAnalysis(SceneAnalysis result, const std::vector<SceneObject>& objects, std::uint64_t seed) {
  PyAnalysis out;
  out.seed = seed;
  out.warnings = result.warnings;
  out.floorLevel = result.floorLevel;
  out.capacity = result.capacity;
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
                   const py::object& contextArg, const py::kwargs& kwargs) {
  const AnalysisSettings settings = toSettings(kwargs, false).analysis;
  Context* context = toContext(contextArg);
  const std::vector<SceneObject> objects = toObjects(objectsArg);
  const TagSet tags = toTags(tagsArg);
  const std::optional<Library> library =
      libraryArg.is_none() ? std::nullopt : std::optional<Library>(toLibrary(libraryArg));
  std::vector<std::string> warnings;
  tags.validate(library ? &*library : nullptr, warnings);
  SceneAnalysis result;
  {
    py::gil_scoped_release release;
    result = analyseForClutter(objects, tags, library ? &*library : nullptr, settings, warnings, context);
  }
  result.warnings.insert(result.warnings.begin(), warnings.begin(), warnings.end());
  return wrapAnalysis(std::move(result), objects, settings.seed);
}

void bindRegion(py::module_& m) {
  py::class_<PyRegion, std::shared_ptr<PyRegion>>(m, "Region",
                                                  "A connected set of upward-facing polygons of one object.")
      .def_property_readonly("object_index", [](const PyRegion& r) { return r.data.region.objectIndex; })
      .def_property_readonly("object_name", [](const PyRegion& r) { return r.objectName; })
      .def_property_readonly("first_polygon", [](const PyRegion& r) { return r.data.region.firstPolygon; })
      .def_property_readonly(
          "id", [](const PyRegion& r) { return py::make_tuple(r.objectName, r.data.region.firstPolygon); },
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
}

// SceneAnalysis.sample_points.
py::array_t<double> samplePoints(const PyAnalysis& a, const py::object& regionArg, const py::object& countArg,
                                 const py::object& seedArg) {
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
}

void bindSceneAnalysis(py::module_& m) {
  py::class_<PyAnalysis>(m, "SceneAnalysis")
      .def_readonly("regions", &PyAnalysis::regions, "Regions kept, ordered by object then first polygon.")
      .def_readonly("dropped", &PyAnalysis::dropped, "Regions dismissed, each with its drop_reason.")
      .def_readonly("warnings", &PyAnalysis::warnings)
      .def_readonly("shells", &PyAnalysis::shells,
                    "Names of the objects recognised as room shells: they occlude clearance rays only.")
      .def_readonly("floor_level", &PyAnalysis::floorLevel,
                    "Height of the room shells' floor, else of the scene's lowest point.")
      .def_readonly("capacity", &PyAnalysis::capacity,
                    "With a library (analyse_scene): the most of its items the kept regions hold side by side, "
                    "the count place_clutter caps a run with no fixed clutter at. None without one.")
      .def_readonly("seed", &PyAnalysis::seed)
      .def("sample_points", &samplePoints, py::arg("region"), py::arg("count"), py::arg("seed") = 0,
           "Uniform random points (count, 3) on kept region number `region`.");
}

void bindAnalyseScene(py::module_& m) {
  // The defaults in the docstring are the settings' own, so they cannot drift.
  std::string defaults;
  for (const auto& kv : settingsKeywords(JobSettings{}, false))
    defaults += (defaults.empty() ? "" : ", ") + py::str(kv.first).cast<std::string>() + "=" +
                py::repr(kv.second).cast<std::string>();
  static const std::string doc = R"doc(Find, weigh and filter the regions of a whole scene.

Each object is a mapping with keys name (str), vertices ((N, 3) float, world space),
loop_start and loop_total ((P,) int), loops ((L,) int vertex index per loop), optional
triangles ((T, 3) int) and optional attraction (float >= 0: 1 for furniture, the default, 0 for
an obstacle). Regions are found per object; visibility and clearance are traced against all
objects. tags, as for place_clutter, apply each tag's F_A and the region overrides just as
place_clutter does, so the weights are the ones it allocates by. library, as for place_clutter,
also drops the regions no item of their composition fits on, as place_clutter does; without it
compositions are not read.
Settings (keywords, defaults): )doc" +
                                 defaults + R"doc( (threads 0: one per core; results do not
depend on it). Room shells (a room object, floor, ceiling, wall slabs) are recognised, left out of
visibility and carry no region but the floor with floor_regions.
Raises ValueError for bad input and Cancelled when the context is cancelled.)doc";
  m.def("analyse_scene", &analyse, py::arg("objects"), py::kw_only(), py::arg("tags") = py::none(),
        py::arg("library") = py::none(), py::arg("context") = py::none(), doc.c_str());
}

}  // namespace

void bindAnalysis(py::module_& m) {
  bindRegion(m);
  bindSceneAnalysis(m);
  bindAnalyseScene(m);
}

}  // namespace clutter::bindings
