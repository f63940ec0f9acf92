// The converters declared in convert.h, Python to core and back: each checks its input and raises
// ValueError (InvalidInput) naming the field at fault.
#include "convert.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include "clutter/errors.h"
#include "fixed_clutter.h"
#include "job.h"
#include "names.h"

namespace py = pybind11;

namespace clutter::bindings {

namespace {

py::array toNumeric(const py::handle& value, const std::string& what, const char* kinds, const char* expected) {
  py::array array;
  try {
    array = py::array::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!array) throw InvalidInput(what + " must be an array of " + expected);
  const char kind = array.dtype().kind();
  if (!std::strchr(kinds, kind))
    throw InvalidInput(what + " must be an array of " + expected + ", got dtype " +
                       py::str(array.dtype()).cast<std::string>());
  return array;
}

std::string shapeOf(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

std::vector<Vec3> toPoints(const py::handle& value, const std::string& what) {
  const py::array raw = toNumeric(value, what, "f", "floats (float32 or float64)");
  if (raw.ndim() != 2 || raw.shape(1) != 3) throw InvalidInput(what + " must have shape (n, 3), got " + shapeOf(raw));
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  const auto r = a.unchecked<2>();
  std::vector<Vec3> out(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) out[static_cast<std::size_t>(i)] = {r(i, 0), r(i, 1), r(i, 2)};
  return out;
}

std::vector<Index> toIndices(const py::handle& value, const std::string& what, int ndim, int columns) {
  const py::array raw = toNumeric(value, what, "iu", "integers");
  if (raw.ndim() != ndim || (ndim == 2 && raw.shape(1) != columns))
    throw InvalidInput(what + " must have shape " + (ndim == 1 ? "(n,)" : "(n, " + std::to_string(columns) + ")") +
                       ", got " + shapeOf(raw));
  if (raw.dtype().kind() == 'u' && raw.itemsize() == 8) {
    const auto a = py::array_t<std::uint64_t, py::array::c_style>::ensure(raw);
    std::vector<Index> out(static_cast<std::size_t>(a.size()));
    for (py::ssize_t i = 0; i < a.size(); ++i) {
      if (a.data()[i] >= kNoIndex)
        throw InvalidInput(what + " holds index " + std::to_string(a.data()[i]) + ", out of range");
      out[static_cast<std::size_t>(i)] = static_cast<Index>(a.data()[i]);
    }
    return out;
  }
  const auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(raw);
  std::vector<Index> out(static_cast<std::size_t>(a.size()));
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    const std::int64_t v = a.data()[i];
    if (v < 0 || v >= static_cast<std::int64_t>(kNoIndex))
      throw InvalidInput(what + " holds index " + std::to_string(v) + ", out of range");
    out[static_cast<std::size_t>(i)] = static_cast<Index>(v);
  }
  return out;
}

std::string toText(const py::handle& value, const std::string& what) {
  Py_ssize_t size = 0;
  const char* text = PyUnicode_AsUTF8AndSize(py::str(value).ptr(), &size);
  if (!text) {
    PyErr_Clear();
    throw InvalidInput(what + " " + py::repr(value).cast<std::string>() +
                       " holds a lone surrogate, which is not text that UTF-8 can hold");
  }
  return std::string(text, static_cast<std::size_t>(size));
}

double toReal(const py::handle& value, const std::string& what) {
  PyObject* v = value.ptr();
  const bool scalar = PyFloat_Check(v) || PyLong_Check(v) ||
                      (PyObject_HasAttrString(v, "__float__") &&
                       (!PyObject_HasAttrString(v, "ndim") || py::getattr(value, "ndim").cast<int>() == 0));
  if (PyBool_Check(v) || PyUnicode_Check(v) || !scalar) throw InvalidInput(what + " must be a number");
  PyObject* real = PyNumber_Float(v);
  if (!real) {
    if (!PyErr_ExceptionMatches(PyExc_OverflowError)) throw py::error_already_set();
    PyErr_Clear();
    return PyNumber_Check(v) && PyObject_RichCompareBool(v, py::int_(0).ptr(), Py_LT) == 1 ? -INFINITY : INFINITY;
  }
  return py::reinterpret_steal<py::float_>(real).cast<double>();
}

std::vector<double> toDoubles(const py::handle& value, const std::string& what) {
  const py::array raw = toNumeric(value, what, "fiu", "real numbers");
  if (raw.ndim() != 1) throw InvalidInput(what + " must be 1-dimensional, got shape " + shapeOf(raw));
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  return std::vector<double>(a.data(), a.data() + a.size());
}

namespace {

std::string reprOf(const py::handle& value) {
  std::string text = py::repr(value).cast<std::string>();
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

}  // namespace

py::int_ toInteger(const py::handle& value, const std::string& what) {
  const std::string wrong = what + " must be a whole number, got " + reprOf(value);
  PyObject* v = value.ptr();
  if (PyBool_Check(v) ||
      PyObject_TypeCheck(v, reinterpret_cast<PyTypeObject*>(py::module_::import("numpy").attr("bool_").ptr())))
    throw InvalidInput(wrong);
  py::int_ whole;
  if (PyFloat_Check(v)) {
    const double d = PyFloat_AsDouble(v);
    if (!std::isfinite(d) || d != std::floor(d)) throw InvalidInput(wrong);
    whole = py::int_(py::reinterpret_steal<py::object>(PyLong_FromDouble(d)));
  } else if (PyIndex_Check(v)) {
    whole = py::reinterpret_steal<py::int_>(PyNumber_Index(v));
    if (!whole) throw py::error_already_set();
  } else {
    throw InvalidInput(wrong);
  }
  return whole;
}

std::uint64_t toWhole(const py::handle& value, const std::string& what, std::uint64_t lo, std::uint64_t hi) {
  const std::string range =
      "[" + std::to_string(lo) + ", " + (hi == UINT64_MAX ? std::string("2**64)") : std::to_string(hi) + "]");
  const std::string wrong = what + " must be a whole number in " + range + ", got " + reprOf(value);
  py::int_ whole;
  try {
    whole = toInteger(value, what);
  } catch (const InvalidInput&) {
    throw InvalidInput(wrong);
  }
  if (whole < py::int_(lo) || whole > py::int_(hi)) throw InvalidInput(wrong);
  return whole.cast<std::uint64_t>();
}

std::uint64_t toSeed(const py::handle& value, const std::string& what) { return toWhole(value, what, 0, UINT64_MAX); }

bool toBool(const py::handle& value, const std::string& what) {
  if (PyBool_Check(value.ptr()) || py::isinstance(value, py::module_::import("numpy").attr("bool_")))
    return py::bool_(py::reinterpret_borrow<py::object>(value)).cast<bool>();
  throw InvalidInput(what + " must be True or False, got " + reprOf(value));
}

Context* toContext(const py::handle& value) {
  if (value.is_none()) return nullptr;
  if (!py::isinstance<Context>(value))
    throw InvalidInput("context must be a clutter_native.Context or None, got " + reprOf(value));
  return value.cast<Context*>();
}

py::array_t<double> pointsArray(const std::vector<Vec3>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    w(k, 0) = points[i].x;
    w(k, 1) = points[i].y;
    w(k, 2) = points[i].z;
  }
  return out;
}

py::array_t<double> vectorArray(const Vec3& v) {
  py::array_t<double> out(3);
  out.mutable_data()[0] = v.x;
  out.mutable_data()[1] = v.y;
  out.mutable_data()[2] = v.z;
  return out;
}

// ---------------------------------------------------------------- scene objects, analysis keywords

namespace {

const std::set<std::string> kObjectKeys{"name",  "vertices",  "loop_start", "loop_total",
                                        "loops", "triangles", "attraction"};

SceneObject toObject(const py::handle& item, std::size_t index) {
  if (!py::isinstance<py::dict>(item) && !py::hasattr(item, "keys"))
    throw InvalidInput("objects[" + std::to_string(index) + "] must be a mapping (dict)");
  const py::dict d = py::dict(py::reinterpret_borrow<py::object>(item));
  SceneObject o;
  if (!d.contains("name") || !py::isinstance<py::str>(d["name"]))
    throw InvalidInput("objects[" + std::to_string(index) + "] needs a 'name' string");
  o.name = toText(d["name"], "the name of objects[" + std::to_string(index) + "]");
  for (const auto& kv : d) {
    const std::string key = toText(kv.first, "a key of object '" + o.name + "'");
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

namespace {

template <class Settings>
const SettingSpec<Settings>* findSpec(const std::vector<SettingSpec<Settings>>& schema, const std::string& name) {
  for (const SettingSpec<Settings>& spec : schema)
    if (name == spec.name) return &spec;
  return nullptr;
}

// "'a', 'b' or 'c'", for error messages.
template <class Settings>
std::string choiceList(const SettingSpec<Settings>& spec) {
  std::string out;
  for (std::size_t i = 0; i < spec.choices.size(); ++i)
    out += std::string(i == 0 ? "" : i + 1 == spec.choices.size() ? " or " : ", ") + "'" + spec.choices[i].name + "'";
  return out;
}

// One keyword into `settings` by its entry; its bounds are checked later (settingProblems), but for
// whole numbers, which must fit before they are held.
template <class Settings>
void readSetting(const SettingSpec<Settings>& spec, const py::handle& v, Settings& settings) {
  const std::string name = spec.name;
  const auto lo = static_cast<std::uint64_t>(spec.min), hi = static_cast<std::uint64_t>(spec.max);
  switch (spec.kind) {
    case SettingKind::Real:
      return spec.set(settings, 0, toReal(v, name));
    case SettingKind::Whole:
      return spec.set(settings, 0, static_cast<double>(toWhole(v, name, lo, hi)));
    case SettingKind::Flag:
      return spec.set(settings, 0, toBool(v, name));
    case SettingKind::Range: {
      const auto [minimum, maximum] = toRange(v, name, static_cast<int>(lo), static_cast<int>(hi));
      spec.set(settings, 0, minimum);
      return spec.set(settings, 1, maximum);
    }
    case SettingKind::Choice: {
      if (!py::isinstance<py::str>(v)) throw InvalidInput(name + " must be a string");
      const std::string text = toText(v, name);
      for (const SettingChoice& c : spec.choices)
        if (text == c.name) return spec.set(settings, 0, c.value);
      throw InvalidInput(name + " must be " + choiceList(spec) + ", got '" + text + "'");
    }
  }
}

template <class Settings>
py::object settingObject(const SettingSpec<Settings>& spec, const Settings& settings) {
  const double v = spec.get(settings, 0);
  switch (spec.kind) {
    case SettingKind::Real:
      return py::float_(v);
    case SettingKind::Whole:
      return py::int_(static_cast<long long>(v));
    case SettingKind::Flag:
      return py::bool_(v != 0);
    case SettingKind::Range:
      return py::make_tuple(static_cast<long long>(v), static_cast<long long>(spec.get(settings, 1)));
    case SettingKind::Choice:
      for (const SettingChoice& c : spec.choices)
        if (c.value == v) return py::str(c.name);
  }
  throw Error(std::string("setting ") + spec.name + " holds a value its schema does not name");
}

const char* kindName(SettingKind kind) {
  switch (kind) {
    case SettingKind::Real:
      return "real";
    case SettingKind::Whole:
      return "whole";
    case SettingKind::Flag:
      return "flag";
    case SettingKind::Choice:
      return "choice";
    case SettingKind::Range:
      return "range";
  }
  return "";
}

template <class Settings>
py::dict specDict(const SettingSpec<Settings>& spec, const Settings& defaults, const char* scope) {
  const bool bounded = spec.kind != SettingKind::Flag && spec.kind != SettingKind::Choice;
  const bool whole = spec.kind == SettingKind::Whole || spec.kind == SettingKind::Range;
  auto bound = [&](double b) -> py::object {
    if (!bounded || std::isinf(b)) return py::none();
    return whole ? py::object(py::int_(static_cast<long long>(b))) : py::object(py::float_(b));
  };
  py::object choices = py::none();
  if (spec.kind == SettingKind::Choice) {
    py::list list;
    for (const SettingChoice& c : spec.choices)
      list.append(py::dict(py::arg("name") = c.name, py::arg("label") = c.label, py::arg("help") = c.help));
    choices = py::tuple(list);
  }
  auto text = [](const char* t) -> py::object { return *t ? py::object(py::str(t)) : py::object(py::none()); };
  return py::dict(py::arg("name") = spec.name, py::arg("type") = kindName(spec.kind),
                  py::arg("default") = settingObject(spec, defaults), py::arg("min") = bound(spec.min),
                  py::arg("max") = bound(spec.max), py::arg("min_open") = bounded && spec.minOpen,
                  py::arg("max_open") = bounded && spec.maxOpen, py::arg("unit") = text(spec.unit),
                  py::arg("choices") = choices, py::arg("label") = spec.label, py::arg("help") = spec.help,
                  py::arg("section") = text(spec.section), py::arg("scope") = scope);
}

}  // namespace

std::vector<std::string> readSettings(const py::dict& keywords, JobSettings& settings, bool placement) {
  std::vector<std::string> problems;
  for (const auto& kv : keywords) {
    try {
      const std::string key = toText(kv.first, "a keyword");
      if (const auto* spec = findSpec(analysisSchema(), key))
        readSetting(*spec, kv.second, settings.analysis);
      else if (const auto* job = placement ? findSpec(jobSchema(), key) : nullptr)
        readSetting(*job, kv.second, settings);
      else
        throw InvalidInput("unknown setting '" + key + "'");
    } catch (const InvalidInput& e) {
      problems.emplace_back(e.what());
    }
  }
  for (const std::string& p : settingProblems(analysisSchema(), settings.analysis)) problems.push_back(p);
  if (placement)
    for (const std::string& p : settingProblems(jobSchema(), settings)) problems.push_back(p);
  return problems;
}

JobSettings toSettings(const py::dict& keywords, bool placement) {
  JobSettings settings;
  const std::vector<std::string> problems = readSettings(keywords, settings, placement);
  if (!problems.empty()) throw InvalidInput(problems.front());
  return settings;
}

py::dict settingsKeywords(const JobSettings& settings, bool placement) {
  py::dict d;
  for (const auto& spec : analysisSchema()) d[spec.name] = settingObject(spec, settings.analysis);
  if (placement)
    for (const auto& spec : jobSchema()) d[spec.name] = settingObject(spec, settings);
  return d;
}

py::tuple settingsSchema() {
  const JobSettings defaults;
  py::list out;
  for (const auto& spec : analysisSchema()) out.append(specDict(spec, defaults.analysis, "analysis"));
  for (const auto& spec : jobSchema()) out.append(specDict(spec, defaults, "placement"));
  return py::tuple(out);
}

// ---------------------------------------------------------------- library, tags, budgets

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
    const std::string key = toText(kv.first, "a key of " + what);
    if (!allowed.count(key)) throw InvalidInput(what + ": unknown key '" + key + "'");
  }
}

namespace {

const std::map<std::string, std::optional<double> ClassParams::Patterns::*> kPatternNames = [] {
  std::map<std::string, std::optional<double> ClassParams::Patterns::*> names;
  for (const PatternField& p : kPatterns) names.emplace(p.name, p.coefficient);
  return names;
}();

const std::map<std::string, int> kAxes = [] {
  std::map<std::string, int> axes;
  for (int i = 0; i < 6; ++i) axes.emplace(kFacingAxes[i], i);
  return axes;
}();

// "+x -x +y -y +z -z", for the error message.
const std::string kAxisList = [] {
  std::string list;
  for (const char* axis : kFacingAxes) list += (list.empty() ? "" : " ") + std::string(axis);
  return list;
}();

Tag toTag(const py::handle& v, const std::string& what) {
  const py::dict d = asDict(v, what);
  checkKeys(d, {"composition", "attraction", "neatness"}, what);
  Tag tag;
  if (d.contains("composition")) tag.composition = toComposition(d["composition"], what + " composition");
  if (d.contains("attraction")) tag.attraction = toFinite(d["attraction"], what + " attraction");
  if (d.contains("neatness")) tag.neatness = toFinite(d["neatness"], what + " neatness");
  return tag;
}

// A library entry's class parameters (its own, before inheritance).
ClassParams toClassParams(const py::dict& d, const std::string& what) {
  ClassParams params;
  if (d.contains("edge_weight")) params.edgeWeight = toFinite(d["edge_weight"], what + " edge_weight");
  if (d.contains("neatness")) params.neatness = toFinite(d["neatness"], what + " neatness");
  if (d.contains("batch_likelihood"))
    params.batchLikelihood = toFinite(d["batch_likelihood"], what + " batch_likelihood");
  if (d.contains("notional_scale")) params.notionalScale = toFinite(d["notional_scale"], what + " notional_scale");
  if (d.contains("facing_axis")) {
    const std::string axis = toText(d["facing_axis"], what + " facing_axis");
    if (!kAxes.count(axis)) throw InvalidInput(what + ": facing_axis must be one of " + kAxisList);
    params.facingAxis = kAxes.at(axis);
  }
  if (d.contains("carries") && !d["carries"].is_none()) {
    if (!py::isinstance<py::bool_>(d["carries"]) &&
        !py::isinstance(d["carries"], py::module_::import("numpy").attr("bool_")))
      throw InvalidInput(what + ": carries must be True, False or None (inferred from the mesh)");
    params.carries = py::bool_(d["carries"]).cast<bool>();
  }
  for (const auto& [key, range] :
       {std::pair{"scale_range", &params.scaleRange}, std::pair{"yaw_range", &params.yawRange}})
    if (d.contains(key) && !d[key].is_none()) {  // checked by the library, which names the class
      const std::vector<double> r = toDoubles(d[key], what + " " + key);
      if (r.size() != 2) throw InvalidInput(what + ": " + key + " must be (low, high)");
      *range = std::array<double, 2>{r[0], r[1]};
    }
  if (d.contains("patterns")) {
    const py::dict p = asDict(d["patterns"], what + " patterns");
    for (const auto& kv : p) {
      const std::string key = toText(kv.first, what + " pattern name");
      auto it = kPatternNames.find(key);
      if (it == kPatternNames.end()) throw InvalidInput(what + ": unknown pattern '" + key + "'");
      params.patterns.*(it->second) = toFinite(kv.second, what + " pattern " + key);
    }
  }
  return params;
}

}  // namespace

Composition toComposition(const py::handle& v, const std::string& what) {
  Composition out;
  for (const auto& kv : asDict(v, what)) {
    if (!py::isinstance<py::str>(kv.first)) throw InvalidInput(what + ": class paths must be strings");
    const std::string path = toText(kv.first, what + " class path");
    out.emplace_back(path, toFinite(kv.second, what + " weight of '" + path + "'"));
  }
  return out;
}

Library toLibrary(const py::handle& value) {
  if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value))
    throw InvalidInput("library must be a sequence of mappings, one per class or item");
  Library library;
  for (const py::handle& entry : py::reinterpret_borrow<py::sequence>(value)) {
    const py::dict d = asDict(entry, "each library entry");
    if (!d.contains("path") || !py::isinstance<py::str>(d["path"]))
      throw InvalidInput("each library entry needs a 'path' string");
    const std::string path = toText(d["path"], "library entry path");
    const std::string what = "library entry '" + path + "'";
    if (d.contains("name"))  // the core never read it; a node is named by its path alone
      throw InvalidInput(what + ": unknown key 'name' (a node's name is the last part of its path)");
    checkKeys(
        d,
        {"path", "item", "size", "centre_offset", "hull", "mesh_vertices", "mesh_triangles", "edge_weight", "neatness",
         "batch_likelihood", "notional_scale", "facing_axis", "carries", "patterns", "scale_range", "yaw_range"},
        what);
    // "/mugs" would otherwise be read as "mugs", and "a//b" as a missing class.
    if (!path.empty() && (path.front() == '/' || path.find("//") != std::string::npos))
      throw InvalidInput(what +
                         ": the path has an empty class name (a path is names joined by '/', such as 'mugs/tall')");
    const auto slash = path.rfind('/');
    const std::string parentPath = slash == std::string::npos ? "" : path.substr(0, slash);
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    const int parent = library.find(parentPath);
    if (parent < 0) throw InvalidInput(what + ": its parent class '" + parentPath + "' comes later or is missing");
    const ClassParams params = toClassParams(d, what);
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
        for (std::size_t t = 0; t + 2 < flat.size(); t += 3)
          mesh.triangles.push_back({flat[t], flat[t + 1], flat[t + 2]});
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
      const std::string name = toText(kv.first, "tags['objects'] key");
      tags.objectTags[name] = toTag(kv.second, "the tag of '" + name + "'");
    }
  if (d.contains("regions")) {
    if (!py::isinstance<py::sequence>(d["regions"])) throw InvalidInput("tags['regions'] must be a list of overrides");
    for (const py::handle& e : py::reinterpret_borrow<py::sequence>(d["regions"])) {
      const py::dict o = asDict(e, "each region override");
      checkKeys(o, {"object", "polygon", "enabled", "composition", "weight_scale"}, "a region override");
      if (!o.contains("object") || !o.contains("polygon"))
        throw InvalidInput("a region override needs 'object' and 'polygon'");
      RegionOverride r;
      if (!py::isinstance<py::str>(o["object"])) throw InvalidInput("a region override's object must be a name (str)");
      r.object = toText(o["object"], "a region override's object");
      r.firstPolygon = static_cast<Index>(
          toWhole(o["polygon"], "the polygon of a region override of '" + r.object + "'", 0, kNoIndex - 1));
      const std::string what = "the override of region " + r.object + ":" + std::to_string(r.firstPolygon);
      if (o.contains("enabled")) r.enabled = toBool(o["enabled"], what + " enabled");
      if (o.contains("composition")) r.composition = toComposition(o["composition"], what + " composition");
      if (o.contains("weight_scale")) r.weightScale = toFinite(o["weight_scale"], what + " weight_scale");
      tags.regionOverrides.push_back(std::move(r));
    }
  }
  return tags;
}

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
    const std::string path = toText(d["item_path"], what + " item_path");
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

std::pair<int, int> toRange(const py::handle& v, const std::string& what, int lo, int hi) {
  const std::vector<double> d = toDoubles(v, what);
  if (d.size() != 2 || d[0] != std::floor(d[0]) || d[1] != std::floor(d[1]) || d[0] < lo || d[1] > hi)
    throw InvalidInput(what + " must be (minimum, maximum) whole numbers in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]");
  return {static_cast<int>(d[0]), static_cast<int>(d[1])};
}

}  // namespace clutter::bindings
