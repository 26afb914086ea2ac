// faultnav._faultnav: the compiled half of the Python package (the public API is faultnav/*.py).

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "bindings.hpp"
#include "faultnav/core/error.hpp"

namespace faultnav::python {

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, item] : value.items()) d[py::str(key)] = to_python(item);
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& item : value) l.append(to_python(item));
      return l;
    }
    case nlohmann::json::value_t::string: return py::str(value.get<std::string>());
    case nlohmann::json::value_t::boolean: return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(value.get<double>());
    default: return py::none();
  }
}

}  // namespace faultnav::python

PYBIND11_MODULE(_faultnav, m) {
  namespace fp = faultnav::python;
  m.doc() = "faultnav's compiled core; use the faultnav package, not this module";
  // The CLI's settings, so that a run from Python is the run `faultnav run` makes: OMPL quiet
  // below warnings, and its random seed fixed for the process (the hybrid planner's routes).
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(20261214);

  // faultnav.Error: every bad input, with the message the command-line tool prints. A ValueError
  // so that generic handlers of bad values catch it too.
  static fp::py::exception<faultnav::Error> error(m, "Error", PyExc_ValueError);
  fp::py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const faultnav::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    } catch (const nlohmann::json::exception& e) {
      PyErr_SetString(error.ptr(), (std::string("unexpected failure while reading input: ") + e.what()).c_str());
    }
  });
  fp::bind_robot(m);
  fp::bind_scene(m);
  fp::bind_runs(m);
  fp::bind_fuzzy(m);
  fp::bind_parameters(m);
}
