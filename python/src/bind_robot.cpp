// Robots and fault sets.

#include <fmt/format.h>

#include "bindings.hpp"
#include "fault_report.hpp"
#include "faultnav/core/data_dir.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"

namespace faultnav::python {
namespace {

void bind_robot_parameters(py::module_& m) {
  py::class_<RobotParameters>(m, "RobotParameters",
                              "Geometry, inertia and actuators of a four-Mecanum-wheel robot (SI units)")
      .def(py::init<>())
      .def_readwrite("name", &RobotParameters::name)
      .def_readwrite("wheel_radius_m", &RobotParameters::wheel_radius_m)
      .def_readwrite("half_track_m", &RobotParameters::half_track_m)
      .def_readwrite("half_wheelbase_m", &RobotParameters::half_wheelbase_m)
      .def_readwrite("mass_kg", &RobotParameters::mass_kg)
      .def_readwrite("yaw_inertia_kgm2", &RobotParameters::yaw_inertia_kgm2)
      .def_readwrite("wheel_inertia_kgm2", &RobotParameters::wheel_inertia_kgm2)
      .def_readwrite("wheel_friction_Nms", &RobotParameters::wheel_friction_Nms)
      .def_readwrite("max_wheel_torque_Nm", &RobotParameters::max_wheel_torque_Nm)
      .def_readwrite("max_wheel_speed_radps", &RobotParameters::max_wheel_speed_radps)
      .def_readwrite("footprint_length_m", &RobotParameters::footprint_length_m)
      .def_readwrite("footprint_width_m", &RobotParameters::footprint_width_m)
      .def_readwrite("footprint_height_m", &RobotParameters::footprint_height_m)
      .def_readwrite("torque_constant_NmA", &RobotParameters::torque_constant_NmA)
      .def(
          "validate", [](const RobotParameters& p) { validate(p, "RobotParameters"); },
          "Raises faultnav.Error naming the field when a value is NaN, non-positive or implausible")
      .def("__repr__", [](const RobotParameters& p) {
        return fmt::format("RobotParameters(name='{}', footprint {} x {} m, mass {} kg, max torque {} N·m)", p.name,
                           p.footprint_length_m, p.footprint_width_m, p.mass_kg, p.max_wheel_torque_Nm);
      });
  m.def(
      "load_robot",
      [](const std::string& path) { return path.empty() ? load_robot_parameters() : load_robot_parameters(path); },
      py::arg("path") = "", "A robot parameter YAML; empty: the shipped default (robot/kuka_omnirob.yaml)");
}

void bind_fault_set(py::module_& m) {
  py::class_<FaultSet>(m, "_FaultSetCore")
      .def(py::init([](const std::string& text) { return FaultSet::parse(text); }), py::arg("text"))
      .def_property_readonly("mask", &FaultSet::mask)
      .def_property_readonly("failed", &FaultSet::wheels)
      .def_property_readonly("state", [](FaultSet f) { return std::string(to_string(classify(f))); })
      .def_property_readonly("state_description", [](FaultSet f) { return std::string(describe(classify(f))); })
      .def("analysis",
           [](FaultSet f, const RobotParameters& robot) {
             return to_python(cli::analysis_json(analyze(MecanumModel(robot), f)));
           })
      .def("__str__", &FaultSet::to_string)
      .def("__eq__", [](FaultSet a, FaultSet b) { return a == b; })
      .def("__hash__", [](FaultSet f) { return f.mask(); });
  m.def(
      "fault_table",
      [](const RobotParameters& robot) {
        const MecanumModel model(robot);
        py::list rows;
        for (const FaultSet set : all_fault_sets()) rows.append(to_python(cli::analysis_json(analyze(model, set))));
        return rows;
      },
      py::arg("robot"));
}

}  // namespace

void bind_robot(py::module_& m) {
  bind_robot_parameters(m);
  bind_fault_set(m);
  m.def(
      "data_dir", [] { return data_dir().string(); }, "Where the shipped robots, rules and maps are found");
  m.def(
      "find_data_file", [](const std::string& relative) { return find_data_file(relative).string(); },
      py::arg("relative"));
}

}  // namespace faultnav::python
