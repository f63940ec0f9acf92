#include <pybind11/numpy.h>

#include "allocation.h"
#include "clutter/errors.h"
#include "convert.h"

namespace clutter::bindings {

void bindAllocation(py::module_& m) {
  m.def(
      "allocate_counts",
      [](const py::object& weights, const py::object& total) {
        const py::int_ whole = toInteger(total, "total");
        // Beyond int64 the core's own check (at most 2^53) says what is wrong.
        const py::int_ limit(std::int64_t{1} << 62);
        const std::int64_t t = whole > limit    ? (std::int64_t{1} << 62)
                               : whole < -limit ? -(std::int64_t{1} << 62)
                                                : whole.cast<std::int64_t>();
        const auto shares = allocateCounts(toDoubles(weights, "weights"), t);
        py::array_t<std::int64_t> out(static_cast<py::ssize_t>(shares.size()));
        std::copy(shares.begin(), shares.end(), out.mutable_data());
        return out;
      },
      py::arg("weights"), py::arg("total"),
      "Split an item count in proportion to weights (largest remainder); sums exactly to total.");
  m.def(
      "allocate_volume",
      [](const py::object& weights, const py::object& total) {
        const auto shares = allocateVolume(toDoubles(weights, "weights"), toReal(total, "total"));
        py::array_t<double> out(static_cast<py::ssize_t>(shares.size()));
        std::copy(shares.begin(), shares.end(), out.mutable_data());
        return out;
      },
      py::arg("weights"), py::arg("total"), "Split a volume in proportion to weights; sums to total.");
}

}  // namespace clutter::bindings
