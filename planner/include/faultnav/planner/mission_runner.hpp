#pragma once
//! One mission from its start to its outcome, on one clock and with one fault monitor. The robot
//! is driven leg by leg; each leg steers by its guidance (via points, or a route to track) until
//! the mission ends or the leg cannot go on. Then whoever gives the guidance decides: the
//! hybrid planner plans a new route from where the robot stands, for the faults the FDI has
//! reported by then (FaultMonitor), and drives another leg.
//!
//! Each control period: the monitor's known faults go to the controller; the progress monitor
//! ends a leg that makes no progress and the mission at its time limit; the route tracker (or
//! the fuzzy controller) commands; the safety guard halves or withholds the command; the
//! sensors and the detector see it; RK4 integrates the simulated robot.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/planner/route_tracker.hpp"

namespace faultnav {

//! What one leg steers by.
struct LegGuidance {
  std::vector<Eigen::Vector2d> via_m;  //!< steer to these in turn, then to the goal
  //! The faults via_m were planned for: a report of another wheel ends the leg
  //! (LegEnd::route_invalidated) for guidance planned anew. None: the via points stand whatever
  //! the FDI reports (the mission's own via points).
  std::optional<FaultSet> via_planned_for;
  //! Or track this route (the via points are ignored), then steer to the goal. A report of a
  //! wheel it was not planned for brakes the robot to rest and ends the leg.
  std::optional<TrackedRoute> route;
};

//! How a leg ended.
enum class LegEnd {
  mission_over,       //!< the mission has its outcome: reached, collision, out_of_bounds, timeout, cancelled
  stuck,              //!< no progress along the guidance within RunOptions::stuck_time_s
  guard_stopped,      //!< on a tracked route the safety layer stopped the robot: it did not follow the route
  route_invalidated,  //!< the FDI reported a wheel the guidance was not planned for (a tracked route: braked to rest)
};

class MissionRunner {
 public:
  //! Checks the options (validate), the mission's and schedule's numbers and the plant's
  //! footprint, and resolves the integration step; throws faultnav::Error naming the field. The
  //! caller refuses an uncontrollable fault set first (run_closed_loop does). Keeps references
  //! to every argument but `options` (copied): they must outlive the runner.
  MissionRunner(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
                const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
                const RunOptions& options);
  MissionRunner(const MissionRunner&) = delete;
  MissionRunner& operator=(const MissionRunner&) = delete;
  ~MissionRunner();

  //! Drives from where the robot stands by `guidance` until the mission ends or the leg cannot
  //! go on (the result's outcome and message then say why: `stuck`). The mission's time limit
  //! grows to fit the leg (RunOptions::time_limit_fits_mission). Once the mission is over, does
  //! nothing.
  LegEnd drive_leg(const LegGuidance& guidance);
  //! Ends the mission where the robot stands without driving on (no route, cancelled).
  void end(Outcome outcome, std::string message);

  [[nodiscard]] const RobotState& state() const;
  //! The faults the FDI has reported (the actual ones without FDI): what a new route is planned for.
  [[nodiscard]] FaultSet known_faults() const;
  [[nodiscard]] double time_s() const;
  //! Simulated time left before the mission's time limit [s].
  [[nodiscard]] double time_left_s() const;
  [[nodiscard]] bool over() const;
  //! The result so far (the outcome and message of the last leg).
  [[nodiscard]] const RunResult& result() const;
  //! The mission's result: one trajectory on the mission's clock, the FDI report of the whole
  //! mission, the wall time since the runner was made.
  [[nodiscard]] RunResult finish() &&;

 private:
  class Simulation;
  std::unique_ptr<Simulation> sim_;
};

}  // namespace faultnav
