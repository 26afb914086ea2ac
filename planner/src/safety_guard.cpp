#include "faultnav/planner/safety_guard.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"

namespace faultnav {
namespace {
// |(x, y)| of speeds and in-world displacements, far from overflow (and an overflow to inf only
// makes the guard more cautious): std::hypot's care for it cost a sixth of the guard's time.
double planar_norm(double x, double y) {
  return std::sqrt(x * x + y * y);
}
}  // namespace

SafetyGuard::SafetyGuard(const MecanumModel& model, const CollisionWorld& world, SafetyParameters params)
    : model_(&model),
      world_(&world),
      params_(params),
      step_s_(std::min(params.coast_step_s, model.max_stable_step_s())),
      footprint_radius_m_(world.footprint().circumradius_m()) {
  // Coasting, M ξ' = −D ξ − C(ξ) ξ and C does no work, so the kinetic energy ½ ξᵀMξ falls at
  // least at twice the smallest generalized eigenvalue μ of (D, M).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> solver(model.body_damping_matrix(),
                                                                         model.body_mass_matrix());
  decay_rate_per_s_ = solver.eigenvalues().minCoeff();
  const Eigen::Vector3d w(1.0, 1.0, footprint_radius_m_);
  reach_weight_ = w.dot(model.body_mass_matrix().ldlt().solve(w));
  const Eigen::Matrix3d& m = model.body_mass_matrix();
  const Eigen::Matrix3d& d = model.body_damping_matrix();
  const auto diagonal_xy_equal = [](const Eigen::Matrix3d& a) {
    const double scale = a.cwiseAbs().maxCoeff();
    return (a - Eigen::Matrix3d(a.diagonal().asDiagonal())).cwiseAbs().maxCoeff() <= 1e-12 * scale &&
           std::abs(a(0, 0) - a(1, 1)) <= 1e-12 * scale;
  };
  separable_ = diagonal_xy_equal(m) && diagonal_xy_equal(d);
  linear_decay_per_s_ = d(0, 0) / m(0, 0);
  yaw_decay_per_s_ = d(2, 2) / m(2, 2);
  linear_coast_s_ = 1.0 / linear_decay_per_s_;
  yaw_coast_s_ = 1.0 / yaw_decay_per_s_;
  chassis_mass_share_ = model.parameters().mass_kg / m(0, 0);
  // How much each wheel's torque can push each body axis, |M⁻¹ J⁻ᵀ|; friction only slows the
  // twist (D_b is diagonal and positive for a Mecanum base, as M_b is).
  const Eigen::Matrix<double, 3, 4> force_map = model.inverse_jacobian().transpose();
  twist_change_per_torque_ = (model.body_mass_matrix().inverse() * force_map).cwiseAbs();
  coriolis_mass_share_ =
      model.parameters().mass_kg / std::min(model.body_mass_matrix()(0, 0), model.body_mass_matrix()(1, 1));
}

double SafetyGuard::coast_reach_m(const Twist2& twist) const {
  if (separable_) {
    // M_b and D_b diagonal with equal x and y entries (a Mecanum base): the Coriolis terms only
    // turn (v_x, v_y), so |v| and |ω| each decay at their own rate.
    return params_.coast_stretch * (planar_norm(twist.vx_mps, twist.vy_mps) * linear_coast_s_ +
                                    footprint_radius_m_ * std::abs(twist.omega_radps) * yaw_coast_s_);
  }
  // A footprint point moves at most |v| + R|ω|, which is at most √(ξᵀMξ · wᵀM⁻¹w) with
  // w = (1, 1, R) by Cauchy-Schwarz (signs aside); that falls as e^{−μt}, so the path is at
  // most that over μ.
  const Eigen::Vector3d xi(twist.vx_mps, twist.vy_mps, twist.omega_radps);
  const double energy = xi.dot(model_->body_mass_matrix() * xi);
  return params_.coast_stretch * std::sqrt(energy * reach_weight_) / decay_rate_per_s_;
}

