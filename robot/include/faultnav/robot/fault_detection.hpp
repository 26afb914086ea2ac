#pragma once
//! Fault detection and isolation from motor residuals, the paper's eqs. (7)–(8):
//! r_i = τ_mi − K i_i, wheel i is faulty when |r_i| ≥ r* for `debounce_samples` samples in a row.
//!
//! Fault model: the motor still draws the current of its command but the torque no longer
//! reaches the wheel (the wheel turns freely), so a faulty wheel under command shows
//! τ_m ≈ 0 while K i ≈ τ_command. A wheel that is commanded ~0 N·m cannot be told apart, and
//! then neither does the fault change the motion.

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "faultnav/core/parameter_table.hpp"
#include "faultnav/robot/fault_set.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"

namespace faultnav {

//! The FDI's own settings. The motor torque constant K of eq. (7) is the robot's
//! (RobotParameters::torque_constant_NmA) and is passed beside these, so there is one K.
struct FdiParameters {
  double torque_noise_std_Nm = 0.2;    //!< σ of the torque sensor
  double current_noise_std_A = 0.2;    //!< σ of the current sensor
  double residual_threshold_Nm = 1.5;  //!< r*
  int debounce_samples = 3;            //!< consecutive samples over r* before reporting
};

constexpr bool operator==(const FdiParameters& a, const FdiParameters& b) {
  return a.torque_noise_std_Nm == b.torque_noise_std_Nm && a.current_noise_std_A == b.current_noise_std_A &&
         a.residual_threshold_Nm == b.residual_threshold_Nm && a.debounce_samples == b.debounce_samples;
}
constexpr bool operator!=(const FdiParameters& a, const FdiParameters& b) {
  return !(a == b);
}

//! FdiParameters described once: what validate() and the fuzzy planner's OMPL parameters read.
[[nodiscard]] span<const Parameter<FdiParameters>> fdi_parameter_table();

//! Throws faultnav::Error naming `source` and the field when one is outside its table range.
void validate(const FdiParameters& params, std::string_view source);

//! One sample of the motor sensors.
struct MotorMeasurement {
  WheelVector torque_Nm = WheelVector::Zero();  //!< τ_m, torque measured at the wheel
  WheelVector current_A = WheelVector::Zero();  //!< i, motor current
};

//! Simulates the sensors with Gaussian noise; seeded, so runs repeat.
class MotorSensorSimulator {
 public:
  MotorSensorSimulator(FdiParameters params, double torque_constant_NmA, std::uint64_t seed);
  //! `commanded` is what the controller sends, `actual_faults` the wheels that really failed.
  [[nodiscard]] MotorMeasurement measure(const WheelVector& commanded_Nm, FaultSet actual_faults);

 private:
  FdiParameters params_;
  double torque_constant_NmA_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
};

//! The residual test with debounce; latches: a wheel once reported stays faulty.
class FaultDetector {
 public:
  FaultDetector(FdiParameters params, double torque_constant_NmA);
  //! Feeds one sample; returns the set reported so far.
  FaultSet update(const MotorMeasurement& sample, double time_s);
  [[nodiscard]] FaultSet detected() const { return detected_; }
  [[nodiscard]] WheelVector last_residual_Nm() const { return residual_; }
  //! Time each wheel was first reported, if it was.
  [[nodiscard]] std::optional<double> detection_time_s(int wheel) const;

 private:
  FdiParameters params_;
  double torque_constant_NmA_;
  FaultSet detected_;
  WheelVector residual_ = WheelVector::Zero();
  std::array<int, 4> over_count_{};
  std::array<std::optional<double>, 4> detected_at_{};
};

//! A wheel-fault event: `wheels` fail at `time_s` (and stay failed).
struct FaultEvent {
  double time_s = 0.0;
  FaultSet wheels;
};

constexpr bool operator==(const FaultEvent& a, const FaultEvent& b) {
  return a.time_s == b.time_s && a.wheels == b.wheels;
}
constexpr bool operator!=(const FaultEvent& a, const FaultEvent& b) {
  return !(a == b);
}

//! The wheels that have actually failed at time t.
[[nodiscard]] FaultSet faults_at(FaultSet initial, const std::vector<FaultEvent>& events, double time_s);

//! How the FDI did over a run.
struct FdiReport {
  struct Detection {
    int wheel = 0;
    double fault_time_s = 0.0;
    std::optional<double> detection_time_s;  //!< empty: missed
    [[nodiscard]] std::optional<double> latency_s() const;
  };
  std::vector<Detection> detections;  //!< one per wheel that actually failed
  int false_alarms = 0;               //!< wheels reported that had not failed (at that time)
};

//! σ of a healthy wheel's residual r = τ_m − K i: √(σ_τ² + K² σ_i²) (it does not depend on
//! the command, so false alarms depend on the noise alone).
[[nodiscard]] double residual_noise_std_Nm(const FdiParameters& params, double torque_constant_NmA);

//! Expected false alarms per hour of driving, 4 wheels sampled every `sample_period_s`: the
//! rate of runs of `debounce_samples` samples with |r| ≥ r*, p = erfc(r* / (σ_r √2)).
[[nodiscard]] double expected_false_alarms_per_hour(const FdiParameters& params, double torque_constant_NmA,
                                                    double sample_period_s);

struct FalseAlarmMeasurement {
  double hours = 0.0;
  long false_alarms = 0;
  [[nodiscard]] double per_hour() const { return hours > 0.0 ? false_alarms / hours : 0.0; }
};

//! Simulates `hours` of healthy noisy driving through MotorSensorSimulator and FaultDetector
//! (the detector latches, so it is restarted after each alarm), seeded.
[[nodiscard]] FalseAlarmMeasurement simulate_false_alarms(const FdiParameters& params, double torque_constant_NmA,
                                                          double sample_period_s, double hours, std::uint64_t seed);

//! Builds the report from the detector's state and the true fault history.
[[nodiscard]] FdiReport make_fdi_report(const FaultDetector& detector, FaultSet initial,
                                        const std::vector<FaultEvent>& events);

}  // namespace faultnav
