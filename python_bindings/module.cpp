// clutter_native: the thin pybind11 layer over the Clutter core.
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "clutter/context.h"
#include "clutter/errors.h"
#include "convert.h"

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
      if (a.data()[i] >= kNoIndex) throw InvalidInput(what + " holds index " + std::to_string(a.data()[i]) + ", out of range");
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

double toReal(const py::handle& value, const std::string& what) {
  PyObject* v = value.ptr();
  const bool scalar = PyFloat_Check(v) || PyLong_Check(v) ||
                      (PyObject_HasAttrString(v, "__float__") &&
                       (!PyObject_HasAttrString(v, "ndim") || py::getattr(value, "ndim").cast<int>() == 0));
  if (PyBool_Check(v) || PyUnicode_Check(v) || !scalar) throw InvalidInput(what + " must be a number");
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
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
  if (PyBool_Check(v) || PyObject_TypeCheck(v, reinterpret_cast<PyTypeObject*>(
                                                   py::module_::import("numpy").attr("bool_").ptr())))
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
  const std::string range = "[" + std::to_string(lo) + ", " +
                            (hi == UINT64_MAX ? std::string("2**64)") : std::to_string(hi) + "]");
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

}  // namespace clutter::bindings

PYBIND11_MODULE(clutter_native, m) {
  m.doc() = "Native core of the Clutter add-on: regions, visibility, weights and allocation.";
  m.attr("__version__") = "0.1.0";

  static py::exception<clutter::Cancelled> cancelled(m, "Cancelled");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const clutter::Cancelled& e) {
      cancelled(e.what());
    } catch (const clutter::InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const clutter::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  py::class_<clutter::Context>(m, "Context", "Progress and cancel flag shared with a running call (any thread).")
      .def(py::init<>())
      .def("cancel", &clutter::Context::cancel, "Ask the running call to stop; it raises Cancelled.")
      .def_property_readonly("cancelled", &clutter::Context::cancelled)
      .def_property_readonly("progress", &clutter::Context::progress, "Fraction done in [0, 1].");

  clutter::bindings::bindAnalysis(m);
  clutter::bindings::bindAllocation(m);
  clutter::bindings::bindPlacement(m);
}
