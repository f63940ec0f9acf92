#pragma once
// numpy <-> core conversions with checks that raise ValueError naming the field at fault; all are
// defined in convert.cpp, except wrapAnalysis, which needs the bound classes of bind_analysis.cpp.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "clutter/analysis.h"
#include "clutter/context.h"
#include "clutter/geometry.h"
#include "clutter/library.h"
#include "clutter/mesh.h"
#include "clutter/tags.h"
#include "job.h"
#include "physics.h"

namespace clutter::bindings {

namespace py = pybind11;

// Any array-like of a floating dtype, shaped (n, 3), to points.
std::vector<Vec3> toPoints(const py::handle& value, const std::string& what);
// Any array-like of an integer dtype, of `ndim` dimensions (and `columns` columns when 2-D), to
// indices in [0, 2^32 - 1).
std::vector<Index> toIndices(const py::handle& value, const std::string& what, int ndim, int columns = 0);
// A Python str as UTF-8; one holding a lone surrogate, which UTF-8 cannot encode, raises ValueError.
std::string toText(const py::handle& value, const std::string& what);
// A real scalar, Python's or numpy's (0-d); not a bool, a string or an array.
double toReal(const py::handle& value, const std::string& what);
// Any array-like of a real dtype, 1-D.
std::vector<double> toDoubles(const py::handle& value, const std::string& what);
// A whole number of any size: a Python or numpy integer, or a float with no fraction; not a bool.
py::int_ toInteger(const py::handle& value, const std::string& what);
// A whole number in [lo, hi]: a Python or numpy integer, or a float with no fraction; not a
// bool. Anything else raises ValueError naming `what`, never pybind11's TypeError.
std::uint64_t toWhole(const py::handle& value, const std::string& what, std::uint64_t lo, std::uint64_t hi);
// A seed: a whole number in [0, 2**64).
std::uint64_t toSeed(const py::handle& value, const std::string& what = "seed");
// A bool, Python's or numpy's; not a string such as 'false', nor a number.
bool toBool(const py::handle& value, const std::string& what);
// None or a clutter_native.Context.
Context* toContext(const py::handle& value);
// A finite real scalar; one too large for a double (10**400) is not finite.
double toFinite(const py::handle& value, const std::string& what);
// Three finite reals.
Vec3 toVec3(const py::handle& value, const std::string& what);
// A dict (not any mapping), and a check that it holds only the keys `allowed`.
py::dict asDict(const py::handle& value, const std::string& what);
void checkKeys(const py::dict& d, const std::set<std::string>& allowed, const std::string& what);
// A (minimum, maximum) of two whole numbers, the minimum >= lo and the maximum <= hi.
std::pair<int, int> toRange(const py::handle& value, const std::string& what, int lo, int hi);

// A tag's composition: a mapping of class path to finite weight.
Composition toComposition(const py::handle& value, const std::string& what);
// place_clutter's and analyse_scene's tags (None: no tags).
TagSet toTags(const py::handle& value);
// place_clutter's library: a sequence of node mappings, parents first.
Library toLibrary(const py::handle& value);
// place_clutter's fixed items: [{"item_path", "matrix"}], as placed clutter (see fixedClutter).
std::vector<std::pair<Body, SettleResult>> toFixed(const py::handle& value, const Library& library);

// The scene's objects (a sequence of mappings with unique names).
std::vector<SceneObject> toObjects(const py::object& objects);
// The settings keywords, read by the schemas: analyse_scene's (analysisSchema) and, with
// `placement`, place_clutter's (jobSchema too). readSettings reads each into `settings` and returns
// every problem (unknown keywords, wrong types, values out of bounds); toSettings raises the first.
std::vector<std::string> readSettings(const py::dict& keywords, JobSettings& settings, bool placement);
JobSettings toSettings(const py::dict& keywords, bool placement);
// Their inverse: every keyword of `settings` (the defaults of clutter_native.defaults()).
py::dict settingsKeywords(const JobSettings& settings, bool placement);
// clutter_native.settings_schema(): one dict per setting, in the schemas' order.
py::tuple settingsSchema();
// The Python SceneAnalysis of an analysis of `objects`; in bind_analysis.cpp.
py::object wrapAnalysis(SceneAnalysis analysis, const std::vector<SceneObject>& objects, std::uint64_t seed);

py::array_t<double> pointsArray(const std::vector<Vec3>& points);
py::array_t<double> vectorArray(const Vec3& v);

void bindAnalysis(py::module_& m);
void bindVisibility(py::module_& m);
void bindAllocation(py::module_& m);
void bindPlacement(py::module_& m);
void bindDefaults(py::module_& m);
void bindRules(py::module_& m);

}  // namespace clutter::bindings
