#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <set>

#include "clutter/allocation.h"
#include "clutter/errors.h"
#include "clutter/fixed_clutter.h"
#include "clutter/job.h"
#include "convert.h"

namespace clutter::bindings {

namespace {

double toFinite(const py::handle& v, const std::string& what) {
  const double d = toReal(v, what);
  if (!std::isfinite(d)) throw InvalidInput(what + " must be finite");
  return d;
}

Vec3 toVec3(const py::handle& v, const std::string& what) {
  const std::vector<double> d = toDoubles(v, what);
  if (d.size() != 3) throw InvalidInput(what + " must have 3 components");
  for (double x : d)
    if (!std::isfinite(x)) throw InvalidInput(what + " must be finite");
  return {d[0], d[1], d[2]};
}

py::dict asDict(const py::handle& v, const std::string& what) {
  if (!py::isinstance<py::dict>(v)) throw InvalidInput(what + " must be a mapping (dict)");
  return py::reinterpret_borrow<py::dict>(v);
}

void checkKeys(const py::dict& d, const std::set<std::string>& allowed, const std::string& what) {
  for (const auto& kv : d) {
    const std::string key = py::str(kv.first).cast<std::string>();
    if (!allowed.count(key)) throw InvalidInput(what + ": unknown key '" + key + "'");
  }
}

const std::map<std::string, std::optional<double> ClassParams::Patterns::*> kPatternNames{
    {"containment", &ClassParams::Patterns::containment},
    {"positional", &ClassParams::Patterns::positional},
    {"default_orientation", &ClassParams::Patterns::defaultOrientation},
    {"orientation_conformity", &ClassParams::Patterns::orientationConformity},
    {"boundary_alignment", &ClassParams::Patterns::boundaryAlignment},
    {"disruption", &ClassParams::Patterns::disruption},
    {"attractor", &ClassParams::Patterns::attractor},
    {"facing", &ClassParams::Patterns::facing}};

const std::map<std::string, int> kAxes{{"+x", 0}, {"-x", 1}, {"+y", 2}, {"-y", 3}, {"+z", 4}, {"-z", 5}};


Composition toComposition(const py::handle& v, const std::string& what) {
  Composition out;
  for (const auto& kv : asDict(v, what)) {
    if (!py::isinstance<py::str>(kv.first)) throw InvalidInput(what + ": class paths must be strings");
    out.emplace_back(kv.first.cast<std::string>(), toFinite(kv.second, what + " weight of '" + kv.first.cast<std::string>() + "'"));
  }
  return out;
}

Tag toTag(const py::handle& v, const std::string& what) {
  const py::dict d = asDict(v, what);
  checkKeys(d, {"composition", "attraction", "neatness"}, what);
  Tag tag;
  if (d.contains("composition")) tag.composition = toComposition(d["composition"], what + " composition");
  if (d.contains("attraction")) tag.attraction = toFinite(d["attraction"], what + " attraction");
  if (d.contains("neatness")) tag.neatness = toFinite(d["neatness"], what + " neatness");
  return tag;
}

}  // namespace

Library toLibrary(const py::handle& value) {
  if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value))
    throw InvalidInput("library must be a sequence of mappings, one per class or item");
  Library library;
  for (const py::handle& entry : py::reinterpret_borrow<py::sequence>(value)) {
    const py::dict d = asDict(entry, "each library entry");
    if (!d.contains("path") || !py::isinstance<py::str>(d["path"])) throw InvalidInput("each library entry needs a 'path' string");
    const std::string path = d["path"].cast<std::string>();
    const std::string what = "library entry '" + path + "'";
    checkKeys(d, {"path", "item", "size", "centre_offset", "hull", "mesh_vertices", "mesh_triangles", "edge_weight",
                  "neatness", "batch_likelihood", "notional_scale", "facing_axis", "carries", "patterns", "name",
                  "scale_range", "yaw_range"},
              what);
    const auto slash = path.rfind('/');
    const std::string parentPath = slash == std::string::npos ? "" : path.substr(0, slash);
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    const int parent = library.find(parentPath);
    if (parent < 0) throw InvalidInput(what + ": its parent class '" + parentPath + "' comes later or is missing");
    ClassParams params;
    if (d.contains("edge_weight")) params.edgeWeight = toFinite(d["edge_weight"], what + " edge_weight");
    if (d.contains("neatness")) params.neatness = toFinite(d["neatness"], what + " neatness");
    if (d.contains("batch_likelihood")) params.batchLikelihood = toFinite(d["batch_likelihood"], what + " batch_likelihood");
    if (d.contains("notional_scale")) params.notionalScale = toFinite(d["notional_scale"], what + " notional_scale");
    if (d.contains("facing_axis")) {
      const std::string axis = py::str(d["facing_axis"]).cast<std::string>();
      if (!kAxes.count(axis)) throw InvalidInput(what + ": facing_axis must be one of +x -x +y -y +z -z");
      params.facingAxis = kAxes.at(axis);
    }
    if (d.contains("carries") && !d["carries"].is_none()) {
      if (!py::isinstance<py::bool_>(d["carries"]) && !py::isinstance(d["carries"], py::module_::import("numpy").attr("bool_")))
        throw InvalidInput(what + ": carries must be True, False or None (inferred from the mesh)");
      params.carries = py::bool_(d["carries"]).cast<bool>();
    }
    for (const auto& [key, range] : {std::pair{"scale_range", &params.scaleRange}, std::pair{"yaw_range", &params.yawRange}})
      if (d.contains(key) && !d[key].is_none()) {  // checked by the library, which names the class
        const std::vector<double> r = toDoubles(d[key], what + " " + key);
        if (r.size() != 2) throw InvalidInput(what + ": " + key + " must be (low, high)");
        *range = std::array<double, 2>{r[0], r[1]};
      }
    if (d.contains("patterns")) {
      const py::dict p = asDict(d["patterns"], what + " patterns");
      for (const auto& kv : p) {
        const std::string key = py::str(kv.first).cast<std::string>();
        auto it = kPatternNames.find(key);
        if (it == kPatternNames.end()) throw InvalidInput(what + ": unknown pattern '" + key + "'");
        params.patterns.*(it->second) = toFinite(kv.second, what + " pattern " + key);
      }
    }
    const bool item = d.contains("item") && toBool(d["item"], what + " item");
    if (item) {
      if (!d.contains("size")) throw InvalidInput(what + ": an item needs a size");
      ItemShape shape;
      shape.size = toVec3(d["size"], what + " size");
      if (d.contains("centre_offset")) shape.centreOffset = toVec3(d["centre_offset"], what + " centre_offset");
      if (d.contains("hull") && !d["hull"].is_none()) shape.hull = toPoints(d["hull"], what + " hull");
      if (d.contains("mesh_vertices") != d.contains("mesh_triangles"))
        throw InvalidInput(what + ": give mesh_vertices and mesh_triangles together");
      ItemMesh mesh;
      if (d.contains("mesh_vertices")) {
        mesh.vertices = toPoints(d["mesh_vertices"], what + " mesh_vertices");
        const std::vector<Index> flat = toIndices(d["mesh_triangles"], what + " mesh_triangles", 2, 3);
        for (std::size_t t = 0; t + 2 < flat.size(); t += 3) mesh.triangles.push_back({flat[t], flat[t + 1], flat[t + 2]});
      }
      library.addItem(parent, name, shape, params, mesh);
    } else {
      library.addClass(parent, name, params);
    }
  }
  return library;
}

