// The core's rules that the add-on would otherwise copy: a composition's check and
// normalisation, and the derivation of one seed from another.
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "clutter/analysis.h"
#include "clutter/errors.h"
#include "clutter/random.h"
#include "clutter/tags.h"
#include "convert.h"

namespace clutter::bindings {

void bindRules(py::module_& m) {
  m.def(
      "normalise_composition",
      [](const py::object& compositionArg, const py::object& libraryArg, const py::object& nameArg) {
        if (!py::isinstance<py::str>(nameArg))
          throw InvalidInput("name must be a string, got " + py::repr(nameArg).cast<std::string>());
        const std::string name = toText(nameArg, "name");
        const Composition composition = toComposition(compositionArg, "composition");
        const Library library = toLibrary(libraryArg);
        std::vector<std::string> warnings;
        const ResolvedComposition resolved = resolveComposition(composition, name, library, warnings);
        py::dict out;  // resolved keeps the composition's order, one node per path given
        for (std::size_t i = 0; i < composition.size(); ++i) out[py::str(composition[i].first)] = resolved.weights[i];
        return py::make_tuple(out, warnings);
      },
      py::arg("composition"), py::arg("library"), py::arg("name") = "tag",
      "A tag's composition ({class path: weight}) checked against the library and normalised as\n"
      "place_clutter does: (composition, warnings). Raises ValueError, naming the tag `name`, for\n"
      "a negative weight, an unknown class path or a composition that can draw nothing.");
  m.def(
      "derive_seed",
      [](const py::object& seed, const py::object& key) {
        // Folded into the range the seed setting takes, so that a derived seed is one to run with.
        const auto spec = std::find_if(analysisSchema().begin(), analysisSchema().end(),
                                       [](const auto& s) { return std::string(s.name) == "seed"; });
        return deriveSeed(toSeed(seed), toSeed(key, "key")) % (static_cast<std::uint64_t>(spec->max) + 1);
      },
      py::arg("seed"), py::arg("key"),
      "An independent seed, in the range the seed setting takes (settings_schema()), from a seed\n"
      "and a key, both in [0, 2**64): the core's derivation of its own streams (splitmix64 mixing).");
}

}  // namespace clutter::bindings
