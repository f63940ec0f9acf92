// clutter_native: the thin pybind11 layer over the Clutter core.
#include <pybind11/pybind11.h>

#include "clutter/context.h"
#include "clutter/errors.h"
#include "convert.h"

namespace py = pybind11;

PYBIND11_MODULE(clutter_native, m) {
  m.doc() = "Native core of the Clutter add-on: regions, visibility, weights, allocation and placement.";
  m.attr("__version__") = CLUTTER_VERSION;  // the project's, from the add-on's manifest (CMakeLists.txt)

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
  clutter::bindings::bindVisibility(m);
  clutter::bindings::bindAllocation(m);
  clutter::bindings::bindPlacement(m);
  clutter::bindings::bindDefaults(m);
  clutter::bindings::bindRules(m);
}
