#pragma once
//! Global guidance for the fuzzy controller: a route planned for what the faulty robot can still
//! drive, tracked segment by segment, and re-planned from where the robot is when it gets stuck
//! or the FDI reports a new fault. The paper's reactive controller only sees the nearest
//! obstacle, so it is trapped by U-shaped walls, mazes and passages off the straight line; the
//! route removes those local minima.
//!
//! Fault-aware: every controllable fault set drives like a unicycle at its pivot
//! (DriveKinematics): S1/S2 along body x, S3 along body y, S5 along one body diagonal, turning on
//! the spot or, for S3/S4, about a point 0.67 m off centre. So a route is a chain of "turn about
//! the pivot, then drive straight" motions, each checked with the footprint at the heading the
//! robot will really have: an S5 robot passes a 1.5 m door only straight through its middle with
//! its body at 45°. Routes come from a guide route on a clearance grid, driven as it is where it
//! fits, else from a pivot RRT seeded at its tight spots (see plan_route). They keep a margin
//! that starts with the fault set's clearance and shrinks to what the tightest passage leaves
//! (never below 3 cm, 5 cm for S3/S4), and are tracked by a turn/drive state machine whose
//! driving is steered by the Run-To-Goal rule base (pure pursuit along the segment). With
//! `track_route = false` the earlier scheme is kept for comparison: an any-heading route split
//! into via points that the fuzzy controller steers to.

#include <cstdint>
#include <optional>
#include <vector>

#include "faultnav/planner/closed_loop.hpp"

namespace faultnav {

//! The route planner's tuning (plan_route and the searches behind it).
struct RouteParameters {
  //! A tracked route's margin halves down to this: a 1.5 m door leaves a diagonally driving
  //! omniRob 8 cm a side. S3/S4 track their offset pivot less tightly (it drifts a little in
  //! every turn), so theirs is larger.
  double smallest_margin_m = 0.03;
  double smallest_margin_offset_pivot_m = 0.05;
  double room_fraction = 0.9;  //!< the margin is at most this × the start's and goal's room
  //! The pivot tree's budget per margin tried, in samples: a count, not a time, so that a case
  //! plans the same route on any machine (the time limit, route_time_s, is only a guard). On
  //! the reference VM a sample takes 1–20 µs; the largest tree that found a route on the
  //! shipped maps needed 110 000 samples above the smallest margin, 335 000 at it.
  long tree_samples = 150000;
  double last_budget_factor = 4.0;    //!< the budgets at the smallest margin, × the others
  double tree_budget_fraction = 0.9;  //!< of each try's time limit for the pivot tree
  //! Pivot tree hops: this fraction of the map's diagonal, within [min, max].
  double tree_hop_fraction = 0.1;
  double tree_min_hop_m = 1.0;
  double tree_max_hop_m = 5.0;
  double goal_bias = 0.1;  //!< fraction of tree samples aimed at the goal
  double seed_bias = 0.3;  //!< fraction drawn from approach lines, escape lines and passages
  //! Guide search: cells with less than the turning room plus this cost up to
  //! 1 + tight_cost_factor per metre.
  double preferred_extra_room_m = 0.5;
  double tight_cost_factor = 3.0;
  //! Passages: the route is probed every passage_spacing_m; a spot with less than the margin
  //! plus passage_room_m is searched for its best line.
  double passage_spacing_m = 0.5;
  double passage_room_m = 0.3;
  //! Shuffle search (the last resort, where the pivot tree finds nothing at the smallest
  //! margin): a hybrid A* over the pivot's cell and heading whose edges turn about the pivot by
  //! 0, 1, 2, 4, 8 or 16 heading steps (under a quarter turn) and drive one step either way.
  int lattice_heading_bins = 72;     //!< heading steps per full turn (5°)
  double lattice_step_m = 0.16;      //!< drive per edge
  double lattice_cell_m = 0.12;      //!< pivot positions closer than this count as one state
  double lattice_turn_cost = 1.0;    //!< cost per metre the farthest corner sweeps turning
  double lattice_cusp_cost_m = 0.5;  //!< cost of reversing the drive
  //! × the centre's grid distance to the goal (≥ 1): greedy, since it is the last resort and
  //! must answer within its time (at 2 the office's S5 doors took the AGV 58 s, at 8 under 1 s)
  double lattice_heuristic_weight = 8.0;
  //! A shuffle is tracked less tightly than a straight drive (each of its many turns leaves a
  //! little drift): its margin is at least this where the start and goal leave room for it
  //! (with 3 cm the AGV stopped in the office's doors).
  double lattice_smallest_margin_m = 0.05;
  //! Its budget in node expansions (deterministic, as tree_samples); about 50 000 a second.
  long lattice_expansions = 400000;
  double lattice_budget_factor = 4.0;  //!< its time limit, × route_time_s
};

//! Throws faultnav::Error naming the field.
void validate(const RouteParameters& parameters, std::string_view source);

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
  RouteParameters route;  //!< the route planner's own tuning
};

