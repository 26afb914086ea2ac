#include "faultnav/planner/closed_loop.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/planner/mission_runner.hpp"

namespace faultnav {

std::string_view to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::reached: return "reached";
    case Outcome::collision: return "collision";
    case Outcome::out_of_bounds: return "out_of_bounds";
    case Outcome::stuck: return "stuck";
    case Outcome::timeout: return "timeout";
    case Outcome::uncontrollable: return "uncontrollable";
    case Outcome::cancelled: return "cancelled";
    case Outcome::no_route: return "no_route";
  }
  return "?";
}

RunOptions run_options_for(const Scenario& scenario, RunOptions options) {
  options.goal_tolerance_m = scenario.goal_tolerance_m;
  if (scenario.time_limit_s > 0.0) {
    options.max_sim_time_s = scenario.time_limit_s;
    options.time_limit_fits_mission = false;  // the scene says how long
  }
  return options;
}

double time_limit_s(const MecanumModel& model, const RunOptions& options, FaultSet faults, double route_length_m) {
  if (!options.time_limit_fits_mission) return options.max_sim_time_s;
  const double speed_mps = drive_speed_cap_mps(model, options.controller, faults);
  if (!(speed_mps > 0.0)) return options.max_sim_time_s;
  return std::max(options.max_sim_time_s, options.time_limit_margin * route_length_m / speed_mps);
}

// A non-finite start, goal, via point or fault time is refused before the loop starts: the
// controller would otherwise steer by NaN.
void validate_mission(const Mission& mission, const std::vector<FaultEvent>& schedule) {
  const auto finite = [](double v) { return std::isfinite(v); };
  const std::string source = fmt::format("mission '{}'", mission.name);
  require_finite(mission.start, source, mission.field("start"));
  if (!finite(mission.goal.x()) || !finite(mission.goal.y())) {
    throw Error(fmt::format("{}: field '{}' must be finite, got ({}, {})", source, mission.field("goal"),
                            mission.goal.x(), mission.goal.y()));
  }
  for (std::size_t i = 0; i < mission.via_m.size(); ++i) {
    if (!finite(mission.via_m[i].x()) || !finite(mission.via_m[i].y())) {
      throw Error(fmt::format("mission '{}': via point {} must be finite", mission.name, i));
    }
  }
  for (const auto& e : schedule) {
    if (!finite(e.time_s) || e.time_s < 0.0) {
      throw Error(fmt::format("fault schedule: time_s must be finite and >= 0, got {}", e.time_s));
    }
  }
}

RunResult run_closed_loop(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
                          const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
                          const RunOptions& options) {
  validate(options, "run options");
  validate_mission(mission, schedule);
  if (auto refused = refuse_uncontrollable(model, initial, schedule)) return *std::move(refused);
  MissionRunner runner(model, world, rules, mission, initial, schedule, options);
  LegGuidance guidance;
  guidance.via_m = mission.via_m;
  runner.drive_leg(guidance);
  return std::move(runner).finish();
}

std::optional<RunResult> refuse_uncontrollable(const MecanumModel& model, FaultSet initial,
                                               const std::vector<FaultEvent>& schedule) {
  RunResult result;
  result.faults = faults_at(initial, schedule, std::numeric_limits<double>::infinity());
  result.paper_state = classify(result.faults);
  if (analyze(model, result.faults).controllable) return std::nullopt;
  result.outcome = Outcome::uncontrollable;
  result.message = fmt::format(
      "fault set {} ({}, {}) leaves {} healthy wheel(s): the robot is not controllable, so the run is refused",
      result.faults.to_string(), to_string(result.paper_state), describe(result.paper_state),
      4 - result.faults.count());
  return result;
}

void validate_plant(const RobotParameters& believed, const RobotParameters& simulated, std::string_view source) {
  // The world's collision shape is the believed footprint; another one would be judged wrongly.
  if (simulated.footprint_length_m != believed.footprint_length_m ||
      simulated.footprint_width_m != believed.footprint_width_m) {
    throw Error(
        fmt::format("{}: the simulated robot's footprint {} x {} m differs from the controller's {} x {} m "
                    "(model error covers mass, inertia, friction, torque and wheels, not the footprint)",
                    source, simulated.footprint_length_m, simulated.footprint_width_m, believed.footprint_length_m,
                    believed.footprint_width_m));
  }
}

}  // namespace faultnav
