#include "faultnav/robot/drive_kinematics.hpp"

#include <Eigen/LU>
#include <cmath>

#include "faultnav/robot/allocation.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"

namespace faultnav {

double DriveKinematics::drive_angle_rad(double sign) const {
  return std::atan2(sign * drive_axis.y(), sign * drive_axis.x());
}

DriveKinematics drive_kinematics(const MecanumModel& model, FaultSet faults) {
  DriveKinematics k;
  const FaultAnalysis analysis = analyze(model, faults);
  if (analysis.can_translate_x) {
    k.drive_axis = Eigen::Vector2d::UnitX();
  } else if (analysis.can_translate_y) {
    k.drive_axis = Eigen::Vector2d::UnitY();
  } else if (analysis.can_translate_diagonal_pos) {
    k.drive_axis = Eigen::Vector2d(1, 1).normalized();
  } else if (analysis.can_translate_diagonal_neg) {
    k.drive_axis = Eigen::Vector2d(1, -1).normalized();
  }
  const Eigen::Matrix3d& damping = model.body_damping_matrix();
  k.realizable = damping.inverse() * model.force_map() * allocation_matrix(model, faults) * damping;
  // The turn the healthy wheels can make: the realizable twist with ω = 1 and nothing along
  // the drive direction. For S1, S2, S5 it is a pure rotation; for S3 and S4 it carries a
  // sideways velocity (the robot turns about a point on its drive axis, like a unicycle whose
  // wheel axle is offset), which the command includes instead of fighting it.
  const BodyVector turn = k.realizable * BodyVector(0, 0, 1);
  if (std::abs(turn.z()) > 1e-9) {
    Eigen::Vector2d lateral = turn.head<2>() / turn.z();
    lateral -= lateral.dot(k.drive_axis) * k.drive_axis;
    k.turn_lateral_mps_per_radps = lateral;
  }
  // The pivot p has zero velocity: lateral + ω ẑ × p = 0 per unit ω, so p = (−lateral_y, lateral_x).
  // For S3/S4 drive so that it trails behind the centre, as a car's rear axle does; pivoting
  // about a point ahead, the robot would steer like a forklift and swing its tail into the wall
  // it follows. Such a robot keeps that direction (it turns about the pivot to face the goal
  // instead of reversing).
  k.pivot_m = Eigen::Vector2d(-k.turn_lateral_mps_per_radps.y(), k.turn_lateral_mps_per_radps.x());
  k.reversible = k.pivot_m.norm() <= 1e-3;
  if (k.reversible) {
    k.pivot_m.setZero();
  } else {
    k.preferred_sign = k.pivot_m.dot(k.drive_axis) > 0.0 ? -1.0 : 1.0;
  }
  return k;
}

DriveKinematics route_drive_kinematics(const MecanumModel& model, FaultSet faults) {
  DriveKinematics k = drive_kinematics(model, faults);
  k.reversible = true;
  return k;
}

Eigen::Vector2d world_point(const Pose2& pose, const Eigen::Vector2d& body_point_m) {
  const Eigen::Vector3d offset = body_to_world(pose.theta_rad, BodyVector(body_point_m.x(), body_point_m.y(), 0.0));
  return {pose.x_m + offset.x(), pose.y_m + offset.y()};
}

Pose2 pose_with_point_at(const Eigen::Vector2d& point, double heading_rad, const Eigen::Vector2d& body_point_m) {
  const Eigen::Vector2d offset = world_point({0.0, 0.0, heading_rad}, body_point_m);
  return {point.x() - offset.x(), point.y() - offset.y(), heading_rad};
}

SegmentDrive segment_drive(const DriveKinematics& kinematics, double heading_rad, const Eigen::Vector2d& from,
                           const Eigen::Vector2d& to) {
  const Eigen::Vector2d step = to - from;
  const double direction = std::atan2(step.y(), step.x());
  const auto heading_for = [&](double sign) { return wrap_angle(direction - kinematics.drive_angle_rad(sign)); };
  SegmentDrive best{kinematics.preferred_sign, heading_for(kinematics.preferred_sign)};
  if (kinematics.reversible) {
    const SegmentDrive other{-best.sign, heading_for(-best.sign)};
    if (std::abs(wrap_angle(other.heading_rad - heading_rad)) < std::abs(wrap_angle(best.heading_rad - heading_rad))) {
      best = other;
    }
  }
  return best;
}

}  // namespace faultnav