double SafetyGuard::stoppable_speed_mps(const Eigen::Vector2d& body_direction, double room_m) const {
  // coast_reach_m is proportional to the twist: the reach of a unit speed scales to room_m.
  const double reach_per_mps = coast_reach_m(Twist2{body_direction.x(), body_direction.y(), 0.0});
  return std::max(0.0, room_m) / reach_per_mps;
}

double SafetyGuard::command_reach_m(const RobotState& state, const WheelVector& commanded, double period_s) const {
  // Whichever wheels fail, each applies at most its commanded torque (and at most τ_max), so
  // each twist component changes by at most |M⁻¹ J⁻ᵀ| |τ| × period, and the footprint moves at
  // most its speed then × period; a coast from there reaches no farther than from that larger
  // twist. Away from obstacles this settles the check for every fault set at once.
  const Twist2& v = state.twist;
  const WheelVector torque_bound_Nm = commanded.cwiseAbs().cwiseMin(model_->parameters().max_wheel_torque_Nm);
  Eigen::Vector3d change = period_s * (twist_change_per_torque_ * torque_bound_Nm);
  // The rotating frame turns (v_x, v_y) at ω: m |ω| |v| more force on each.
  const double coriolis = coriolis_mass_share_ * std::abs(v.omega_radps) * planar_norm(v.vx_mps, v.vy_mps) * period_s;
  change.x() += coriolis;
  change.y() += coriolis;
  const Twist2 upper{std::abs(v.vx_mps) + change.x(), std::abs(v.vy_mps) + change.y(),
                     std::abs(v.omega_radps) + change.z()};
  const double travel_m =
      (planar_norm(upper.vx_mps, upper.vy_mps) + std::abs(upper.omega_radps) * footprint_radius_m_) * period_s;
  return travel_m + coast_reach_m(upper);
}

bool SafetyGuard::clear_for_reach(const RobotState& state, double reach_m, double floor_m, double clearance_m) const {
  // `clearance_m` (the sensed clearance, exact or the grid's bound) is most often at least the
  // grid's bound, so the grid is asked only when it alone falls short.
  if (clearance_m - reach_m >= floor_m) return true;
  return world_->clearance_grid().footprint_clearance_lower_bound_m(state.pose) - reach_m >= floor_m;
}

LocalClearance SafetyGuard::near(const RobotState& state, double reach_m) const {
  // Twice the reach: the coasts checked stay well inside, so the world is rarely asked itself.
  return {*world_, Eigen::Vector2d(state.pose.x_m, state.pose.y_m),
          footprint_radius_m_ + params_.margin_m + 2.0 * reach_m};
}

double SafetyGuard::footprint_displacement_m(const Pose2& from, const Pose2& to) const {
  // A point at radius ≤ R moves at most |Δp| + R |Δθ|; the clearance, a distance, changes by at
  // most the farthest any footprint point moved.
  return planar_norm(to.x_m - from.x_m, to.y_m - from.y_m) +
         footprint_radius_m_ * std::abs(wrap_angle(to.theta_rad - from.theta_rad));
}

bool SafetyGuard::at_rest(const Twist2& twist) const {
  return planar_norm(twist.vx_mps, twist.vy_mps) + std::abs(twist.omega_radps) * footprint_radius_m_ <
         params_.rest_speed_mps;
}

bool SafetyGuard::coast_is_safe(RobotState state, double floor_m) const {
  return coast_is_safe(state, floor_m, 0.0, near(state, coast_reach_m(state.twist)));
}

