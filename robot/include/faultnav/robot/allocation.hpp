#pragma once
//! Fault-adaptive torque allocation Γ: the healthy wheels produce the demanded generalized
//! force as well as they can.

#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"

namespace faultnav {

//! The linear part of Γ (4×3, zero rows for failed wheels): τ = G F before saturation.
//! Depends only on the model and the fault set, so callers compute it once per fault set.
[[nodiscard]] Eigen::Matrix<double, 4, 3> allocation_matrix(const MecanumModel& model, FaultSet faults);

//! Scales τ uniformly so that every |τ_i| ≤ τ_max.
[[nodiscard]] WheelVector saturate_uniformly(const WheelVector& torques_Nm, double max_wheel_torque_Nm);

//! Weighted least squares on the healthy columns of J⁺ᵀ (the minimum-norm solution of
//! min ‖W(J⁺ᵀ_h τ_h − F)‖ with W = diag(1, 1, 1/(a+b)) so that moments and forces weigh
//! alike), then scaled down uniformly so that every |τ_i| ≤ τ_max (keeps the direction).
//! Failed wheels get 0. For an under-actuated set the result is the projection of F onto
//! what the healthy wheels can make.
[[nodiscard]] WheelVector allocate_wheel_torques(const MecanumModel& model, FaultSet faults,
                                                 const BodyVector& demanded_force);

}  // namespace faultnav
