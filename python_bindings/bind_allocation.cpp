#include <pybind11/numpy.h>

#include "clutter/allocation.h"
#include "clutter/errors.h"
#include "clutter/visibility.h"
#include "convert.h"

namespace clutter::bindings {

void bindAllocation(py::module_& m) {
  m.def(
      "allocate_counts",
      [](const py::object& weights, std::int64_t total) {
        const auto shares = allocateCounts(toDoubles(weights, "weights"), total);
        py::array_t<std::int64_t> out(static_cast<py::ssize_t>(shares.size()));
        std::copy(shares.begin(), shares.end(), out.mutable_data());
        return out;
      },
      py::arg("weights"), py::arg("total"),
      "Split an item count in proportion to weights (largest remainder); sums exactly to total.");
  m.def(
      "allocate_volume",
      [](const py::object& weights, double total) {
        const auto shares = allocateVolume(toDoubles(weights, "weights"), total);
        py::array_t<double> out(static_cast<py::ssize_t>(shares.size()));
        std::copy(shares.begin(), shares.end(), out.mutable_data());
        return out;
      },
      py::arg("weights"), py::arg("total"), "Split a volume in proportion to weights; sums to total.");
  m.def(
      "hemisphere_spiral",
      [](int count) {
        if (count < 0 || count > 1000000) throw InvalidInput("count must lie in [0, 1000000]");
        return pointsArray(hemisphereSpiral(count));
      },
      py::arg("count"), "(count, 3) unit points on the upper (+Z) hemisphere along a generalised spiral.");
}

}  // namespace clutter::bindings