bool SafetyGuard::coast_is_safe(RobotState state, double floor_m, double clearance_bound_m,
                                const LocalClearance& local) const {
  if (separable_) {
    return line_coast_is_safe(state, floor_m, clearance_bound_m, local) ||
           closed_form_coast_is_safe(state, floor_m, clearance_bound_m, local);
  }
  const WheelVector no_torque = WheelVector::Zero();
  // The predicted coast stops short of a longer real one by up to (stretch − 1) × its path.
  double extra_m = 0.0;
  // The last exact clearance and where it was measured: the clearance moves by at most the
  // footprint's displacement since, so it brackets the clearance now. NaN until the first
  // query: std::max skips it (it is never the first element) and `undecided` is false then.
  double measured_m = std::numeric_limits<double>::quiet_NaN();
  Pose2 measured_at;
  for (double t = 0.0;; t += step_s_) {
    const double reach = coast_reach_m(state.twist);
    const double moved_m = std::isnan(measured_m) ? 0.0 : footprint_displacement_m(measured_at, state.pose);
    // The grid's lower bound, the caller's (at the start) or the last measurement's settle most
    // checks without an exact query; they give the verdict the exact clearance would.
    const double lower = std::max({clearance_bound_m, measured_m - moved_m,
                                   world_->clearance_grid().footprint_clearance_lower_bound_m(state.pose)});
    clearance_bound_m = 0.0;
    if (lower - reach - extra_m >= floor_m) return true;
    const bool clear_now = lower - extra_m >= floor_m;
    if (clear_now && at_rest(state.twist)) return true;
    // Clear now, and not clear of the whole coast yet even at the bracket's top: go on.
    const bool undecided = clear_now && measured_m + moved_m - reach - extra_m < floor_m;
    if (!undecided) {
      measured_m = local.clearance(state.pose);
      measured_at = state.pose;
      if (measured_m - extra_m < floor_m) return false;
      if (measured_m - reach - extra_m >= floor_m || at_rest(state.twist)) return true;
    }
    if (t >= params_.longest_coast_s) return false;
    const Twist2& v = state.twist;
    extra_m += (params_.coast_stretch - 1.0) * step_s_ *
               (planar_norm(v.vx_mps, v.vy_mps) + footprint_radius_m_ * std::abs(v.omega_radps));
    state = integrate_rk4(*model_, state, no_torque, step_s_);
  }
}

bool SafetyGuard::closed_form_coast_is_safe(const RobotState& start, double floor_m, double clearance_bound_m,
                                            const LocalClearance& local) const {
  // With M_b and D_b separable (coast_reach_m), ω = ω₀e^{−bt} and the world-frame velocity V
  // keeps |V₀|e^{−at} while it turns by (1 − κ) of the heading change (κ = m / M_l: the Coriolis
  // force acts on the chassis, the wheels' inertia adds to M_l). The pose below takes V as not
  // turning, which puts the position off by at most `turn` × the distance driven.
  const double a = linear_decay_per_s_;
  const double b = yaw_decay_per_s_;
  const double a_s = linear_coast_s_;  // 1 / a
  const double b_s = yaw_coast_s_;     // 1 / b
  const Twist2& v = start.twist;
  const Eigen::Vector2d velocity = Eigen::Rotation2Dd(start.pose.theta_rad) * Eigen::Vector2d(v.vx_mps, v.vy_mps);
  const double linear_speed = velocity.norm();
  const double yaw_speed = footprint_radius_m_ * std::abs(v.omega_radps);  // of the farthest footprint point
  const double turn = std::abs(1.0 - chassis_mass_share_) * std::abs(v.omega_radps) * b_s;
  // The real footprint is this far from the predicted one per metre driven: the stretch, the turn.
  const double off_per_m = params_.coast_stretch - 1.0 + turn;
  const double whole_m = linear_speed * a_s + yaw_speed * b_s;
  const double slower_decay = std::min(a, b);
  double end_clearance_m = 0.0;  // measured before the first step
  double t = 0.0;
  for (int sample = 0; sample < kMostCoastSamples; ++sample) {
    const double linear_left = sample == 0 ? 1.0 : std::exp(-a * t);
    const double yaw_left = sample == 0 ? 1.0 : std::exp(-b * t);
    const double driven_m = linear_speed * (1.0 - linear_left) * a_s + yaw_speed * (1.0 - yaw_left) * b_s;
    const double speed_mps = linear_speed * linear_left + yaw_speed * yaw_left;
    const Pose2 pose{start.pose.x_m + velocity.x() * (1.0 - linear_left) * a_s,
                     start.pose.y_m + velocity.y() * (1.0 - linear_left) * a_s,
                     start.pose.theta_rad + v.omega_radps * (1.0 - yaw_left) * b_s};
    const double off_m = off_per_m * driven_m;
    const double rest_m = params_.coast_stretch * (whole_m - driven_m);
    // At the start the caller's bound or the grid's is often room enough to step from; after a
    // step neither is, but near the end the end's clearance is: the pose is within the rest of
    // the predicted path, whole_m − driven_m, of the end (less a rounding allowance).
    const double clearance_bound = sample == 0 ? world_->clearance_grid().footprint_clearance_lower_bound_m(pose)
                                               : end_clearance_m - (whole_m - driven_m) * (1.0 + 1e-12) - 1e-9;
    double clearance = std::max(clearance_bound_m, clearance_bound);
    if (clearance - off_m - rest_m >= floor_m) return true;
    if (sample > 0 || clearance - off_m <= floor_m) {
      clearance = local.clearance(pose);
      if (clearance - off_m < floor_m) return false;
      if (clearance - off_m - rest_m >= floor_m || speed_mps < params_.rest_speed_mps) return true;
    }
    if (t >= params_.longest_coast_s) return false;
    // Not settled at the start: a coast along a wall is then most often settled at its end.
    if (sample == 0) {
      end_clearance_m = end_clearance(start, velocity, local);
      if (end_clearance_m - whole_m * off_per_m < floor_m) return false;
    }
    // Every pose until the footprint has moved `step_m` keeps the floor: the clearance falls by
    // at most the distance moved, and the offset grows by off_per_m of it. The footprint's
    // speed decays at least at the slower rate c, so it moves at most speed (1 − e^{−cΔt}) / c.
    const double step_m = (clearance - off_m - floor_m) / (1.0 + off_per_m);
    const double share = slower_decay * step_m / speed_mps;
    if (share >= 1.0) return true;  // the rest of the coast is shorter than the step
    t -= std::log1p(-share) / slower_decay;
    clearance_bound_m = clearance - step_m;
  }
  return false;  // grazing: the floor is approached without being settled
}

