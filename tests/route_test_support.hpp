#pragma once
// Hand-drawn worlds of axis-aligned boxes for route/'s tests, and an independent footprint check
// for them: exact rectangle-to-rectangle distance (separating axes, then vertex-to-edge
// distances), no FCL, no clearance grid.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/robot/drive_kinematics.hpp"

namespace faultnav::test {

struct Box {
  double x_min, y_min, x_max, y_max;
};

struct BoxWorld {
  Bounds2 bounds;
  std::vector<Box> boxes;
  Footprint footprint;

  [[nodiscard]] CollisionWorld world() const {
    std::vector<Obstacle> obstacles;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const Box& b = boxes[i];
      obstacles.push_back({"box" + std::to_string(i),
                           BoxObstacle{0.5 * (b.x_min + b.x_max), 0.5 * (b.y_min + b.y_max), b.x_max - b.x_min,
                                       b.y_max - b.y_min, 0.0, 0.0, 1.0}});
    }
    return CollisionWorld(bounds, std::move(obstacles), footprint);
  }

  [[nodiscard]] std::array<Eigen::Vector2d, 4> corners(const Pose2& p) const {
    const Eigen::Vector2d c(p.x_m, p.y_m);
    const Eigen::Vector2d u(std::cos(p.theta_rad), std::sin(p.theta_rad));
    const Eigen::Vector2d v(-u.y(), u.x());
    const double a = 0.5 * footprint.length_m;
    const double b = 0.5 * footprint.width_m;
    return {c + a * u + b * v, c - a * u + b * v, c - a * u - b * v, c + a * u - b * v};
  }

  // Distance from the footprint at `p` to the nearest box or the boundary; 0 on contact.
  [[nodiscard]] double clearance(const Pose2& p) const {
    const auto robot = corners(p);
    double least = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& q : robot) {
      least = std::min({least, q.x() - bounds.x_min_m, bounds.x_max_m - q.x(), q.y() - bounds.y_min_m,
                        bounds.y_max_m - q.y()});
    }
    for (const Box& b : boxes) {
      const std::array<Eigen::Vector2d, 4> box{Eigen::Vector2d(b.x_min, b.y_min), Eigen::Vector2d(b.x_max, b.y_min),
                                               Eigen::Vector2d(b.x_max, b.y_max), Eigen::Vector2d(b.x_min, b.y_max)};
      least = std::min(least, distance(robot, box));
    }
    return std::max(0.0, least);
  }

  // The least clearance over a motion from a to b (centre and heading interpolated), sampled
  // so that no footprint point moves more than 5 mm between samples.
  [[nodiscard]] double motion_clearance(const Pose2& a, const Pose2& b) const {
    const double turn = std::remainder(b.theta_rad - a.theta_rad, 2.0 * M_PI);
    const double sweep = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) + footprint.circumradius_m() * std::abs(turn);
    const int steps = std::max(1, static_cast<int>(std::ceil(sweep / 0.005)));
    double least = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      least = std::min(least, clearance({a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m), a.theta_rad + t * turn}));
    }
    return least;
  }

  // The least clearance while the robot, at `from`, turns about its pivot to the heading that
  // drives the pivot along to `to`'s pivot, then drives there (as a route follower does).
  [[nodiscard]] double route_step_clearance(const DriveKinematics& k, const Pose2& from, const Pose2& to) const {
    const Eigen::Vector2d p0 = world_point(from, k.pivot_m);
    const Eigen::Vector2d p1 = world_point(to, k.pivot_m);
    const double turn = std::remainder(to.theta_rad - from.theta_rad, 2.0 * M_PI);
    const int turn_steps = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / 0.005)));
    double least = std::numeric_limits<double>::infinity();
    for (int s = 0; s <= turn_steps; ++s) {
      least = std::min(least, clearance(pose_with_point_at(p0, from.theta_rad + turn * s / turn_steps, k.pivot_m)));
    }
    return std::min(least, motion_clearance(pose_with_point_at(p0, to.theta_rad, k.pivot_m),
                                            pose_with_point_at(p1, to.theta_rad, k.pivot_m)));
  }

 private:
  template <std::size_t N, std::size_t M>
  static bool separated(const std::array<Eigen::Vector2d, N>& a, const std::array<Eigen::Vector2d, M>& b) {
    for (std::size_t i = 0; i < N; ++i) {
      const Eigen::Vector2d e = a[(i + 1) % N] - a[i];
      const Eigen::Vector2d n(-e.y(), e.x());
      double a_min = std::numeric_limits<double>::infinity(), a_max = -a_min, b_min = a_min, b_max = -a_min;
      for (const auto& p : a) a_min = std::min(a_min, n.dot(p)), a_max = std::max(a_max, n.dot(p));
      for (const auto& p : b) b_min = std::min(b_min, n.dot(p)), b_max = std::max(b_max, n.dot(p));
      if (a_max < b_min || b_max < a_min) return true;
    }
    return false;
  }
  static double point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * ab)).norm();
  }
  static double distance(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
    if (!separated(a, b) && !separated(b, a)) return 0.0;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < 4; ++i) {
      for (const auto& p : b) least = std::min(least, point_segment(p, a[i], a[(i + 1) % 4]));
      for (const auto& p : a) least = std::min(least, point_segment(p, b[i], b[(i + 1) % 4]));
    }
    return least;
  }
};

// A 12 x 8 m room with the omniRob's footprint and between boxes.first and boxes.second boxes,
// their lower left corners' x in `x`, y in [0, 7], their sizes in `width` and `height`.
template <typename Random>
BoxWorld random_box_world(Random& random, std::pair<int, int> boxes, std::pair<double, double> x,
                          std::pair<double, double> width, std::pair<double, double> height) {
  BoxWorld w{Bounds2{0.0, 0.0, 12.0, 8.0}, {}, Footprint{1.2, 0.7}};
  const int count = random.integer(boxes.first, boxes.second);
  for (int i = 0; i < count; ++i) {
    const double x0 = random.uniform(x.first, x.second);
    const double y0 = random.uniform(0.0, 7.0);
    w.boxes.push_back(
        {x0, y0, x0 + random.uniform(width.first, width.second), y0 + random.uniform(height.first, height.second)});
  }
  return w;
}

// The omniRob's footprint and the drive kinematics of its fault sets, written out (the route
// tests need no dynamics): S1 drives along body x turning on the spot; S3-like drives along
// body y turning about a point `offset_m` off centre along body x, one way only.
inline DriveKinematics drive_along_x() { return {}; }
inline DriveKinematics drive_along_y_about(double offset_m) {
  DriveKinematics k;
  k.drive_axis = Eigen::Vector2d::UnitY();
  k.pivot_m = Eigen::Vector2d(offset_m, 0.0);
  return k;
}

}  // namespace faultnav::test
