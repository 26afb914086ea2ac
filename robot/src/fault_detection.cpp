#include "faultnav/robot/fault_detection.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>

#include "faultnav/core/error.hpp"

namespace faultnav {

namespace {

#define FAULTNAV_FIELD(path) FAULTNAV_PARAMETER_FIELD(FdiParameters, path)

// Torques and currents are sized to the motors by fdi_parameters_for, not by the robot's scale.
const std::array<Parameter<FdiParameters>, 4> kFdiTable{{
    {"fdi.torque_noise_std_Nm", "fdi_torque_noise", UnitKind::torque, parameter_ranges::non_negative, "0:0.1:1",
     "sigma of the simulated torque sensor [N m]", FAULTNAV_FIELD(torque_noise_std_Nm)},
    {"fdi.current_noise_std_A", "fdi_current_noise", UnitKind::current, parameter_ranges::non_negative, "0:0.1:1",
     "sigma of the simulated current sensor [A]", FAULTNAV_FIELD(current_noise_std_A)},
    {"fdi.residual_threshold_Nm", "fdi_threshold", UnitKind::torque, parameter_ranges::positive, "0.5:0.5:5",
     "r*: a wheel whose residual reaches this is a fault candidate [N m]", FAULTNAV_FIELD(residual_threshold_Nm)},
    {"fdi.debounce_samples",
     "fdi_debounce",
     UnitKind::count,
     {1.0, 10000.0},
     "1:1:10",
     "consecutive samples over r* before a fault is reported",
     FAULTNAV_FIELD(debounce_samples)},
}};

#undef FAULTNAV_FIELD

}  // namespace

span<const Parameter<FdiParameters>> fdi_parameter_table() {
  return kFdiTable;
}

void validate(const FdiParameters& p, std::string_view source) {
  check_parameters(fdi_parameter_table(), p, source);
}

namespace {
void require_torque_constant(double torque_constant_NmA) {
  if (!std::isfinite(torque_constant_NmA) || torque_constant_NmA <= 0.0) {
    throw Error(fmt::format("fault detection: the robot's torque_constant_NmA must be a finite positive number, got {}",
                            torque_constant_NmA));
  }
}
}  // namespace

MotorSensorSimulator::MotorSensorSimulator(FdiParameters params, double torque_constant_NmA, std::uint64_t seed)
    : params_(params), torque_constant_NmA_(torque_constant_NmA), rng_(seed) {
  validate(params_, "fault detection parameters");
  require_torque_constant(torque_constant_NmA_);
}

MotorMeasurement MotorSensorSimulator::measure(const WheelVector& commanded_Nm, FaultSet actual_faults) {
  MotorMeasurement sample;
  for (int i = 0; i < 4; ++i) {
    // The motor draws the current of its command; a failed wheel receives no torque.
    const double wheel_torque = actual_faults.failed(i + 1) ? 0.0 : commanded_Nm[i];
    const double current = commanded_Nm[i] / torque_constant_NmA_;
    sample.torque_Nm[i] = wheel_torque + params_.torque_noise_std_Nm * unit_normal_(rng_);
    sample.current_A[i] = current + params_.current_noise_std_A * unit_normal_(rng_);
  }
  return sample;
}

FaultDetector::FaultDetector(FdiParameters params, double torque_constant_NmA)
    : params_(params), torque_constant_NmA_(torque_constant_NmA) {
  validate(params_, "fault detection parameters");
  require_torque_constant(torque_constant_NmA_);
}

FaultSet FaultDetector::update(const MotorMeasurement& sample, double time_s) {
  residual_ = sample.torque_Nm - torque_constant_NmA_ * sample.current_A;
  std::uint8_t newly = 0;
  for (int i = 0; i < 4; ++i) {
    over_count_[i] = std::abs(residual_[i]) >= params_.residual_threshold_Nm ? over_count_[i] + 1 : 0;
    if (over_count_[i] >= params_.debounce_samples && !detected_.failed(i + 1)) {
      newly |= static_cast<std::uint8_t>(1U << i);
      detected_at_[i] = time_s;
    }
  }
  detected_ = detected_ | FaultSet::from_mask(newly);
  return detected_;
}

std::optional<double> FaultDetector::detection_time_s(int wheel) const {
  return detected_at_.at(wheel - 1);
}

FaultSet faults_at(FaultSet initial, const std::vector<FaultEvent>& events, double time_s) {
  FaultSet active = initial;
  for (const auto& e : events) {
    if (e.time_s <= time_s) active = active | e.wheels;
  }
  return active;
}

std::optional<double> FdiReport::Detection::latency_s() const {
  if (!detection_time_s) return std::nullopt;
  return *detection_time_s - fault_time_s;
}

FdiReport make_fdi_report(const FaultDetector& detector, FaultSet initial, const std::vector<FaultEvent>& events) {
  FdiReport report;
  for (int w = 1; w <= 4; ++w) {
    std::optional<double> fault_time;
    if (initial.failed(w)) fault_time = 0.0;
    for (const auto& e : events) {
      if (e.wheels.failed(w) && (!fault_time || e.time_s < *fault_time)) fault_time = e.time_s;
    }
    const auto detected = detector.detection_time_s(w);
    if (fault_time) {
      if (detected && *detected < *fault_time) {
        ++report.false_alarms;  // reported before it happened
        report.detections.push_back({w, *fault_time, std::nullopt});
      } else {
        report.detections.push_back({w, *fault_time, detected});
      }
    } else if (detected) {
      ++report.false_alarms;
    }
  }
  return report;
}

double residual_noise_std_Nm(const FdiParameters& params, double torque_constant_NmA) {
  return std::hypot(params.torque_noise_std_Nm, torque_constant_NmA * params.current_noise_std_A);
}

double expected_false_alarms_per_hour(const FdiParameters& params, double torque_constant_NmA, double sample_period_s) {
  validate(params, "fault detection parameters");
  require_torque_constant(torque_constant_NmA);
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) {
    throw Error(fmt::format("sample period must be a finite positive number, got {}", sample_period_s));
  }
  const double sigma = residual_noise_std_Nm(params, torque_constant_NmA);
  const double p = sigma > 0.0 ? std::erfc(params.residual_threshold_Nm / (sigma * std::numbers::sqrt2)) : 0.0;
  // A run starts at a sample over r* that follows one under it; it alarms if the next
  // debounce − 1 samples are over too.
  const double runs_per_sample = (1.0 - p) * std::pow(p, params.debounce_samples);
  return 4.0 * runs_per_sample * 3600.0 / sample_period_s;
}

FalseAlarmMeasurement simulate_false_alarms(const FdiParameters& params, double torque_constant_NmA,
                                            double sample_period_s, double hours, std::uint64_t seed) {
  if (!(hours > 0.0) || !std::isfinite(hours)) throw Error(fmt::format("hours must be positive, got {}", hours));
  (void)expected_false_alarms_per_hour(params, torque_constant_NmA, sample_period_s);  // validates
  MotorSensorSimulator sensors(params, torque_constant_NmA, seed);
  FaultDetector detector(params, torque_constant_NmA);
  FalseAlarmMeasurement m{hours, 0};
  const auto samples = static_cast<long>(std::ceil(hours * 3600.0 / sample_period_s));
  // The command does not change a healthy residual; a varying one exercises the sign logic.
  WheelVector command(6.0, -6.0, 4.0, -8.0);
  for (long k = 0; k < samples; ++k) {
    if (k % 500 == 0) command = -command;
    if (!detector.update(sensors.measure(command, FaultSet{}), k * sample_period_s).empty()) {
      m.false_alarms += static_cast<long>(detector.detected().count());
      detector = FaultDetector(params, torque_constant_NmA);
    }
  }
  return m;
}

}  // namespace faultnav