bool SafetyGuard::line_coast_is_safe(const RobotState& start, double floor_m, double clearance_bound_m,
                                     const LocalClearance& local) const {
  // Every coast within the stretch (separable model) moves the centre along the line of its
  // first velocity, at most coast_stretch × the predicted distance, with that velocity turned by
  // at most (1 − κ) of the heading change, and the heading changed by at most coast_stretch ×
  // the predicted change Φ. So a real pose at distance D along the line is within turn·D of the
  // line, and its footprint within R·Φ/2 of the footprint at the middle heading: the footprint
  // at D on the line with the middle heading, clear by the floor plus those, settles the coast.
  // Along a wall that is far less than closed_form_coast_is_safe's allowance for the stretch,
  // which it takes in any direction.
  const Twist2& v = start.twist;
  const Eigen::Vector2d velocity = Eigen::Rotation2Dd(start.pose.theta_rad) * Eigen::Vector2d(v.vx_mps, v.vy_mps);
  const double speed_mps = velocity.norm();
  const Eigen::Vector2d direction = speed_mps > 0.0 ? Eigen::Vector2d(velocity / speed_mps) : Eigen::Vector2d::Zero();
  const double heading_range_rad = params_.coast_stretch * std::abs(v.omega_radps) * yaw_coast_s_;
  const double heading_allowance_m = 0.5 * footprint_radius_m_ * heading_range_rad;
  const double turn_per_m = std::abs(1.0 - chassis_mass_share_) * heading_range_rad;
  const double length_m = params_.coast_stretch * speed_mps * linear_coast_s_;
  const double heading_rad = start.pose.theta_rad + std::copysign(0.5 * heading_range_rad, v.omega_radps);
  const auto pose_at = [&](double d_m) {
    return Pose2{start.pose.x_m + direction.x() * d_m, start.pose.y_m + direction.y() * d_m, heading_rad};
  };
  const double end_floor_m = floor_m + heading_allowance_m + turn_per_m * length_m;
  // The end first: a coast along a wall is most often settled there.
  const double end_clearance_m = local.clearance(pose_at(length_m));
  if (end_clearance_m < end_floor_m) return false;
  // The caller's bound is for the start's heading, R·Φ/2 from the middle one.
  double clearance_m = clearance_bound_m - heading_allowance_m;
  double d_m = 0.0;
  for (int sample = 0; sample < kMostCoastSamples; ++sample) {
    // Each pose from d on is within the rest of the line of its end (less a rounding allowance).
    if (end_clearance_m - (length_m - d_m) * (1.0 + 1e-12) - 1e-9 >= end_floor_m) return true;
    const double floor_here_m = floor_m + heading_allowance_m + turn_per_m * d_m;
    if (clearance_m - (length_m - d_m) < end_floor_m) clearance_m = local.clearance(pose_at(d_m));
    if (clearance_m < floor_here_m) return false;
    if (clearance_m - (length_m - d_m) >= end_floor_m) return true;
    // Until the footprint has moved `step`, the clearance falls by at most that and the floor
    // rises by turn_per_m of it.
    const double step_m = (clearance_m - floor_here_m) / (1.0 + turn_per_m);
    d_m += step_m;
    clearance_m -= step_m;
  }
  return false;  // grazing: no verdict
}

