#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/local_clearance.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"

namespace faultnav {
namespace {

// A gathering pays off when at least this many steps are left in its window.
constexpr double kGatherSteps = 4.0;
// The least step, in footprint travel: a motion that grazes an obstacle (touching it, or within
// a few micrometres) would otherwise take ever shorter steps towards the touching pose and never
// pass it. Between two free poses a step this short can hide at most this much penetration.
constexpr double kLeastStep_m = 1e-5;

// The clearances along one motion, each CollisionWorld::clearance's own number. In a world of
// many parts (a real building's meshes) a tight motion takes many short steps: there the parts
// near the robot are gathered once for a window around it (LocalClearance), and again when it
// leaves the window, instead of one broadphase query a step. A gathering costs about as much as
// a few queries, so only a motion with many steps left in the window gathers.
class MotionClearance {
 public:
  explicit MotionClearance(const CollisionWorld& world)
      : world_(world),
        window_m_(0.5 * world.footprint().circumradius_m()),
        scan_(world.ground_polygon_count() >= kLocalClearanceParts) {}

  // `sweep_left_m`: how far a footprint point can still move on the motion; the clearance is
  // needed only up to `cap_m`.
  double at(const Pose2& pose, double sweep_left_m, double cap_m) {
    const Eigen::Vector2d position(pose.x_m, pose.y_m);
    if (!in_window(position) && scan_ && next_step_m_ > 0.0 &&
        std::min(sweep_left_m, window_m_) >= kGatherSteps * next_step_m_) {
      // Every part that can be nearer than a window's width to the robot in the window.
      centre_m_ = position;
      local_.emplace(world_, centre_m_, 2.0 * window_m_ + world_.footprint().circumradius_m());
    }
    const double clearance = in_window(position) ? local_->clearance(pose, cap_m) : world_.clearance(pose);
    next_step_m_ = clearance < window_m_ ? 0.9 * clearance : 0.0;  // 0: not tight
    return clearance;
  }

 private:
  [[nodiscard]] bool in_window(const Eigen::Vector2d& position) const {
    return local_ && (position - centre_m_).norm() <= window_m_;
  }

  const CollisionWorld& world_;
  double window_m_;
  bool scan_;
  double next_step_m_ = 0.0;  // as check_motion steps (0.9 of the clearance), while tight
  Eigen::Vector2d centre_m_ = Eigen::Vector2d::Zero();
  std::optional<LocalClearance> local_;
};

}  // namespace

Pose2 interpolate(const Pose2& a, const Pose2& b, double t) {
  return {a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m),
          wrap_angle(a.theta_rad + t * wrap_angle(b.theta_rad - a.theta_rad))};
}

namespace {

// A clearance beyond this changes nothing: it passes `min_clearance_m`, is not contact, and
// steps to the motion's end (0.9 × it covers what is left).
double clearance_cap(double sweep_left_m, double min_clearance_m) {
  constexpr double kLeastCap_m = 1e-6;
  return std::max({min_clearance_m, sweep_left_m / 0.9 * (1.0 + 1e-9), kLeastCap_m});
}

// Conservative advancement with the clearance `at(pose, sweep_left_m, cap_m)` gives: the exact
// clearance where it is below cap_m, else at least cap_m.
template <typename Clearance>
MotionCheck advance(const CollisionWorld& world, const Pose2& a, const Pose2& b, double min_clearance_m,
                    Clearance&& at) {
  if (!is_finite(a) || !is_finite(b) || !std::isfinite(min_clearance_m)) return {};  // not free
  const double circumradius = world.footprint().circumradius_m();
  // Upper bound on how far any footprint point moves per unit of the motion parameter.
  const double sweep =
      std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) + circumradius * std::abs(wrap_angle(b.theta_rad - a.theta_rad));
  MotionCheck result;
  double t = 0.0;
  while (true) {
    const Pose2 pose = interpolate(a, b, t);
    const double sweep_left_m = (1.0 - t) * sweep;
    const double clearance = at(pose, sweep_left_m, clearance_cap(sweep_left_m, min_clearance_m));
    // At 0 only contact tells a touching pose from a valid one.
    if (clearance < min_clearance_m || (clearance <= 0.0 && world.nearest(pose).in_collision)) return result;
    result.last_free_fraction = t;
    if (t >= 1.0 || sweep <= 0.0) break;
    // 0.9: approach a wall geometrically so that the last free pose ends up close to it.
    t = std::min(1.0, t + std::max(0.9 * clearance, kLeastStep_m) / sweep);
  }
  result.free = true;
  result.last_free_fraction = 1.0;
  return result;
}

}  // namespace

MotionCheck check_motion(const CollisionWorld& world, const Pose2& a, const Pose2& b, double min_clearance_m) {
  MotionClearance clearances(world);
  return advance(world, a, b, min_clearance_m, [&clearances](const Pose2& pose, double sweep_left_m, double cap_m) {
    return clearances.at(pose, sweep_left_m, cap_m);
  });
}

MotionCheck check_motion_with(const CollisionWorld& world, const Pose2& a, const Pose2& b, double min_clearance_m,
                              const std::function<double(const Pose2&, double)>& clearance) {
  return advance(world, a, b, min_clearance_m, [&clearance](const Pose2& pose, double /*sweep_left_m*/, double cap_m) {
    return clearance(pose, cap_m);
  });
}

MotionCheck check_motion(const LocalClearance& local, const Pose2& a, const Pose2& b, double min_clearance_m) {
  return advance(
      local.world(), a, b, min_clearance_m,
      [&local](const Pose2& pose, double /*sweep_left_m*/, double cap_m) { return local.clearance(pose, cap_m); });
}

}  // namespace faultnav
