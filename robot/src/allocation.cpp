#include "faultnav/robot/allocation.hpp"

#include <Eigen/QR>

namespace faultnav {

Eigen::Matrix<double, 4, 3> allocation_matrix(const MecanumModel& model, FaultSet faults) {
  const Eigen::Vector3d weight(1.0, 1.0, 1.0 / model.parameters().lever_arm_m());
  Eigen::Matrix<double, 3, 4> healthy = model.force_map();
  for (int w = 1; w <= 4; ++w) {
    if (faults.failed(w)) healthy.col(w - 1).setZero();
  }
  const Eigen::Matrix<double, 3, 4> weighted = weight.asDiagonal() * healthy;
  // Minimum-norm least squares: zero columns get zero torque.
  const Eigen::Matrix<double, 4, 3> pinv =
      Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, 3, 4>>(weighted).pseudoInverse();
  Eigen::Matrix<double, 4, 3> g = pinv * weight.asDiagonal();
  for (int w = 1; w <= 4; ++w) {
    if (faults.failed(w)) g.row(w - 1).setZero();
  }
  return g;
}

WheelVector saturate_uniformly(const WheelVector& torques_Nm, double max_wheel_torque_Nm) {
  const double peak = torques_Nm.cwiseAbs().maxCoeff();
  if (peak <= max_wheel_torque_Nm) return torques_Nm;
  return torques_Nm * (max_wheel_torque_Nm / peak);
}

WheelVector allocate_wheel_torques(const MecanumModel& model, FaultSet faults, const BodyVector& demanded_force) {
  return saturate_uniformly(allocation_matrix(model, faults) * demanded_force, model.parameters().max_wheel_torque_Nm);
}

}  // namespace faultnav
