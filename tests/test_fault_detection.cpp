#include <gtest/gtest.h>

#include <cmath>

#include "faultnav/core/error.hpp"
#include "faultnav/robot/fault_detection.hpp"

namespace faultnav {
namespace {

constexpr double kPeriod = 0.01;             // 100 Hz sampling
constexpr double kTorqueConstant_NmA = 0.5;  // the omniRob's K

TEST(FaultDetection, NoFalseAlarmsOverAnHourOfNoisyHealthyDriving) {
  const FdiParameters params;  // documented defaults
  MotorSensorSimulator sensors(params, kTorqueConstant_NmA, 7);
  FaultDetector detector(params, kTorqueConstant_NmA);
  const WheelVector command(6, -6, 4, -8);
  for (int k = 0; k < 360000; ++k) detector.update(sensors.measure(command, FaultSet{}), k * kPeriod);
  EXPECT_TRUE(detector.detected().empty());
  EXPECT_EQ(make_fdi_report(detector, FaultSet{}, {}).false_alarms, 0);
}

TEST(FaultDetection, DetectsAnInjectedFaultAfterTheDebounce) {
  const FdiParameters params;
  MotorSensorSimulator sensors(params, kTorqueConstant_NmA, 11);
  FaultDetector detector(params, kTorqueConstant_NmA);
  const std::vector<FaultEvent> events{{2.0, FaultSet::parse("24")}};
  const WheelVector command(5, 5, -5, -5);
  for (int k = 0; k < 400; ++k) {
    const double t = k * kPeriod;
    detector.update(sensors.measure(command, faults_at(FaultSet{}, events, t)), t);
  }
  EXPECT_EQ(detector.detected(), FaultSet::parse("24"));
  const auto report = make_fdi_report(detector, FaultSet{}, events);
  EXPECT_EQ(report.false_alarms, 0);
  ASSERT_EQ(report.detections.size(), 2U);
  for (const auto& d : report.detections) {
    ASSERT_TRUE(d.latency_s().has_value());
    // |r| = 5 N·m ≫ r* = 1.5: every sample is over, so latency is (debounce − 1) periods.
    EXPECT_NEAR(*d.latency_s(), (params.debounce_samples - 1) * kPeriod, 1e-9);
  }
}

TEST(FaultDetection, UncommandedFaultyWheelIsNotSeenAndReportedAsMissed) {
  const FdiParameters params;
  MotorSensorSimulator sensors(params, kTorqueConstant_NmA, 3);
  FaultDetector detector(params, kTorqueConstant_NmA);
  for (int k = 0; k < 100; ++k)
    detector.update(sensors.measure(WheelVector::Zero(), FaultSet::parse("1")), k * kPeriod);
  const auto report = make_fdi_report(detector, FaultSet::parse("1"), {});
  ASSERT_EQ(report.detections.size(), 1U);
  EXPECT_FALSE(report.detections[0].latency_s().has_value());
}

// The simulated false-alarm rate agrees with the analytic run-length estimate where alarms are
// frequent enough to count, and the documented defaults give none.
TEST(FaultDetection, SimulatedFalseAlarmsMatchTheAnalyticRate) {
  FdiParameters frequent;
  frequent.residual_threshold_Nm = 0.5;  // 2.2 σ_r
  frequent.debounce_samples = 1;
  const auto single = simulate_false_alarms(frequent, kTorqueConstant_NmA, 0.02, 0.2, 5);
  const double expected_single = expected_false_alarms_per_hour(frequent, kTorqueConstant_NmA, 0.02);
  EXPECT_GT(single.false_alarms, 1000);
  EXPECT_NEAR(single.per_hour() / expected_single, 1.0, 0.08);
  frequent.debounce_samples = 3;
  frequent.residual_threshold_Nm = 0.4;
  const auto debounced = simulate_false_alarms(frequent, kTorqueConstant_NmA, 0.02, 1.0, 6);
  const double expected_debounced = expected_false_alarms_per_hour(frequent, kTorqueConstant_NmA, 0.02);
  EXPECT_GT(debounced.false_alarms, 100);
  EXPECT_NEAR(debounced.per_hour() / expected_debounced, 1.0, 0.25);
  EXPECT_LT(expected_debounced, expected_single / 10);

  const FdiParameters defaults;
  EXPECT_NEAR(residual_noise_std_Nm(defaults, kTorqueConstant_NmA), std::hypot(0.2, 0.5 * 0.2), 1e-12);
  EXPECT_LT(expected_false_alarms_per_hour(defaults, kTorqueConstant_NmA, 0.02), 1e-9);
  EXPECT_EQ(simulate_false_alarms(defaults, kTorqueConstant_NmA, 0.02, 1.0, 7).false_alarms, 0);
}

TEST(FaultDetection, RejectsBadParameters) {
  FdiParameters p;
  p.residual_threshold_Nm = -1;
  EXPECT_THROW((FaultDetector{p, kTorqueConstant_NmA}), Error);
  p = {};
  p.torque_noise_std_Nm = std::nan("");
  EXPECT_THROW((MotorSensorSimulator{p, kTorqueConstant_NmA, 1}), Error);
  p = {};
  p.debounce_samples = 0;
  EXPECT_THROW((FaultDetector{p, kTorqueConstant_NmA}), Error);
  EXPECT_THROW((FaultDetector{FdiParameters{}, 0.0}), Error);
  EXPECT_THROW((MotorSensorSimulator{FdiParameters{}, std::nan(""), 1}), Error);
}

// The residual is r = τ_m − K i with the K the currents were drawn with: a detector with a
// different K sees a healthy wheel's command as a residual.
TEST(FaultDetection, SimulatorAndDetectorShareTheTorqueConstant) {
  FdiParameters quiet;
  quiet.torque_noise_std_Nm = 0.0;
  quiet.current_noise_std_A = 0.0;
  const WheelVector command(2, -2, 2, -2);
  MotorSensorSimulator sensors(quiet, 0.05, 1);
  const MotorMeasurement m = sensors.measure(command, FaultSet{});
  EXPECT_NEAR(m.current_A[0], 2.0 / 0.05, 1e-12);
  FaultDetector same(quiet, 0.05);
  EXPECT_TRUE(same.update(m, 0.0).empty());
  EXPECT_NEAR(same.last_residual_Nm().norm(), 0.0, 1e-12);
  FaultDetector other(quiet, 0.5);
  (void)other.update(m, 0.0);
  EXPECT_NEAR(other.last_residual_Nm()[0], 2.0 - 0.5 * 40.0, 1e-9);
}

}  // namespace
}  // namespace faultnav
