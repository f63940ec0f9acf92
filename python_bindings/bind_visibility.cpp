// The directions the visibility rays come from: a spiral over the hemisphere.
#include <pybind11/numpy.h>

#include "convert.h"
#include "visibility.h"

namespace clutter::bindings {

void bindVisibility(py::module_& m) {
  m.def(
      "hemisphere_spiral",
      [](const py::object& count) {
        return pointsArray(hemisphereSpiral(static_cast<int>(toWhole(count, "count", 0, 1000000))));
      },
      py::arg("count"), "(count, 3) unit points on the upper (+Z) hemisphere along a generalised spiral.");
}

}  // namespace clutter::bindings
