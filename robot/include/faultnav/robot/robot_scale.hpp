#pragma once
//! How big and how fast a robot is next to the robot faultnav was tuned on (the omniRob of
//! robot/kuka_omnirob.yaml, whose values are the defaults of every parameter struct).
//!
//! Tuning values scale by similarity: a robot `length` times as large that drives `speed`
//! times as fast behaves like the reference when every distance is × length, every speed ×
//! speed, every time × length / speed, every rate (gain, yaw rate) × speed / length and every
//! deceleration × speed² / length. FDI torques scale with the torque limit instead: the
//! residual a failed wheel leaves is a fraction of what the motors can draw.

#include "faultnav/robot/fault_detection.hpp"
#include "faultnav/robot/robot_parameters.hpp"

namespace faultnav {

//! The two figures the scaling uses.
struct RobotSize {
  double length_m = 0.0;           //!< half the footprint's diagonal: the radius the robot sweeps turning
  double speed_mps = 0.0;          //!< steady top speed straight ahead on four wheels
  double acceleration_mps2 = 0.0;  //!< from rest straight ahead, all four wheels at τ_max
};

//! length_m = ½ √(L² + W²); speed_mps = τ_max r / μ_k (the friction torque balances τ_max),
//! at most ω_max r when the wheel speed is limited; acceleration_mps2 = 4 τ_max / (r m + 4 I_ω / r).
[[nodiscard]] RobotSize robot_size(const RobotParameters& robot);

//! A robot's size over the reference's: both 1 for the omniRob. `speed` is the top speed's ratio,
//! but at most √(acceleration ratio × length ratio): decelerations scale by speed² / length, so
//! a robot that cannot brake as hard as its top speed asks is driven as fast as it can brake.
struct RobotScale {
  double length = 1.0;
  double speed = 1.0;

  [[nodiscard]] double distance_m(double reference_m) const { return reference_m * length; }
  [[nodiscard]] double speed_mps(double reference_mps) const { return reference_mps * speed; }
  [[nodiscard]] double time_s(double reference_s) const { return reference_s * length / speed; }
  [[nodiscard]] double rate_per_s(double reference_per_s) const { return reference_per_s * speed / length; }
  [[nodiscard]] double deceleration_mps2(double reference_mps2) const {
    return reference_mps2 * speed * speed / length;
  }
};

//! `robot` next to RobotParameters{} (the omniRob).
[[nodiscard]] RobotScale robot_scale(const RobotParameters& robot);

//! FDI settings for `robot`: r* = 0.15 τ_max, torque noise σ = 0.02 τ_max, current noise σ such
//! that K σ_i = 0.01 τ_max, debounce 3 samples. For the omniRob (τ_max 10 N·m, K 0.5 N·m/A) these
//! are FdiParameters{}: 1.5 N·m, 0.2 N·m, 0.2 A. The noise figures stand for sensors of the same
//! grade as the omniRob's, sized to its motors; real sensors' σ go on the command line.
[[nodiscard]] FdiParameters fdi_parameters_for(const RobotParameters& robot);

}  // namespace faultnav
