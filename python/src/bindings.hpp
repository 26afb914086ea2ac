#pragma once
// Shared by the pybind11 sources of faultnav._faultnav.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"

namespace faultnav::python {

namespace py = pybind11;

//! A loaded map: the scenario, its robot and the collision world built for that robot. The world
//! is shared so that a Python World outlives the Scene it came from.
struct Scene {
  Scenario scenario;
  RobotParameters robot;
  std::shared_ptr<CollisionWorld> world;  // held mutable only because pybind11 holders must be; never changed
};

//! nlohmann::json to the equal Python value (dict, list, str, int, float, bool, None).
[[nodiscard]] py::object to_python(const nlohmann::json& value);

void bind_robot(py::module_& m);
void bind_scene(py::module_& m);
void bind_runs(py::module_& m);
void bind_fuzzy(py::module_& m);
void bind_parameters(py::module_& m);

}  // namespace faultnav::python
