#pragma once
//! Global guidance for the fuzzy controller: a geometric route (OMPL RRTConnect on SE(2) with
//! faultnav's checkers, then shortcut) turned into via points that the controller follows, and
//! re-planned from where the robot is when it gets stuck. The paper's reactive controller only
//! sees the nearest obstacle, so it is trapped by U-shaped walls, mazes and passages off the
//! straight line; the route removes those local minima and the controller keeps doing what it
//! does well: avoiding the walls and coping with the failed wheels.
//!
//! Fault-aware: the route keeps a clearance chosen for what the robot can still drive. With
//! all wheels or three (S1/S2) it turns on the spot, so a small margin suffices; with two
//! (S3/S4 pivot about a point on an axis, S5 translates along one diagonal only) it needs room
//! to re-orient, so the route keeps more clearance (falling back to less when no such route
//! exists in the time given).

#include <cstdint>
#include <optional>
#include <vector>

#include "faultnav/planner/closed_loop.hpp"

namespace faultnav {

struct HybridOptions {
  double route_time_s = 2.0;                 //!< planning time per (re)plan
  int max_replans = 6;                       //!< re-plans after the first route
  double full_mobility_clearance_m = 0.3;    //!< route margin for S1/S2
  double reduced_mobility_clearance_m = 0.6; //!< route margin for S3/S4/S5
  double stuck_time_s = 15.0;                //!< shorter than the pure controller's: re-plan early
  double via_spacing_m = 1.5;                //!< route segments are split into via points this far apart
  double via_radius_m = 0.8;                 //!< a via point counts as passed within this distance
  double influence_range_m = 1.0;            //!< d_o while following a route that already keeps clearance
  //! Plan routes for the fault set's drive kinematics and track them (turn, drive straight,
  //! turn); false: route any SE(2) way and steer the fuzzy controller to via points on it.
  bool track_route = true;
};

//! Throws faultnav::Error naming the field.
void validate(const HybridOptions& options, std::string_view source);

//! The clearance the route keeps for a fault set (see the file comment).
[[nodiscard]] double route_clearance_m(FaultSet faults, const HybridOptions& options);

//! A collision-free route for the footprint (poses with the headings it was checked with) from
//! `start` to within `tolerance_m` of `goal`, keeping at least `clearance_m` from every obstacle
//! and the boundary (tried with half, then no margin if none is found in `time_s`). Empty when
//! there is none.
//! With `kinematics`, consecutive poses are joined the way a route follower with those drive
//! kinematics moves (turn about the pivot, drive straight along the drive axis, turn), and
//! every such motion is checked; without, by straight SE(2) motions.
[[nodiscard]] std::optional<std::vector<Pose2>> plan_route(const CollisionWorld& world, const Pose2& start,
                                                            const Eigen::Vector2d& goal, double tolerance_m,
                                                            double clearance_m, double time_s,
                                                            const DriveKinematics* kinematics = nullptr);

struct HybridRunResult {
  RunResult run;                 //!< the whole drive, segments joined (times continue)
  int replans = 0;               //!< after getting stuck
  int fault_replans = 0;         //!< after the FDI reported a new fault
  double planning_time_s = 0.0;  //!< wall time spent planning routes
  std::vector<std::vector<Pose2>> routes;  //!< every route planned, in order
};

//! Drives the mission with route guidance. Outcomes as run_closed_loop's; `stuck` only when
//! the re-plans are used up or no route exists from where the robot stands.
[[nodiscard]] HybridRunResult run_hybrid(const MecanumModel& model, const CollisionWorld& world,
                                         const FuzzyRuleBases& rules, const Mission& mission, FaultSet initial,
                                         const std::vector<FaultEvent>& schedule, const RunOptions& options,
                                         const HybridOptions& hybrid = {});

}  // namespace faultnav
