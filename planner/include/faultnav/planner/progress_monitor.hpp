#pragma once
//! When a mission stops making progress or runs out of time. Progress is the distance left
//! along the current leg's guidance (RouteTracker::advance_target), so a detour away from the
//! goal is not mistaken for being stuck.

#include <limits>

namespace faultnav {

class ProgressMonitor {
 public:
  //! Stuck: the distance left has not fallen by `progress_m` within `stuck_time_s`.
  ProgressMonitor(double stuck_time_s, double progress_m, double time_limit_s)
      : stuck_time_s_(stuck_time_s), progress_m_(progress_m), time_limit_s_(time_limit_s) {}

  //! A new leg from `time_s`: its distances are measured along new guidance.
  void start_leg(double time_s);
  //! The mission may run until `time_limit_s` if that is later than the limit so far.
  void extend_limit(double time_limit_s);
  //! Notes the distance left at `time_s`.
  void record(double time_s, double distance_left_m);

  [[nodiscard]] bool stuck(double time_s) const { return time_s - best_time_s_ > stuck_time_s_; }
  [[nodiscard]] bool timed_out(double time_s) const { return time_s >= time_limit_s_; }
  [[nodiscard]] double stuck_time_s() const { return stuck_time_s_; }
  [[nodiscard]] double time_limit_s() const { return time_limit_s_; }

 private:
  double stuck_time_s_;
  double progress_m_;
  double time_limit_s_;
  double best_distance_m_ = std::numeric_limits<double>::infinity();
  double best_time_s_ = 0.0;
};

}  // namespace faultnav
