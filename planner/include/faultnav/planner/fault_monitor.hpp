#pragma once
//! What a mission knows of its wheels: the faults that really happen (the initial set and the
//! schedule), the simulated motor sensors, and the detector that reports from them. One monitor
//! lasts the whole mission, so a fault seen on one leg stays known on the next and every
//! detection's latency counts from when the wheel failed.

#include <cstdint>
#include <vector>

#include "faultnav/robot/fault_detection.hpp"

namespace faultnav {

class FaultMonitor {
 public:
  //! `use_fdi` false: the known faults are the actual ones at once (a fault known from
  //! maintenance). The sensors use `sensor_torque_constant_NmA` (the simulated motors), the
  //! residual `believed_torque_constant_NmA` (a wrong K shows up as a residual bias).
  FaultMonitor(const FdiParameters& fdi, double believed_torque_constant_NmA, double sensor_torque_constant_NmA,
               std::uint64_t seed, bool use_fdi, FaultSet initial, std::vector<FaultEvent> schedule);

  //! The wheels really failed at `time_s`.
  [[nodiscard]] FaultSet actual(double time_s) const { return faults_at(initial_, schedule_, time_s); }
  //! The wheels really failed once the schedule is over.
  [[nodiscard]] FaultSet final_faults() const;
  //! What the controller and the route planner may know: the detector's reports (or the actual
  //! faults without FDI).
  [[nodiscard]] FaultSet known() const { return known_; }
  [[nodiscard]] bool uses_fdi() const { return use_fdi_; }

  //! Start of a control period at `time_s`: without FDI the known faults follow the actual ones.
  void begin_period(double time_s);
  //! The period's command went out: the sensors measure it and the detector updates.
  void observe(const WheelVector& commanded_Nm, double time_s);

  //! Each failed wheel with when it failed and when it was reported; false alarms.
  [[nodiscard]] FdiReport report() const { return make_fdi_report(detector_, initial_, schedule_); }

 private:
  MotorSensorSimulator sensors_;
  FaultDetector detector_;
  bool use_fdi_;
  FaultSet initial_;
  std::vector<FaultEvent> schedule_;
  FaultSet known_;
};

}  // namespace faultnav