double SafetyGuard::end_clearance(const RobotState& start, const Eigen::Vector2d& velocity,
                                  const LocalClearance& local) const {
  const Pose2 end{start.pose.x_m + velocity.x() / linear_decay_per_s_,
                  start.pose.y_m + velocity.y() / linear_decay_per_s_,
                  start.pose.theta_rad + start.twist.omega_radps / yaw_decay_per_s_};
  return local.clearance(end);
}

bool SafetyGuard::middle_coast_is_safe(const RobotState& state, const WheelVector& commanded, FaultSet believed_failed,
                                       std::uint8_t may_fail, double period_s, double floor_m, double clearance_m,
                                       const LocalClearance& local) const {
  // One coast for every fault set at once: each wheel that may fail applies its torque or none,
  // so each differs by at most half its torque from applying half of it. That middle motion, with
  // the floor raised by how far any set's coast can end up from it: the twist differs by at most
  // Δξ (the half torques for a period), which coasts at most reach(Δξ) farther, plus the position
  // and heading gained meanwhile.
  const int steps = std::max(1, static_cast<int>(std::ceil(period_s / model_->max_stable_step_s())));
  const double h = period_s / steps;
  WheelVector half_Nm = WheelVector::Zero();
  WheelVector share = WheelVector::Ones();
  for (int w = 0; w < 4; ++w) {
    if (((may_fail >> w) & 1u) == 0) continue;
    half_Nm[w] = 0.5 * std::min(std::abs(commanded[w]), model_->parameters().max_wheel_torque_Nm);
    share[w] = 0.5;
  }
  RobotState next = state;
  for (int k = 0; k < steps; ++k) {
    const WheelVector applied = applied_torques(*model_, commanded, next.twist, believed_failed);
    next = integrate_rk4(*model_, next, applied.cwiseProduct(share), h);
  }
  const Eigen::Vector3d change = period_s * (twist_change_per_torque_ * half_Nm);
  const Twist2 delta{change.x(), change.y(), change.z()};
  const double speed = planar_norm(next.twist.vx_mps, next.twist.vy_mps);
  const double spread_m =
      coast_reach_m(delta) +
      0.5 * period_s * (planar_norm(delta.vx_mps, delta.vy_mps) + footprint_radius_m_ * delta.omega_radps) +
      speed / linear_decay_per_s_ * (delta.omega_radps / yaw_decay_per_s_ + period_s * delta.omega_radps);
  return coast_is_safe(next, floor_m + spread_m, clearance_m - footprint_displacement_m(state.pose, next.pose), local);
}

double SafetyGuard::coast_floor_m(double clearance_m) const {
  // Inside the margin (a drift, a wrong model) moving away is still allowed; 1 % of the
  // clearance is left for the prediction's own error.
  return std::min(params_.margin_m, 0.99 * clearance_m);
}

