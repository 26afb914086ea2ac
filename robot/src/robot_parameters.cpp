#include "faultnav/robot/robot_parameters.hpp"

#include "faultnav/robot/mecanum_dynamics.hpp"
#include "faultnav/core/data_dir.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/core/text_input.hpp"

namespace faultnav {
namespace {

void require_range(double value, double lo, double hi, std::string_view source, std::string_view field,
                   std::string_view unit) {
  if (!(value >= lo && value <= hi)) {
    throw Error(fmt::format("{}: field '{}' = {} is outside the plausible range [{}, {}] {}", source, field, value, lo,
                            hi, unit));
  }
}

using DoubleField = double RobotParameters::*;
const std::map<std::string, DoubleField, std::less<>>& double_fields() {
  static const std::map<std::string, DoubleField, std::less<>> fields{
      {"wheel_radius_m", &RobotParameters::wheel_radius_m},
      {"half_track_m", &RobotParameters::half_track_m},
      {"half_wheelbase_m", &RobotParameters::half_wheelbase_m},
      {"mass_kg", &RobotParameters::mass_kg},
      {"yaw_inertia_kgm2", &RobotParameters::yaw_inertia_kgm2},
      {"wheel_inertia_kgm2", &RobotParameters::wheel_inertia_kgm2},
      {"wheel_friction_Nms", &RobotParameters::wheel_friction_Nms},
      {"max_wheel_torque_Nm", &RobotParameters::max_wheel_torque_Nm},
      {"max_wheel_speed_radps", &RobotParameters::max_wheel_speed_radps},
      {"footprint_length_m", &RobotParameters::footprint_length_m},
      {"footprint_width_m", &RobotParameters::footprint_width_m},
      {"footprint_height_m", &RobotParameters::footprint_height_m},
      {"torque_constant_NmA", &RobotParameters::torque_constant_NmA},
  };
  return fields;
}

}  // namespace

void validate(const RobotParameters& p, std::string_view source) {
  require_positive(p.wheel_radius_m, source, "wheel_radius_m");
  require_positive(p.half_track_m, source, "half_track_m");
  require_positive(p.half_wheelbase_m, source, "half_wheelbase_m");
  require_positive(p.mass_kg, source, "mass_kg");
  require_positive(p.yaw_inertia_kgm2, source, "yaw_inertia_kgm2");
  require_positive(p.wheel_inertia_kgm2, source, "wheel_inertia_kgm2");
  require_positive(p.wheel_friction_Nms, source, "wheel_friction_Nms");
  require_positive(p.max_wheel_torque_Nm, source, "max_wheel_torque_Nm");
  require_positive(p.footprint_length_m, source, "footprint_length_m");
  require_positive(p.footprint_width_m, source, "footprint_width_m");
  require_positive(p.footprint_height_m, source, "footprint_height_m");
  require_positive(p.torque_constant_NmA, source, "torque_constant_NmA");
  if (!std::isfinite(p.max_wheel_speed_radps) || p.max_wheel_speed_radps < 0.0) {
    throw Error(fmt::format("{}: field 'max_wheel_speed_radps' must be finite and >= 0 (0 = no limit), got {}", source,
                            p.max_wheel_speed_radps));
  }
  // Ranges a wheeled ground robot can have; they catch unit slips (mm for m, g for kg).
  require_range(p.wheel_radius_m, 0.005, 2.0, source, "wheel_radius_m", "m");
  require_range(p.half_track_m, 0.01, 10.0, source, "half_track_m", "m");
  require_range(p.half_wheelbase_m, 0.01, 10.0, source, "half_wheelbase_m", "m");
  require_range(p.mass_kg, 0.05, 1e5, source, "mass_kg", "kg");
  require_range(p.footprint_length_m, 0.01, 50.0, source, "footprint_length_m", "m");
  require_range(p.footprint_width_m, 0.01, 50.0, source, "footprint_width_m", "m");
  require_range(p.max_wheel_torque_Nm, 1e-4, 1e5, source, "max_wheel_torque_Nm", "N·m");
  require_range(p.footprint_height_m, 0.01, 50.0, source, "footprint_height_m", "m");
  require_range(p.yaw_inertia_kgm2, 1e-6, 1e7, source, "yaw_inertia_kgm2", "kg·m²");
  require_range(p.wheel_inertia_kgm2, 1e-8, 1e3, source, "wheel_inertia_kgm2", "kg·m²");
  require_range(p.wheel_friction_Nms, 1e-4, 1e5, source, "wheel_friction_Nms", "N·m·s");
  require_range(p.torque_constant_NmA, 1e-4, 1e4, source, "torque_constant_NmA", "N·m/A");
  // Viscous friction alone bounds the speed at τ_max r / μ_k; beyond 50 m/s the parameters
  // describe no ground robot (and the integrator would need microsecond steps).
  const double top_speed_mps = p.max_wheel_torque_Nm * p.wheel_radius_m / p.wheel_friction_Nms;
  if (top_speed_mps > 50.0) {
    throw Error(
        fmt::format("{}: fields 'max_wheel_torque_Nm', 'wheel_radius_m', 'wheel_friction_Nms' give a top speed "
                    "τ_max r / μ_k = {:g} m/s, beyond the plausible 50 m/s",
                    source, top_speed_mps));
  }
  // The wheels must fit under the footprint.
  if (p.half_wheelbase_m > 0.5 * p.footprint_length_m + p.wheel_radius_m ||
      p.half_track_m > 0.5 * p.footprint_width_m + p.wheel_radius_m) {
    throw Error(fmt::format("{}: wheels (a = {} m, b = {} m) lie outside the footprint {} × {} m", source,
                            p.half_track_m, p.half_wheelbase_m, p.footprint_length_m, p.footprint_width_m));
  }
}

RobotParameters parse_robot_parameters(std::string_view yaml_text, std::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: malformed YAML: {}", source, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw Error(fmt::format("{}: expected a mapping of robot parameters", source));
  RobotParameters params;
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) {
      throw Error(fmt::format("{}:{}: a key is not a plain field name", source, entry.first.Mark().line + 1));
    }
    const auto key = entry.first.Scalar();
    const YAML::Node& value = entry.second;
    if (key == "name") {
      if (!value.IsScalar()) throw Error(fmt::format("{}: field 'name' must be a string", source));
      params.name = value.Scalar();
      continue;
    }
    const auto it = double_fields().find(key);
    if (it == double_fields().end()) {
      throw Error(fmt::format("{}:{}: unknown field '{}'", source, entry.first.Mark().line + 1, key));
    }
    try {
      if (!value.IsScalar()) throw YAML::Exception(value.Mark(), "not a scalar");
      params.*(it->second) = value.as<double>();
    } catch (const YAML::Exception&) {
      throw Error(fmt::format("{}:{}: field '{}' must be a number", source, value.Mark().line + 1, key));
    }
  }
  validate(params, source);
  // Every physical field must be given: a silent default would mix two robots.
  for (const auto& [field, member] : double_fields()) {
    if (field != "max_wheel_speed_radps" && !root[field]) {
      throw Error(
          fmt::format("{}: field '{}' is missing (only name and max_wheel_speed_radps are optional)", source, field));
    }
  }
  try {
    (void)MecanumModel(params);  // refuses a robot too stiff to simulate, naming its parameters
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", source, e.what()));
  }
  return params;
}

RobotParameters load_robot_parameters(const std::filesystem::path& path) {
  return parse_robot_parameters(read_text_file(path, "robot parameter file"), path.string());
}

RobotParameters load_robot_parameters() {
  return load_robot_parameters(find_data_file("robot/kuka_omnirob.yaml"));
}

}  // namespace faultnav
