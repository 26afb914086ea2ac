#include "faultnav/planner/fault_monitor.hpp"

#include <limits>
#include <utility>

namespace faultnav {

FaultMonitor::FaultMonitor(const FdiParameters& fdi, double believed_torque_constant_NmA,
                           double sensor_torque_constant_NmA, std::uint64_t seed, bool use_fdi, FaultSet initial,
                           std::vector<FaultEvent> schedule)
    : sensors_(fdi, sensor_torque_constant_NmA, seed),
      detector_(fdi, believed_torque_constant_NmA),
      use_fdi_(use_fdi),
      initial_(initial),
      schedule_(std::move(schedule)),
      known_(use_fdi ? FaultSet{} : actual(0.0)) {}

FaultSet FaultMonitor::final_faults() const { return actual(std::numeric_limits<double>::infinity()); }

void FaultMonitor::begin_period(double time_s) {
  if (!use_fdi_) known_ = actual(time_s);
}

void FaultMonitor::observe(const WheelVector& commanded_Nm, double time_s) {
  if (use_fdi_) known_ = detector_.update(sensors_.measure(commanded_Nm, actual(time_s)), time_s);
}

}  // namespace faultnav
