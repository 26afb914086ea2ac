#include <gtest/gtest.h>

#include <cmath>

#include "faultnav/robot/error.hpp"
#include "faultnav/robot/fault_detection.hpp"

namespace faultnav {
namespace {

constexpr double kPeriod = 0.01;  // 100 Hz sampling

TEST(FaultDetection, NoFalseAlarmsOverAnHourOfNoisyHealthyDriving) {
  const FdiParameters params;  // documented defaults
  MotorSensorSimulator sensors(params, 7);
  FaultDetector detector(params);
  const WheelVector command(6, -6, 4, -8);
  for (int k = 0; k < 360000; ++k) detector.update(sensors.measure(command, FaultSet{}), k * kPeriod);
  EXPECT_TRUE(detector.detected().empty());
  EXPECT_EQ(make_fdi_report(detector, FaultSet{}, {}).false_alarms, 0);
}

TEST(FaultDetection, DetectsAnInjectedFaultAfterTheDebounce) {
  const FdiParameters params;
  MotorSensorSimulator sensors(params, 11);
  FaultDetector detector(params);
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
  MotorSensorSimulator sensors(params, 3);
  FaultDetector detector(params);
  for (int k = 0; k < 100; ++k) detector.update(sensors.measure(WheelVector::Zero(), FaultSet::parse("1")), k * kPeriod);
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
  const auto single = simulate_false_alarms(frequent, 0.02, 0.2, 5);
  const double expected_single = expected_false_alarms_per_hour(frequent, 0.02);
  EXPECT_GT(single.false_alarms, 1000);
  EXPECT_NEAR(single.per_hour() / expected_single, 1.0, 0.08);
  frequent.debounce_samples = 3;
  frequent.residual_threshold_Nm = 0.4;
  const auto debounced = simulate_false_alarms(frequent, 0.02, 1.0, 6);
  const double expected_debounced = expected_false_alarms_per_hour(frequent, 0.02);
  EXPECT_GT(debounced.false_alarms, 100);
  EXPECT_NEAR(debounced.per_hour() / expected_debounced, 1.0, 0.25);
  EXPECT_LT(expected_debounced, expected_single / 10);

  const FdiParameters defaults;
  EXPECT_NEAR(residual_noise_std_Nm(defaults), std::hypot(0.2, 0.5 * 0.2), 1e-12);
  EXPECT_LT(expected_false_alarms_per_hour(defaults, 0.02), 1e-9);
  EXPECT_EQ(simulate_false_alarms(defaults, 0.02, 1.0, 7).false_alarms, 0);
}

TEST(FaultDetection, RejectsBadParameters) {
  FdiParameters p;
  p.residual_threshold_Nm = -1;
  EXPECT_THROW(FaultDetector{p}, Error);
  p = {};
  p.torque_noise_std_Nm = std::nan("");
  EXPECT_THROW((MotorSensorSimulator{p, 1}), Error);
  p = {};
  p.debounce_samples = 0;
  EXPECT_THROW(FaultDetector{p}, Error);
}

}  // namespace
}  // namespace faultnav
