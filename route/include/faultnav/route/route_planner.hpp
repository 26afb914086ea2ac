#pragma once
//! Routes a faulty robot can drive. Every controllable fault set drives like a unicycle at its
//! pivot (DriveKinematics): S1/S2 along body x, S3 along body y, S5 along one body diagonal,
//! turning on the spot or, for S3/S4, about a point off centre. So a route is a chain of "turn
//! about the pivot, then drive straight" motions, each checked with the footprint at the heading
//! the robot will really have: an S5 robot passes a 1.5 m door only straight through its middle
//! with its body at 45°.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/core/pose.hpp"
#include "faultnav/robot/drive_kinematics.hpp"
#include "faultnav/route/route_parameters.hpp"

namespace faultnav {

//! Why plan_drivable_route found no route: where the best guide route for the centre is
//! narrowest, and what the robot keeps there against what it needs.
struct RouteReport {
  //! Whether the centre alone gets through (a guide route exists at the smallest margin).
  bool guide_found = false;
  //! Whether the centre gets through at all, at no margin: false when the goal is walled off
  //! for this footprint whatever the heading.
  bool centre_gets_through = false;
  //! Where the best guide route comes closest to a wall, and how close (the room for the centre).
  Eigen::Vector2d narrowest_point = Eigen::Vector2d::Zero();
  double centre_room_m = 0.0;
  //! The most clearance the footprint keeps there, driving straight through along its drive
  //! axis on the best line (0: it does not fit).
  double narrowest_clearance_m = 0.0;
  double needed_clearance_m = 0.0;  //!< the smallest margin the robot drives with
  double swept_width_m = 0.0;       //!< the footprint's width across its drive axis
  //! Whether a search stopped at its time limit (RouteRequest::time_s) rather than its budget:
  //! on a slow machine or a world with costly collision checks, a route may still exist.
  bool timed_out = false;
  //! Whether the shuffle search, the last one, ended with no pose left to try: at its resolution
  //! (turns of shuffle_turn_deg, drives of shuffle_step_m, the finest lattice that ran out) no
  //! route exists, whatever the budgets.
  bool shuffle_exhausted = false;
  double shuffle_turn_deg = 0.0;
  double shuffle_step_m = 0.0;
  //! The finer lattice tried after that and stopped at its budget or time limit (0: none).
  double finer_shuffle_turn_deg = 0.0;
  double finer_shuffle_step_m = 0.0;
  bool finer_shuffle_timed_out = false;
  //! One sentence for a user.
  [[nodiscard]] std::string explanation() const;
};

//! One route to plan.
struct RouteRequest {
  Pose2 start;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double tolerance_m = 0.5;  //!< the centre ends within this of the goal
  double clearance_m = 0.3;  //!< the margin to keep from obstacles and the boundary, if it fits
  //! Time limit per margin tried: a guard for slow machines. The searches stop at their budgets
  //! in RouteParameters first, and only then is a route independent of the machine's speed.
  double time_s = 10.0;
  std::uint64_t seed = 0;  //!< with the request, seeds the pivot tree's samples
  //! Polled by the searches (every few samples): true gives up at once, with no route (an
  //! OMPL planner's termination condition).
  std::function<bool()> stop_requested;
};

//! A route for the footprint (poses with the headings it was checked with) from the start to
//! within the tolerance of the goal that the robot drives by turning about its pivot and
//! driving the pivot straight: each pose records the heading the robot arrives with. Empty when
//! none is found.
//!
//! First the straight drive to the goal. Then, per margin (starting at the clearance, at most
//! MarginParameters::room_fraction × the start's and goal's room, halving or jumping to what the
//! tightest passage leaves, down to MarginParameters::smallest_m, or smallest_offset_pivot_m for
//! an offset pivot): a guide route for the centre on world.clearance_grid() (none: no route at
//! this margin, next margin), driven as it is when it fits; else its tight spots searched for
//! the line through them, then a pivot tree whose samples include points on those lines
//! (TreeParameters::samples per margin, × last_budget_factor at the last). Where that finds
//! nothing at the smallest margin but the guide route exists, the shuffle search for many-point
//! turns. Deterministic for a request: the searches stop at their budgets, or at the time limit
//! if that comes first, which only a slow machine should see. Without a route, `report` (when
//! given) says why.
[[nodiscard]] std::optional<std::vector<Pose2>> plan_drivable_route(const CollisionWorld& world,
                                                                    const DriveKinematics& kinematics,
                                                                    const RouteRequest& request,
                                                                    const RouteParameters& parameters = {},
                                                                    RouteReport* report = nullptr);

}  // namespace faultnav