double SafetyGuard::unreported_floor_m(double clearance_m) const {
  // Near a wall every command has a component that some single wheel failure turns towards it:
  // the margin for those sets too would leave a robot that drifted there no way out. Within
  // twice the margin they keep half the margin instead, a fixed floor (half the clearance each
  // period could creep to contact), and closer than that no less than the believed set.
  const double margin_m = params_.margin_m;
  return std::min({margin_m, std::max(0.5 * margin_m, clearance_m - margin_m), 0.99 * clearance_m});
}

bool SafetyGuard::command_is_safe(const RobotState& state, const WheelVector& commanded, FaultSet believed_failed,
                                  double period_s, double clearance_m) const {
  const double reach_m = command_reach_m(state, commanded, period_s);
  if (clear_for_reach(state, reach_m, coast_floor_m(clearance_m), clearance_m)) return true;
  return command_is_safe_near(state, commanded, believed_failed, period_s, clearance_m, near(state, reach_m));
}

bool SafetyGuard::command_is_safe_near(const RobotState& state, const WheelVector& commanded, FaultSet believed_failed,
                                       double period_s, double clearance_m, const LocalClearance& local) const {
  const int steps = std::max(1, static_cast<int>(std::ceil(period_s / model_->max_stable_step_s())));
  const double h = period_s / steps;
  const double floor = coast_floor_m(clearance_m);
  // The wheels may have failed beyond what the controller believes (the FDI has not reported
  // them yet, or never will): the command is safe only if it is for every such set. A wheel
  // commanded no torque fails the same either way, so only the others are tried.
  std::uint8_t may_fail = 0;
  for (int w = 0; w < 4; ++w) {
    if (!believed_failed.failed(w + 1) && commanded[w] != 0.0) may_fail |= static_cast<std::uint8_t>(1u << w);
  }
  if (separable_ && may_fail != 0 &&
      middle_coast_is_safe(state, commanded, believed_failed, may_fail, period_s, floor, clearance_m, local)) {
    return true;
  }
  // Every subset of may_fail, the believed set first: an unsafe command is most often unsafe with
  // the wheels the controller drives, and one unsafe set settles it.
  std::uint8_t extra = 0;
  do {
    const FaultSet failed = FaultSet::from_mask(static_cast<std::uint8_t>(believed_failed.mask() | extra));
    RobotState next = state;
    for (int k = 0; k < steps; ++k) {
      next = integrate_rk4(*model_, next, applied_torques(*model_, commanded, next.twist, failed), h);
    }
    const double set_floor = extra == 0 ? floor : unreported_floor_m(clearance_m);
    if (!coast_is_safe(next, set_floor, clearance_m - footprint_displacement_m(state.pose, next.pose), local)) {
      return false;
    }
    extra = static_cast<std::uint8_t>((extra - may_fail) & may_fail);
  } while (extra != 0);
  return true;
}

GuardedCommand SafetyGuard::guard(const RobotState& state, const WheelVector& commanded, FaultSet believed_failed,
                                  double period_s, double clearance_m) const {
  GuardedCommand out;
  out.torques_Nm = commanded;
  if (!params_.enabled) return out;
  std::optional<LocalClearance> local;  // gathered once, for the command's reach (its halvings reach less)
  for (int halving = 0; halving <= params_.halvings; ++halving, out.torques_Nm *= 0.5) {
    const double reach_m = command_reach_m(state, out.torques_Nm, period_s);
    bool safe = clear_for_reach(state, reach_m, coast_floor_m(clearance_m), clearance_m);
    if (!safe) {
      if (!local) local.emplace(near(state, reach_m));
      safe = command_is_safe_near(state, out.torques_Nm, believed_failed, period_s, clearance_m, *local);
    }
    if (safe) {
      out.cut = halving > 0;
      return out;
    }
  }
  out.torques_Nm.setZero();
  out.cut = true;
  out.withheld = true;
  return out;
}

}  // namespace faultnav