TagSet toTags(const py::handle& v) {
  TagSet tags;
  if (v.is_none()) return tags;
  const py::dict d = asDict(v, "tags");
  checkKeys(d, {"default", "objects", "regions"}, "tags");
  if (d.contains("default")) tags.defaultTag = toTag(d["default"], "the default tag");
  if (d.contains("objects"))
    for (const auto& kv : asDict(d["objects"], "tags['objects']")) {
      if (!py::isinstance<py::str>(kv.first)) throw InvalidInput("tags['objects'] keys must be object names (str)");
      const std::string name = kv.first.cast<std::string>();
      tags.objectTags[name] = toTag(kv.second, "the tag of '" + name + "'");
    }
  if (d.contains("regions")) {
    if (!py::isinstance<py::sequence>(d["regions"])) throw InvalidInput("tags['regions'] must be a list of overrides");
    for (const py::handle& e : py::reinterpret_borrow<py::sequence>(d["regions"])) {
      const py::dict o = asDict(e, "each region override");
      checkKeys(o, {"object", "polygon", "enabled", "composition", "weight_scale"}, "a region override");
      if (!o.contains("object") || !o.contains("polygon")) throw InvalidInput("a region override needs 'object' and 'polygon'");
      RegionOverride r;
      if (!py::isinstance<py::str>(o["object"])) throw InvalidInput("a region override's object must be a name (str)");
      r.object = o["object"].cast<std::string>();
      r.firstPolygon = static_cast<Index>(toWhole(o["polygon"], "the polygon of a region override of '" + r.object + "'", 0,
                                                  kNoIndex - 1));
      const std::string what = "the override of region " + r.object + ":" + std::to_string(r.firstPolygon);
      if (o.contains("enabled")) r.enabled = toBool(o["enabled"], what + " enabled");
      if (o.contains("composition")) r.composition = toComposition(o["composition"], what + " composition");
      if (o.contains("weight_scale")) r.weightScale = toFinite(o["weight_scale"], what + " weight_scale");
      tags.regionOverrides.push_back(std::move(r));
    }
  }
  return tags;
}

