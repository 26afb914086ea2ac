#pragma once
//! The closed loop: sense (FCL) → two fuzzy inferences → allocation → integrate, at a fixed
//! control period, until an outcome. It never throws once started and never reports success
//! for a run that touched an obstacle or left the bounds.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "faultnav/planner/fault_tolerant_controller.hpp"
#include "faultnav/planner/safety_guard.hpp"
#include "faultnav/robot/fault_detection.hpp"
#include "faultnav/scene/scenario.hpp"

namespace faultnav {

//! How a run ended. `no_route`: the hybrid planner found no route from where the robot stood
//! (its message says where the way is narrowest and what the robot needs there); `stuck`: the
//! robot stopped making progress.
enum class Outcome { reached, collision, out_of_bounds, stuck, timeout, uncontrollable, cancelled, no_route };
[[nodiscard]] std::string_view to_string(Outcome outcome);

//! The simulated time a run may take when neither the scene nor the caller says [s].
inline constexpr double kDefaultMaxSimTime_s = 600.0;

struct RunOptions {
  ControllerParameters controller;
  FdiParameters fdi;
  //! The safety layer under the controller and the tracker (safety_guard.hpp); on by default.
  SafetyParameters safety;
  bool use_fdi = true;     //!< false: the controller knows the faults at once
  std::uint64_t seed = 1;  //!< sensor noise
  double control_period_s = 0.02;
  //! RK4 sub-step of the simulated robot [s]. 0 (the default): follow the robot, splitting each
  //! control period into equal sub-steps no longer than 10 ms and its stable step
  //! (faultnav::integration_step_s). Given: ≤ control_period_s and ≤ the simulated robot's
  //! stable step (refused otherwise); the period is split evenly.
  double integration_step_s = 0.0;
  //! Simulated time the run may take (the robot's clock, not the wall clock that OMPL's
  //! solve(seconds) limits).
  double max_sim_time_s = kDefaultMaxSimTime_s;
  //! Lengthen max_sim_time_s to fit the mission (never shorten it): the distance along its route
  //! (via points or a tracked route, else the straight line) at the fault set's speed cap
  //! (drive_speed_cap_mps), × time_limit_margin. Off where the limit is given explicitly: the
  //! CLI's --max-time and a scene's time_limit_s turn it off.
  bool time_limit_fits_mission = true;
  double time_limit_margin = 3.0;
  double stuck_time_s = 30.0;     //!< stuck: the goal distance has not improved by
  double stuck_progress_m = 0.5;  //!< stuck_progress_m within stuck_time_s
  double goal_tolerance_m = 0.5;
  Twist2 start_twist;         //!< the robot's body twist at the start (at rest by default)
  double via_radius_m = 1.0;  //!< a via point counts as passed within this distance
  bool record_trajectory = true;
  //! false: where the world's clearance grid bounds the footprint's clearance above d_o, that
  //! bound stands in for the exact nearest-obstacle query (the controller reads no more than
  //! "beyond d_o" there, so the drive is the same, in about a third less time); the trajectory
  //! then holds the bound and a NaN bearing at those periods. true: the exact query every period.
  bool exact_obstacle_distance = false;
  //! The robot simulated, when it differs from the one the controller believes in (the model
  //! passed to run_closed_loop): a heavier load, other friction, weaker motors. Null: the same.
  //! Its footprint must be the believed one, which the collision world was built for.
  std::shared_ptr<const MecanumModel> plant_model;
  //! Polled every control period; true ends the run as `cancelled` (an OMPL termination
  //! condition, a GUI's stop button). Empty: never.
  std::function<bool()> stop_requested;
};

//! RunOptions' own numbers and switches described once (its nested structs have their own
//! tables): what validate(), default_run_options and the fuzzy planner's OMPL parameters read.
[[nodiscard]] span<const Parameter<RunOptions>> run_parameter_table();

//! Throws faultnav::Error naming the field: the tables' ranges, then the relations between fields.
void validate(const RunOptions& options, std::string_view source);
//! RunOptions::plant_model must keep the believed robot's footprint (the collision world's);
//! throws faultnav::Error otherwise.
void validate_plant(const RobotParameters& believed, const RobotParameters& simulated, std::string_view source);

//! The scene's settings of a run on top of `options`: its goal tolerance, and its time limit
//! when it sets one (else `options.max_sim_time_s` stands). The fault set and the fault schedule
//! are run_closed_loop's own arguments (scenario.initial_faults, scenario.fault_schedule).
[[nodiscard]] RunOptions run_options_for(const Scenario& scenario, RunOptions options = {});

//! RunOptions{} (tuned on the omniRob) for `robot`: the controller's values scaled to it
//! (controller_parameters_for), the FDI's sized to its motors (fdi_parameters_for), the stuck
//! test and via radius scaled like the controller's distances and times. Apply explicit
//! settings after this.
[[nodiscard]] RunOptions default_run_options(const RobotParameters& robot);

//! The simulated time a run of `route_length_m` with `faults` gets: options.max_sim_time_s, or
//! longer where the mission needs it (see RunOptions::time_limit_fits_mission).
[[nodiscard]] double time_limit_s(const MecanumModel& model, const RunOptions& options, FaultSet faults,
                                  double route_length_m);

//! One control period of the run.
struct TrajectorySample {
  double time_s = 0.0;
  RobotState state;
  WheelVector commanded_Nm = WheelVector::Zero();
  WheelVector applied_Nm = WheelVector::Zero();
  double obstacle_distance_m = 0.0;
  double obstacle_bearing_rad = 0.0;
  double goal_distance_m = 0.0;
  double attraction = 0.0;
  double repulsion = 0.0;
  FaultSet actual_faults;  //!< the wheels really failed
  FaultSet known_faults;   //!< what the controller knows (the FDI's reports, or actual_faults without FDI)
};

struct RunResult {
  Outcome outcome = Outcome::timeout;
  std::string message;  //!< why it ended, and where
  bool reached = false;
  PaperState paper_state = PaperState::S1;  //!< the paper's S1–S6 class of the faults at the end
  FaultSet faults;                          //!< actual faults at the end
  int collisions = 0;
  int boundary_violations = 0;
  double path_length_m = 0.0;
  //! Least footprint clearance over the control periods: exact when it is within d_o; beyond,
  //! unless exact_obstacle_distance, a lower bound (the robot never came within d_o). None when
  //! no period was simulated (an uncontrollable fault set, a mission with no route).
  std::optional<double> min_clearance_m;
  double time_s = 0.0;                //!< simulated time at the end
  double time_to_goal_s = -1.0;       //!< −1 when not reached
  double control_effort_N2m2s = 0.0;  //!< ∫ Σ τ_i² dt
  long steps = 0;                     //!< control periods
  //! Control periods in which the safety layer cut the command (halved it, or withheld it and
  //! the wheels coasted).
  long safety_stops = 0;
  long safety_withheld = 0;  //!< of those, periods withheld: no torque at all
  double wall_time_s = 0.0;
  FdiReport fdi;
  RobotState final_state;  //!< where the run ended (after the last recorded sample)
  std::vector<TrajectorySample> trajectory;
};

//! Throws faultnav::Error naming the field on a non-finite start, goal, via point or fault time.
void validate_mission(const Mission& mission, const std::vector<FaultEvent>& schedule);

//! Runs one mission with the fuzzy controller steering to its via points and then its goal (one
//! leg of a MissionRunner). Faults `initial` are present from t = 0, `schedule` adds more. A
//! fault set that is (or becomes) uncontrollable is refused before starting: outcome
//! uncontrollable. Throws faultnav::Error naming the field, before starting, on bad options
//! (validate) or a non-finite start, goal, via point, start twist or fault time.
[[nodiscard]] RunResult run_closed_loop(const MecanumModel& model, const CollisionWorld& world,
                                        const FuzzyRuleBases& rules, const Mission& mission, FaultSet initial,
                                        const std::vector<FaultEvent>& schedule, const RunOptions& options);

//! The result of a run refused because the fault set `initial` and `schedule` end in is not
//! controllable (outcome uncontrollable, with why); none when it is controllable.
[[nodiscard]] std::optional<RunResult> refuse_uncontrollable(const MecanumModel& model, FaultSet initial,
                                                             const std::vector<FaultEvent>& schedule);

}  // namespace faultnav
