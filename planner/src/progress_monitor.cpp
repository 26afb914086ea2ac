#include "faultnav/planner/progress_monitor.hpp"

#include <algorithm>
#include <limits>

namespace faultnav {

void ProgressMonitor::start_leg(double time_s) {
  best_distance_m_ = std::numeric_limits<double>::infinity();
  best_time_s_ = time_s;
}

void ProgressMonitor::extend_limit(double time_limit_s) { time_limit_s_ = std::max(time_limit_s_, time_limit_s); }

void ProgressMonitor::record(double time_s, double distance_left_m) {
  if (distance_left_m < best_distance_m_ - progress_m_) {
    best_distance_m_ = distance_left_m;
    best_time_s_ = time_s;
  }
}

}  // namespace faultnav