namespace {

std::pair<int, int> toRange(const py::handle& v, const std::string& what) {
  const std::vector<double> d = toDoubles(v, what);
  if (d.size() != 2 || d[0] != std::floor(d[0]) || d[1] != std::floor(d[1]) || d[0] < 1 || d[1] > 100000)
    throw InvalidInput(what + " must be (minimum, maximum) whole numbers in [1, 100000]");
  return {static_cast<int>(d[0]), static_cast<int>(d[1])};
}

}  // namespace

namespace {

// place_clutter's fixed items: [{"item_path", "matrix"}] (see fixedClutter).
std::vector<std::pair<Body, SettleResult>> toFixed(const py::handle& value, const Library& library) {
  if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value))
    throw InvalidInput("fixed must be a sequence of mappings with item_path and matrix");
  std::vector<std::pair<Body, SettleResult>> out;
  for (const py::handle& entry : py::reinterpret_borrow<py::sequence>(value)) {
    std::string what = "fixed item " + std::to_string(out.size());
    const py::dict d = asDict(entry, what);
    checkKeys(d, {"item_path", "matrix"}, what);
    if (!d.contains("item_path") || !py::isinstance<py::str>(d["item_path"]) || !d.contains("matrix"))
      throw InvalidInput(what + " needs an item_path string and a matrix");
    const std::string path = d["item_path"].cast<std::string>();
    what += " ('" + path + "')";
    const std::vector<double> flat = toDoubles(
        py::module_::import("numpy").attr("asarray")(d["matrix"], "float64").attr("ravel")(), what + " matrix");
    if (flat.size() != 16) throw InvalidInput(what + ": matrix must be 4 x 4");
    std::array<double, 16> matrix{};
    std::copy(flat.begin(), flat.end(), matrix.begin());
    out.push_back(fixedClutter(library, path, matrix, what));
  }
  return out;
}

}  // namespace

// Declared in bind_analysis.cpp.
std::vector<SceneObject> toObjects(const py::object& objects);
AnalysisSettings toAnalysisSettings(const py::kwargs& kwargs);
py::object wrapAnalysis(SceneAnalysis analysis, const std::vector<SceneObject>& objects, std::uint64_t seed);

