// SafetyParameters described once: the table that validate(), the robot scaling and the fuzzy
// planner's OMPL parameters read.

#include <array>

#include "faultnav/planner/fault_tolerant_controller.hpp"
#include "faultnav/planner/safety_guard.hpp"

namespace faultnav {

namespace {

#define FAULTNAV_FIELD(path) FAULTNAV_PARAMETER_FIELD(SafetyParameters, path)

const std::array<Parameter<SafetyParameters>, 6> kSafetyTable{{
    {"safety.margin_m", "safety_margin", UnitKind::length, parameter_ranges::non_negative, "0.0:0.01:0.1",
     "clearance a coast to rest must keep", FAULTNAV_FIELD(margin_m)},
    {"safety.coast_step_s", "safety_coast_step", UnitKind::time, parameter_ranges::positive, "0.01:0.01:0.1",
     "step of the coast's prediction where it has no closed form (at most the model's stable step)",
     FAULTNAV_FIELD(coast_step_s)},
    {"safety.longest_coast_s", "safety_longest_coast", UnitKind::time, parameter_ranges::positive, "2:2:20",
     "a coast still moving after this is unsafe", FAULTNAV_FIELD(longest_coast_s)},
    {"safety.rest_speed_mps", "safety_rest_speed", UnitKind::speed, parameter_ranges::positive, "0.001:0.002:0.02",
     "below this (and its yaw rate over the footprint radius) the robot is at rest", FAULTNAV_FIELD(rest_speed_mps)},
    {"safety.coast_stretch", "safety_coast_stretch", UnitKind::factor, {1.0, 10.0}, "1.0:0.1:2.0",
     "a coast is taken to go this much farther than the model predicts (a heavier plant, less friction)",
     FAULTNAV_FIELD(coast_stretch)},
    {"safety.halvings", "safety_halvings", UnitKind::count, {0.0, 10.0}, "0:1:4",
     "a withheld command is tried at half its torques this many times before the wheels get none",
     FAULTNAV_FIELD(halvings)},
}};

#undef FAULTNAV_FIELD

}  // namespace

span<const Parameter<SafetyParameters>> safety_parameter_table() { return kSafetyTable; }

void validate(const SafetyParameters& p, std::string_view source) {
  check_parameters(safety_parameter_table(), p, source);
}

SafetyParameters scaled(SafetyParameters p, const RobotScale& s) {
  return scaled_by_table(safety_parameter_table(), p, s);
}

}  // namespace faultnav
