// RunOptions described once: the table that validate(), default_run_options' scaling and the
// fuzzy planner's OMPL parameters read. Its nested structs (controller, fdi, safety) have their
// own tables; the seed, the start twist, the plant model, the stop request and whether the
// trajectory is recorded are a run's inputs, not settings, and are not in it.

#include <fmt/format.h>

#include <array>

#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/robot/robot_scale.hpp"

namespace faultnav {

namespace {

#define FAULTNAV_FIELD(path) FAULTNAV_PARAMETER_FIELD(RunOptions, path)

// An explicit time limit is the limit: setting it stops it growing to fit the mission.
double get_max_sim_time(const RunOptions& o) {
  return o.max_sim_time_s;
}
void set_max_sim_time(RunOptions& o, double v) {
  o.max_sim_time_s = v;
  o.time_limit_fits_mission = false;
}

const std::array<Parameter<RunOptions>, 11> kRunTable{{
    {"control_period_s", "control_period", UnitKind::time, parameter_ranges::positive, "0.005:0.005:0.1",
     "period of the controller, the guard and the FDI (the controller's clock: not scaled)",
     FAULTNAV_FIELD(control_period_s), false},
    {"integration_step_s", "integration_step", UnitKind::time, parameter_ranges::non_negative, "",
     "RK4 sub-step of the simulated robot, at most control_period_s; 0: follow the robot",
     FAULTNAV_FIELD(integration_step_s), false},
    {"max_sim_time_s", "max_sim_time", UnitKind::time, parameter_ranges::positive, "10:10:3600",
     "simulated time the run may take; setting it turns time_limit_fits_mission off", get_max_sim_time,
     set_max_sim_time, false},
    {"time_limit_fits_mission", "time_limit_fits_mission", UnitKind::flag, parameter_ranges::switch_values, "0,1",
     "lengthen max_sim_time_s to the mission's route at the fault set's speed cap",
     FAULTNAV_FIELD(time_limit_fits_mission)},
    {"time_limit_margin", "time_limit_margin", UnitKind::factor, parameter_ranges::positive, "1:0.5:5",
     "the fitted time limit is this many times the route's drive time", FAULTNAV_FIELD(time_limit_margin)},
    {"stuck_time_s", "stuck_time", UnitKind::time, parameter_ranges::positive, "5:5:120",
     "stuck: the goal distance has not improved by stuck_progress_m within this", FAULTNAV_FIELD(stuck_time_s)},
    {"stuck_progress_m", "stuck_progress", UnitKind::length, parameter_ranges::positive, "0.1:0.1:2.0",
     "progress towards the goal that resets the stuck clock", FAULTNAV_FIELD(stuck_progress_m)},
    {"goal_tolerance_m", "", UnitKind::length, parameter_ranges::positive, "",
     "the goal is reached within this distance (the scene's; OMPL's goal threshold in a planner)",
     FAULTNAV_FIELD(goal_tolerance_m), false},
    {"via_radius_m", "via_radius", UnitKind::length, parameter_ranges::positive, "0.5:0.25:2",
     "a mission's via point counts as passed within this distance", FAULTNAV_FIELD(via_radius_m)},
    {"use_fdi", "use_fdi", UnitKind::flag, parameter_ranges::switch_values, "0,1",
     "true: the controller learns of faults from the FDI; false: at once", FAULTNAV_FIELD(use_fdi)},
    {"exact_obstacle_distance", "exact_obstacle_distance", UnitKind::flag, parameter_ranges::switch_values, "0,1",
     "true: the exact nearest-obstacle query every period; false: the clearance grid's bound where it is beyond d_o",
     FAULTNAV_FIELD(exact_obstacle_distance)},
}};

#undef FAULTNAV_FIELD

}  // namespace

span<const Parameter<RunOptions>> run_parameter_table() {
  return kRunTable;
}

void validate(const RunOptions& o, std::string_view source) {
  validate(o.controller, source);
  validate(o.fdi, source);
  validate(o.safety, source);
  check_parameters(run_parameter_table(), o, source);
  require_finite(o.start_twist, source, "start_twist");
  if (o.integration_step_s > o.control_period_s) {
    throw Error(fmt::format("{}: integration_step_s ({}) must not exceed control_period_s ({})", source,
                            o.integration_step_s, o.control_period_s));
  }
  if (o.max_sim_time_s / o.control_period_s > 1e8)
    throw Error(fmt::format("{}: max_sim_time_s / control_period_s is over 1e8 steps", source));
}

RunOptions default_run_options(const RobotParameters& robot) {
  const RobotScale scale = robot_scale(robot);
  RunOptions o = scaled_by_table(run_parameter_table(), RunOptions{}, scale);
  o.controller = scaled(o.controller, scale);
  o.fdi = fdi_parameters_for(robot);
  o.safety = scaled(o.safety, scale);
  return o;
}

}  // namespace faultnav