//! Throws faultnav::Error naming the field.
void validate(const HybridOptions& options, std::string_view source);

//! HybridOptions{} (tuned on the omniRob) for `robot`: margins, via spacing and radius, d_o,
//! tree hops, room and passage distances × its length scale, the stuck time × its time scale
//! (see robot_scale.hpp). Planning budgets and time limits stay.
[[nodiscard]] HybridOptions hybrid_options_for(const RobotParameters& robot);

//! The clearance the route keeps for a fault set (see the file comment).
[[nodiscard]] double route_clearance_m(FaultSet faults, const HybridOptions& options);

//! A collision-free route for the footprint (poses with the headings it was checked with) from
//! `start` to within `tolerance_m` of `goal`, keeping at least `clearance_m` from every obstacle
//! and the boundary. Empty when none is found.
//! Without `kinematics`: RRTConnect on SE(2) (straight SE(2) motions), tried with half, then no
//! margin if none is found in `time_s`.
//! With `kinematics`: consecutive poses are joined the way a route follower moves (turn about the
//! pivot from the pose's heading, drive the pivot straight with the drive axis along the way;
//! each pose records the heading the robot arrives with). First the straight drive to the goal.
//! Then, per margin (halving, or jumping to what the tightest passage leaves, down to 3 cm, 5 cm
//! for S3/S4): a guide route for the centre on world.clearance_grid() (A* through cells with room for
//! the half width plus the margin, kept off walls, straightened; none: no route at this margin,
//! next margin), driven as it is when it fits; else its tight spots searched for the line through
//! them, then a pivot RRT whose samples include points on those lines (RouteParameters::
//! tree_samples per margin, 4× at the last). Where that finds nothing at the smallest margin but
//! the guide route exists, the shuffle search (RouteParameters::lattice_*) for many-point turns.
//! The searches with kinematics are deterministic: they stop at their budgets, or at `time_s`
//! per margin (4× at the last) if that comes first, which only a slow machine should see.
//! Without kinematics, RRTConnect draws from OMPL's random sequence, so its routes vary.
[[nodiscard]] std::optional<std::vector<Pose2>> plan_route(const CollisionWorld& world, const Pose2& start,
                                                           const Eigen::Vector2d& goal, double tolerance_m,
                                                           double clearance_m, double time_s,
                                                           const DriveKinematics* kinematics = nullptr,
                                                           const RouteParameters& parameters = {});

struct HybridRunResult {
  RunResult run;                           //!< the whole drive, segments joined (times continue)
  int replans = 0;                         //!< after getting stuck
  int fault_replans = 0;                   //!< after the FDI reported a new fault
  double planning_time_s = 0.0;            //!< wall time spent planning routes
  std::vector<std::vector<Pose2>> routes;  //!< every route planned, in order
};

//! Drives the mission with route guidance. Outcomes as run_closed_loop's; `stuck` only when
//! the re-plans are used up or no route exists from where the robot stands.
[[nodiscard]] HybridRunResult run_hybrid(const MecanumModel& model, const CollisionWorld& world,
                                         const FuzzyRuleBases& rules, const Mission& mission, FaultSet initial,
                                         const std::vector<FaultEvent>& schedule, const RunOptions& options,
                                         const HybridOptions& hybrid = {});

}  // namespace faultnav
