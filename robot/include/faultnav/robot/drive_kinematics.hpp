#pragma once
//! What the healthy wheels of a fault set can still drive: one body axis to translate along
//! and one body point to turn about. The controller drives by it, and the hybrid planner
//! checks its routes for it.

#include <Eigen/Core>

#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"
#include "faultnav/core/pose.hpp"

namespace faultnav {

//! How a robot drives whose healthy wheels are those outside a fault set: it
//! translates along one body axis and turns about one body point (the pivot, which stays still
//! while it turns). That makes every controllable fault set a unicycle at the pivot, which is
//! what the hybrid planner's routes are checked for.
struct DriveKinematics {
  Eigen::Vector2d drive_axis = Eigen::Vector2d::UnitX();  //!< body-frame unit vector
  //! Body velocity per rad/s of turn the healthy wheels make with it (S3/S4 turn with a
  //! sideways velocity; zero for S1, S2, S5, which turn on the spot).
  Eigen::Vector2d turn_lateral_mps_per_radps = Eigen::Vector2d::Zero();
  Eigen::Vector2d pivot_m = Eigen::Vector2d::Zero();  //!< body-frame turning point
  //! False for S3/S4: the robot keeps the drive sign `preferred_sign` (pivot trailing).
  bool reversible = true;
  double preferred_sign = 1.0;
  //! Steady twist the healthy wheels make when asked for ξ: D_b⁻¹ J⁺ᵀ Γ D_b ξ.
  Eigen::Matrix3d realizable = Eigen::Matrix3d::Identity();
  //! The drive axis with a sign, as an angle from body x.
  [[nodiscard]] double drive_angle_rad(double sign) const;
};

//! The drive kinematics of a fault set (Γ from allocation_matrix, the axis from analyze()).
[[nodiscard]] DriveKinematics drive_kinematics(const MecanumModel& model, FaultSet faults);
//! As a route tracker drives: it controls the pivot itself, which moves like a unicycle either
//! way, so S3/S4 may reverse too (in a 2 m maze an S3 robot that may not reverse cannot leave
//! a dead end: turning about a pivot 0.67 m off centre sweeps a 2.4 m circle).
[[nodiscard]] DriveKinematics route_drive_kinematics(const MecanumModel& model, FaultSet faults);

//! How a route follower drives its pivot straight from `from` to `to` when it faces
//! `heading_rad` there: the drive sign (the one needing the shorter turn, where the robot may
//! reverse) and the body heading that puts the signed drive axis along the segment.
struct SegmentDrive {
  double sign = 1.0;
  double heading_rad = 0.0;
};
[[nodiscard]] SegmentDrive segment_drive(const DriveKinematics& kinematics, double heading_rad,
                                         const Eigen::Vector2d& from, const Eigen::Vector2d& to);

//! World position of a body-frame point (e.g. the pivot) at a pose.
[[nodiscard]] Eigen::Vector2d world_point(const Pose2& pose, const Eigen::Vector2d& body_point_m);
//! The pose whose body-frame point `body_point_m` lies at `point` with heading `heading_rad`.
[[nodiscard]] Pose2 pose_with_point_at(const Eigen::Vector2d& point, double heading_rad,
                                       const Eigen::Vector2d& body_point_m);

}  // namespace faultnav