void bindPlacement(py::module_& m) {
  m.def(
      "item_shapes",
      [](const py::object& libraryArg) {
        const Library library = toLibrary(libraryArg);
        py::dict out;
        static const char* kinds[] = {"box", "cylinder", "hull"};
        for (std::size_t node = 0; node < library.nodeCount(); ++node) {
          const int n = static_cast<int>(node);
          if (!library.isItem(n)) continue;
          const ShapeFacts& f = library.facts(n);
          const std::optional<bool> carries = library.resolve(n).carries;
          py::list carry;
          for (std::size_t face = 0; face < 6; ++face) carry.append(carries.value_or(f.carries[face]));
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
      },
      py::arg("library"),
      R"doc(What each item's mesh says, as place_clutter measures it: {item path: {collider ("box",
"cylinder" or "hull"), axis, radius, may_lie, mass_centre (about the box centre), hull_fill,
top_cover (per die face up: +z, -z, +x, -x, +y, -y), carries (per die face, after the class's
carries parameter)}}.)doc");
  m.def(
      "place_clutter",
      [](const py::object& objectsArg, const py::object& libraryArg, const py::object& tagsArg,
         const py::object& countArg, const py::object& volumeArg, const py::object& seedArg,
         const py::object& population, const py::object& generations, const py::object& shapeArg,
         const py::object& attractorsArg, const py::object& contextArg, const py::object& fixedArg,
         const py::kwargs& kwargs) {
        const std::uint64_t seed = toSeed(seedArg);
        Context* context = toContext(contextArg);
        std::optional<std::int64_t> count;
        if (!countArg.is_none())
          count = static_cast<std::int64_t>(toWhole(countArg, "count", 0, static_cast<std::uint64_t>(kMaxItemCount)));
        std::optional<double> volume;
        if (!volumeArg.is_none()) {
          volume = toReal(volumeArg, "volume");
          if (!(std::isfinite(*volume) && *volume >= 0)) throw InvalidInput("volume must be finite and >= 0");
        }
        if (count.has_value() == volume.has_value()) throw InvalidInput("give exactly one of count and volume");
        if (!py::isinstance<py::str>(shapeArg)) throw InvalidInput("collision_shape must be 'auto', 'box' or 'hull'");
        const std::string shape = shapeArg.cast<std::string>();
        const std::vector<SceneObject> objects = toObjects(objectsArg);
        const Library library = toLibrary(libraryArg);
        const TagSet tags = toTags(tagsArg);
        JobSettings settings;
        settings.analysis = toAnalysisSettings(kwargs);
        settings.analysis.seed = seed;
        settings.placement.threads = settings.analysis.threads;  // one knob for the whole call
        settings.count = count;
        settings.volume = volume;
        settings.fixed = toFixed(fixedArg, library);
        const auto [pMin, pMax] = toRange(population, "population");
        const auto [gMin, gMax] = toRange(generations, "generations");
        settings.minimumBudget = {pMin, gMin};
        settings.maximumBudget = {pMax, gMax};
        if (shape == "box")
          settings.physics.shape = CollisionShape::Box;
        else if (shape == "hull")
          settings.physics.shape = CollisionShape::ConvexHull;
        else if (shape == "auto")
          settings.physics.shape = CollisionShape::Auto;
        else
          throw InvalidInput("collision_shape must be 'auto', 'box' or 'hull', got '" + shape + "'");
        if (!py::isinstance<py::sequence>(attractorsArg) || py::isinstance<py::str>(attractorsArg))
          throw InvalidInput("attractors must be a sequence of mappings");
        for (const py::handle& a : py::reinterpret_borrow<py::sequence>(attractorsArg)) {
          const py::dict d = asDict(a, "each attractor");
          checkKeys(d, {"centre", "radius", "falloff"}, "an attractor");
          if (!d.contains("centre")) throw InvalidInput("an attractor needs a centre");
          Attractor at;
          at.centre = toVec3(d["centre"], "an attractor's centre");
          if (d.contains("radius")) at.radius = toFinite(d["radius"], "an attractor's radius");
          if (d.contains("falloff")) at.falloff = toFinite(d["falloff"], "an attractor's falloff");
          if (at.radius < 0 || !(at.falloff > 0)) throw InvalidInput("an attractor needs radius >= 0 and falloff > 0");
          settings.placement.attractors.push_back(at);
        }
        JobResult result;
        {
          py::gil_scoped_release release;
          result = placeClutter(objects, library, tags, settings, context);
        }
        py::list placed;
        for (const PlacedRecord& r : result.placed) {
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
          const PatternScores& s = r.evaluation.scores;
          p["terms"] = py::dict(py::arg("containment") = s.containment, py::arg("positional") = s.positional,
                                py::arg("default_orientation") = s.defaultOrientation,
                                py::arg("orientation_conformity") = s.orientationConformity,
                                py::arg("boundary_alignment") = s.boundaryAlignment, py::arg("disruption") = s.disruption,
                                py::arg("attractor") = s.attractor, py::arg("facing") = s.facing);
          p["settle_steps"] = r.settleSteps;
          p["scale"] = r.scale;
          placed.append(py::module_::import("types").attr("SimpleNamespace")(**p));
        }
        py::list rejected;
        for (const RejectedRecord& r : result.rejected)
          rejected.append(py::module_::import("types").attr("SimpleNamespace")(
              py::arg("item_path") = r.itemPath, py::arg("region") = py::make_tuple(r.regionObject, r.regionPolygon),
              py::arg("reason") = r.reason));
        py::dict out;
        out["placed"] = placed;
        out["rejected"] = rejected;
        out["warnings"] = result.warnings;
        out["unsettled"] = result.unsettled;
        out["timings"] = result.timings;
        const PhysicsStats& ps = result.physics;
        out["counters"] = py::dict(
            py::arg("candidates_evaluated") = result.candidatesEvaluated,
            py::arg("candidates_settled") = result.candidatesSettled, py::arg("poses_predicted") = result.posesPredicted,
            py::arg("settles") = ps.settles, py::arg("settle_steps") = ps.steps, py::arg("body_steps") = ps.bodySteps,
            py::arg("woken") = ps.woken, py::arg("context") = ps.context, py::arg("unrested") = ps.unrested, py::arg("contacts") = ps.contacts);
        out["seed"] = result.seed;
        out["analysis"] = wrapAnalysis(std::move(result.analysis), objects, seed);
        return py::module_::import("types").attr("SimpleNamespace")(**out);
      },
      py::arg("objects"), py::arg("library"), py::arg("tags") = py::none(), py::kw_only(), py::arg("count") = py::none(),
      py::arg("volume") = py::none(), py::arg("seed") = 0, py::arg("population") = py::make_tuple(8, 35),
      py::arg("generations") = py::make_tuple(8, 30), py::arg("collision_shape") = "auto",
      py::arg("attractors") = py::tuple(), py::arg("context") = py::none(), py::arg("fixed") = py::tuple(),
      R"doc(Place clutter on the scene's regions; see clutter_native.pyi for the input formats.

Returns a namespace with placed (dicts with item_path, matrix, position, rotation, region, batch,
fitness, terms, settle_steps, scale), rejected (item_path, region, reason), warnings, unsettled,
timings, counters (what placement cost: candidates, settles, solver steps), seed and analysis. Raises ValueError for bad input and Cancelled when cancelled.)doc");
}

}  // namespace clutter::bindings
