#pragma once
//! Global guidance for the fuzzy controller: a route planned for what the faulty robot can still
//! drive, tracked segment by segment, and re-planned from where the robot is when it gets stuck
//! or the FDI reports a new fault. The paper's reactive controller only sees the nearest
//! obstacle, so it is trapped by U-shaped walls, mazes and passages off the straight line; the
//! route removes those local minima.
//!
//! Routes are planned for the fault set's drive kinematics (faultnav/route/route_planner.hpp) and
//! tracked by a turn/drive state machine whose driving is steered by the Run-To-Goal rule base
//! (pure pursuit along the segment). With `track_route = false` the earlier scheme is kept for
//! comparison: an any-heading route from OMPL's RRTConnect split into via points that the fuzzy
//! controller steers to.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "faultnav/planner/closed_loop.hpp"
#include "faultnav/planner/route_tracker.hpp"
#include "faultnav/route/route_parameters.hpp"
#include "faultnav/route/route_planner.hpp"

namespace faultnav {

struct HybridOptions {
  //! Time limit per margin tried (see plan_route). A guard for slow machines: the searches stop
  //! at their budgets in RouteParameters first (on the reference VM within about 3 s), and
  //! only then is a route independent of the machine's speed.
  double route_time_s = 10.0;
  int max_replans = 6;                        //!< re-plans after the first route
  double full_mobility_clearance_m = 0.3;     //!< route margin for S1/S2
  double reduced_mobility_clearance_m = 0.6;  //!< route margin for S3/S4/S5
  double stuck_time_s = 15.0;                 //!< shorter than the pure controller's: re-plan early
  double via_spacing_m = 1.5;                 //!< (track_route = false) via points this far apart on the route
  double via_radius_m = 0.8;                  //!< (track_route = false) a via point counts as passed within this
  double influence_range_m = 1.0;             //!< d_o while following a route that already keeps clearance
  //! Plan routes for the fault set's drive kinematics and track them (turn, drive straight,
  //! turn); false: route any SE(2) way and steer the fuzzy controller to via points on it.
  bool track_route = true;
  RouteParameters route;   //!< the route planner's own tuning
  RouteTracking tracking;  //!< how a route is tracked (track_route)
};

//! Every number of HybridOptions but its nested structs, once: name, OMPL name, unit kind, range,
//! doc line. validate(), hybrid_options_for and the fuzzy planner's OMPL parameters read it.
[[nodiscard]] span<const Parameter<HybridOptions>> hybrid_parameter_table();

//! Throws faultnav::Error naming the field.
void validate(const HybridOptions& options, std::string_view source);

//! HybridOptions{} (tuned on the omniRob) for `robot`: margins, via spacing and radius, d_o,
//! tree hops, room and passage distances × its length scale, the stuck time × its time scale,
//! the route tracking scaled (see robot_scale.hpp). Planning budgets and time limits stay.
[[nodiscard]] HybridOptions hybrid_options_for(const RobotParameters& robot);

//! The clearance the route keeps for a fault set (see the file comment).
[[nodiscard]] double route_clearance_m(FaultSet faults, const HybridOptions& options);

//! A collision-free route for the footprint (poses with the headings it was checked with) from
//! `start` to within `tolerance_m` of `goal`, keeping at least `clearance_m` from every obstacle
//! and the boundary. Empty when none is found.
//! With `kinematics`: plan_drivable_route, its pivot tree seeded from OMPL's seed
//! (ompl::RNG::getSeed()), so deterministic for a seed.
//! Without: RRTConnect on SE(2) (straight SE(2) motions), tried with half, then no margin if
//! none is found in `time_s`; it draws from OMPL's random sequence, so its routes vary.
//! `stop_requested` (polled by every search) gives up at once, with no route.
[[nodiscard]] std::optional<std::vector<Pose2>> plan_route(const CollisionWorld& world, const Pose2& start,
                                                           const Eigen::Vector2d& goal, double tolerance_m,
                                                           double clearance_m, double time_s,
                                                           const DriveKinematics* kinematics = nullptr,
                                                           const RouteParameters& parameters = {},
                                                           const std::function<bool()>& stop_requested = {});

struct HybridRunResult {
  RunResult run;                           //!< the whole drive, segments joined (times continue)
  int replans = 0;                         //!< after getting stuck
  int fault_replans = 0;                   //!< after the FDI reported a new fault
  double planning_time_s = 0.0;            //!< wall time spent planning routes
  std::vector<std::vector<Pose2>> routes;  //!< every route planned, in order
};

//! Drives the mission with route guidance, one MissionRunner leg per route. Each route is
//! planned for the faults the FDI has reported when it is planned (FaultMonitor), and re-planned
//! from where the robot stands when a detection arrives that the route was not planned for, or
//! when the robot gets stuck. Outcomes as run_closed_loop's; `stuck` only when
//! the re-plans are used up; `no_route` when no route is found from where the robot stands (the
//! message says where the way is narrowest and what the robot needs there: RouteReport);
//! `cancelled` when RunOptions::stop_requested ends a route search or a leg.
[[nodiscard]] HybridRunResult run_hybrid(const MecanumModel& model, const CollisionWorld& world,
                                         const FuzzyRuleBases& rules, const Mission& mission, FaultSet initial,
                                         const std::vector<FaultEvent>& schedule, const RunOptions& options,
                                         const HybridOptions& hybrid = {});

}  // namespace faultnav
