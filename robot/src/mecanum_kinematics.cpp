#include "faultnav/robot/mecanum_kinematics.hpp"

#include <cmath>
#include <numbers>

namespace faultnav {

Eigen::Matrix<double, 3, 4> forward_jacobian(double wheel_radius_m, double lever_arm_m) {
  Eigen::Matrix<double, 3, 4> jv;
  const double k = 1.0 / lever_arm_m;
  jv << 1, 1, -1, -1,  //
      1, -1, -1, 1,    //
      k, k, k, k;
  return (wheel_radius_m / 4.0) * jv;
}

Eigen::Matrix<double, 4, 3> inverse_jacobian(double wheel_radius_m, double lever_arm_m) {
  Eigen::Matrix<double, 4, 3> jinv;
  const double l = lever_arm_m;
  jinv << 1, 1, l,  //
      1, -1, l,     //
      -1, -1, l,    //
      -1, 1, l;
  return jinv / wheel_radius_m;
}

BodyVector to_vector(const Twist2& t) { return {t.vx_mps, t.vy_mps, t.omega_radps}; }
Twist2 to_twist(const BodyVector& v) { return {v.x(), v.y(), v.z()}; }

Eigen::Vector3d body_to_world(double theta_rad, const BodyVector& body) {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  return {c * body.x() - s * body.y(), s * body.x() + c * body.y(), body.z()};
}

Eigen::Vector3d world_to_body(double theta_rad, const Eigen::Vector3d& world) {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  return {c * world.x() + s * world.y(), -s * world.x() + c * world.y(), world.z()};
}

double wrap_angle(double angle_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  // std::remainder returns an angle already in (−π, π] unchanged; it is slow, and most are.
  if (angle_rad > -std::numbers::pi && angle_rad <= std::numbers::pi) return angle_rad;
  double wrapped = std::remainder(angle_rad, two_pi);  // in [−π, π]
  if (wrapped <= -std::numbers::pi) wrapped += two_pi;
  return wrapped;
}

}  // namespace faultnav
