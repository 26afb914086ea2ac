#pragma once
// The guide route: the shortest way for the robot's centre on the clearance grid, straightened
// into lines the footprint can drive along with its drive axis.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/collision/collision_world.hpp"
#include "faultnav/robot/drive_kinematics.hpp"
#include "faultnav/route/route_parameters.hpp"

namespace faultnav::detail {

// The shortest way for the robot's centre through cells whose clearance leaves room for the
// footprint's half width plus `margin_m` (less the grid's error: so where this finds nothing,
// no pose sequence keeps the margin), weighted to keep away from walls up to the circumradius
// plus the margin (where any heading fits) plus GuideParameters::preferred_extra_room_m, ending
// within `arrive_within_m` of the goal. Then straightened: a vertex is skipped where the
// straight line keeps what the path kept (up to that room) and at least the band the footprint
// sweeps driving along it, and a kept vertex, where the robot will turn, is one with room to
// turn. Each vertex faces the next (the last, along its arrival); the first keeps the start's
// heading. Nothing where the centre cannot get through at this margin.
//
// A grid search is complete and takes milliseconds where a sampling planner needs long to find
// a door with centimetres to spare (on the office, RRTConnect found none in 40 ms at 0.3 m and
// 0.15 m margins that the doors leave room for), and it can tell that there is no route.
[[nodiscard]] std::optional<std::vector<Pose2>> guide_route(const CollisionWorld& world, const ClearanceGrid& grid,
                                                            const DriveKinematics& k, const Pose2& start,
                                                            const Eigen::Vector2d& goal, double arrive_within_m,
                                                            double margin_m, const GuideParameters& parameters);

// Cell-by-cell steps through a passage are one line: drops every inner point that continues
// the line before it in the same direction.
[[nodiscard]] std::vector<Eigen::Vector2d> merge_collinear(const std::vector<Eigen::Vector2d>& points);

}  // namespace faultnav::detail
