// ControllerParameters described once: the table that validate(), the robot scaling and the
// fuzzy planner's OMPL parameters read.

#include <algorithm>
#include <array>
#include <cmath>

#include "faultnav/planner/fault_tolerant_controller.hpp"

namespace faultnav {

namespace {

using parameter_ranges::closed_fraction;
using parameter_ranges::non_negative;
using parameter_ranges::positive;
using parameter_ranges::unit_fraction;

#define FAULTNAV_FIELD(path) FAULTNAV_PARAMETER_FIELD(ControllerParameters, path)

const std::array<Parameter<ControllerParameters>, 28> kTable{{
    {"influence_range_m", "influence_range", UnitKind::length, positive, "0.5:0.1:5.0",
     "d_o: the obstacle controller acts within it", FAULTNAV_FIELD(influence_range_m)},
    {"repulsion_gain", "repulsion_gain", UnitKind::factor, non_negative, "0.0:0.1:3.0",
     "alpha: the obstacle controller's weight", FAULTNAV_FIELD(repulsion_gain)},
    {"max_speed_mps", "max_speed", UnitKind::speed, positive, "0.1:0.1:2.0",
     "top speed, capped further by what the healthy wheels allow", FAULTNAV_FIELD(max_speed_mps)},
    {"max_yaw_rate_radps", "max_yaw_rate", UnitKind::rate, positive, "0.1:0.1:2.0", "yaw rate at steering +-1",
     FAULTNAV_FIELD(max_yaw_rate_radps)},
    {"goal_slow_radius_m", "goal_slow_radius", UnitKind::length, positive, "0.5:0.5:5.0",
     "the speed falls linearly inside it", FAULTNAV_FIELD(goal_slow_radius_m)},
    {"slowest_speed_fraction", "slowest_speed_fraction", UnitKind::fraction, closed_fraction, "0.05:0.05:0.5",
     "the goal and steering factors never take the speed below this", FAULTNAV_FIELD(slowest_speed_fraction)},
    {"turn_slowdown", "turn_slowdown", UnitKind::factor, non_negative, "0.0:0.1:1.0",
     "steering |s| takes this x |s| off the speed", FAULTNAV_FIELD(turn_slowdown)},
    {"segment_turn_slowdown_per_rad", "segment_turn_slowdown", UnitKind::factor, non_negative, "0.0:0.5:3.0",
     "on a route segment, this x |heading error| off the speed", FAULTNAV_FIELD(segment_turn_slowdown_per_rad)},
    {"segment_slowest_speed_fraction", "segment_slowest_speed_fraction", UnitKind::fraction, closed_fraction,
     "0.05:0.05:0.5", "on a route segment the speed stays above this", FAULTNAV_FIELD(segment_slowest_speed_fraction)},
    {"closing_cosine_threshold", "closing_cosine_threshold", UnitKind::fraction, closed_fraction, "0.0:0.05:0.5",
     "the closing-speed limit acts on obstacles with a bearing cosine above this",
     FAULTNAV_FIELD(closing_cosine_threshold)},
    {"twist_gain_per_s", "twist_gain", UnitKind::rate, positive, "1:1:10", "K of the twist loop",
     FAULTNAV_FIELD(twist_gain_per_s)},
    {"least_yaw_damping_factor", "least_yaw_damping", UnitKind::factor, non_negative, "0.0:0.25:1.0",
     "where wheel friction slows the yaw rate at less than this x K, the yaw's K is raised by the difference",
     FAULTNAV_FIELD(least_yaw_damping_factor)},
    {"speed_margin", "speed_margin", UnitKind::fraction, unit_fraction, "0.5:0.1:1.0",
     "of the fault set's top speed, used", FAULTNAV_FIELD(speed_margin)},
    {"reverse_angle_rad", "reverse_angle", UnitKind::angle, positive, "1.6:0.2:3.1",
     "drive backwards (where the fault set may) when the goal is this far off the drive axis",
     FAULTNAV_FIELD(reverse_angle_rad)},
    {"approach_gain_per_s", "approach_gain", UnitKind::rate, positive, "0.2:0.2:2.0",
     "toward an obstacle ahead the closing speed is at most this x (D_O - stop margin)",
     FAULTNAV_FIELD(approach_gain_per_s)},
    {"stop_margin_m", "stop_margin", UnitKind::length, non_negative, "0.0:0.02:0.2",
     "the clearance the closing-speed limit stops at", FAULTNAV_FIELD(stop_margin_m)},
    {"look_ahead_range_m", "look_ahead_range", UnitKind::length, non_negative, "0.2:0.2:2.0",
     "within this clearance each command is checked by a look-ahead", FAULTNAV_FIELD(look_ahead_range_m)},
    {"look_ahead_time_s", "look_ahead_time", UnitKind::time, positive, "0.1:0.1:1.0", "how far the look-ahead looks",
     FAULTNAV_FIELD(look_ahead_time_s)},
    {"frontal_angle_rad", "frontal_angle", UnitKind::angle, positive, "0.4:0.2:1.6",
     "an obstacle within +- this of the drive direction is in front", FAULTNAV_FIELD(frontal_angle_rad)},
    {"frontal_range_m", "frontal_range", UnitKind::length, non_negative, "0.5:0.25:2.0", "and within this distance",
     FAULTNAV_FIELD(frontal_range_m)},
    {"frontal_minimum", "frontal_minimum", UnitKind::factor, non_negative, "0.0:0.1:1.0",
     "the obstacle controller's least output for an obstacle in front", FAULTNAV_FIELD(frontal_minimum)},
    {"escape_steps",
     "escape_steps",
     UnitKind::periods,
     {1.0, 100000.0},
     "",
     "control periods an escape manoeuvre lasts",
     FAULTNAV_FIELD(escape_steps)},
    {"escape_speed_fraction", "escape_speed_fraction", UnitKind::fraction, positive, "0.1:0.1:1.0",
     "of the top speed and yaw rate, while escaping", FAULTNAV_FIELD(escape_speed_fraction)},
    {"align_angle_rad", "align_angle", UnitKind::angle, positive, "0.2:0.1:1.5",
     "turn before driving when the goal is this far off", FAULTNAV_FIELD(align_angle_rad)},
    {"segment_stop_deceleration_mps2", "segment_stop_deceleration", UnitKind::deceleration, positive, "0.1:0.1:1.0",
     "a route segment ends with this deceleration", FAULTNAV_FIELD(segment_stop_deceleration_mps2)},
    {"heading_gain_per_s", "heading_gain", UnitKind::rate, positive, "0.5:0.5:5.0",
     "turning to a heading: yaw rate per radian of error", FAULTNAV_FIELD(heading_gain_per_s)},
    {"offset_pivot_yaw_rate_radps", "offset_pivot_yaw_rate", UnitKind::rate, positive, "0.05:0.05:0.5",
     "the yaw rate cap about a pivot off centre (S3/S4)", FAULTNAV_FIELD(offset_pivot_yaw_rate_radps)},
    {"rule_length_unit_m", "rule_length_unit", UnitKind::length, positive, "0.25:0.25:2.0",
     "the rule bases' metre: distances go into them divided by this", FAULTNAV_FIELD(rule_length_unit_m)},
}};

#undef FAULTNAV_FIELD

}  // namespace

span<const Parameter<ControllerParameters>> controller_parameter_table() {
  return kTable;
}

void validate(const ControllerParameters& p, std::string_view source) {
  check_parameters(controller_parameter_table(), p, source);
}

double scaled_value(UnitKind kind, double reference, const RobotScale& s) {
  switch (kind) {
    case UnitKind::length: return s.distance_m(reference);
    case UnitKind::speed: return s.speed_mps(reference);
    case UnitKind::time: return s.time_s(reference);
    case UnitKind::rate: return s.rate_per_s(reference);
    case UnitKind::deceleration: return s.deceleration_mps2(reference);
    case UnitKind::periods: return std::max(1.0, static_cast<double>(std::lround(s.time_s(reference))));
    case UnitKind::angle:
    case UnitKind::fraction:
    case UnitKind::count:
    case UnitKind::factor:
    case UnitKind::compute_time:
    case UnitKind::torque:
    case UnitKind::current:
    case UnitKind::flag: break;
  }
  return reference;
}

ControllerParameters scaled(ControllerParameters p, const RobotScale& s) {
  return scaled_by_table(controller_parameter_table(), p, s);
}

}  // namespace faultnav
