#pragma once
// A start closer to the walls than a route's margin (where the safety layer stopped the robot, or
// where it was put): a route planned from there can keep no more than the start has, and a
// tracked robot drifts that much in a turn. Moving away first gives the rest of the route room.

#include <optional>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/core/pose.hpp"
#include "faultnav/robot/drive_kinematics.hpp"

namespace faultnav::detail {

// The cheapest turn about the pivot and straight drive (the route follower's motion) from
// `start` that never comes closer to anything than the start is, and ends with at least
// `room_m` of clearance: its end pose, or nothing where no such move of at most `reach_m`
// exists. Cost: the drive's length plus the turn's sweep at the footprint's farthest corner.
[[nodiscard]] std::optional<Pose2> back_off(const CollisionWorld& world, const DriveKinematics& kinematics,
                                            const Pose2& start, double room_m, double reach_m);

}  // namespace faultnav::detail
