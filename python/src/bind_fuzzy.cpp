// Sugeno rule files (.fis): load and evaluate, as `faultnav fis eval`.

#include <fmt/format.h>

#include "bindings.hpp"
#include "faultnav/fuzzy/fis_io.hpp"
#include "faultnav/core/error.hpp"

namespace faultnav::python {
namespace {

using InputArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// (N, k) → (N, m); a 1-D row of k inputs → m outputs.
py::array_t<double> evaluate(const SugenoEngine& engine, const InputArray& inputs) {
  const auto k = static_cast<py::ssize_t>(engine.system().inputs.size());
  const auto m = static_cast<py::ssize_t>(engine.system().outputs.size());
  const bool one_row = inputs.ndim() == 1;
  if (!(one_row || inputs.ndim() == 2) || inputs.shape(inputs.ndim() - 1) != k) {
    throw Error(
        fmt::format("evaluate: inputs must be an (N, {}) array (or one row of {}) for {}", k, k, engine.system().name));
  }
  const py::ssize_t n = one_row ? 1 : inputs.shape(0);
  py::array_t<double> outputs = one_row ? py::array_t<double>(m) : py::array_t<double>({n, m});
  const double* in = inputs.data();
  double* out = outputs.mutable_data();
  {
    const py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      engine.evaluate(span<const double>(in + i * k, static_cast<std::size_t>(k)),
                      span<double>(out + i * m, static_cast<std::size_t>(m)));
    }
  }
  return outputs;
}

std::vector<std::string> input_names(const SugenoEngine& e) {
  std::vector<std::string> names;
  for (const auto& v : e.system().inputs) names.push_back(v.name);
  return names;
}

std::vector<std::string> output_names(const SugenoEngine& e) {
  std::vector<std::string> names;
  for (const auto& v : e.system().outputs) names.push_back(v.name);
  return names;
}

}  // namespace

void bind_fuzzy(py::module_& m) {
  py::class_<SugenoEngine>(m, "FisEngine", "A Sugeno fuzzy inference system read from a MATLAB .fis file")
      .def("evaluate", &evaluate, py::arg("inputs"),
           "Outputs for an (N, k) array of inputs: an (N, m) array, like evalfis; one row of k gives m outputs")
      .def_property_readonly("name", [](const SugenoEngine& e) { return e.system().name; })
      .def_property_readonly("inputs", &input_names)
      .def_property_readonly("outputs", &output_names)
      .def_property_readonly("rule_count", [](const SugenoEngine& e) { return e.system().rules.size(); })
      .def(
          "to_fis", [](const SugenoEngine& e) { return format_fis(e.system()); },
          "The system as faultnav reads (and would write) it, in .fis format")
      .def("__repr__", [](const SugenoEngine& e) {
        return fmt::format("FisEngine('{}', inputs={}, outputs={}, rules={})", e.system().name,
                           e.system().inputs.size(), e.system().outputs.size(), e.system().rules.size());
      });
  m.def(
      "load_fis", [](const std::string& path) { return SugenoEngine(load_fis(path)); }, py::arg("path"));
}

}  // namespace faultnav::python
