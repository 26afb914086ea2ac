#include "passages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "faultnav/collision/local_clearance.hpp"

#include "pivot_motion.hpp"

namespace faultnav::detail {

namespace {

// The world's clearances near one spot, where a line search asks hundreds: from the parts
// gathered there in a world of many parts (the same numbers, LocalClearance), else the world's.
class SpotClearance {
 public:
  // The world's own, for a query or two.
  explicit SpotClearance(const CollisionWorld& world) : world_(world) {}
  // Every pose asked has its pivot within `reach_m` of `spot`.
  SpotClearance(const CollisionWorld& world, const DriveKinematics& k, const Eigen::Vector2d& spot, double reach_m)
      : world_(world) {
    if (world.ground_polygon_count() >= kLocalClearanceParts) {
      local_.emplace(world, spot, reach_m + k.pivot_m.norm() + 1.5 * world.footprint().circumradius_m());
    }
  }
  // min(clearance, cap_m)
  [[nodiscard]] double operator()(const Pose2& pose, double cap_m) const {
    return local_ ? local_->clearance(pose, cap_m) : std::min(world_.clearance(pose), cap_m);
  }

 private:
  const CollisionWorld& world_;
  std::optional<LocalClearance> local_;
};

// How far from the spot a passage's line search asks: the coarse search's ±0.5 m offsets and
// ±0.4 m along, then the fine one's ±0.1 m and ±0.4 m around the coarse best.
constexpr double kPassageSearchReach_m = 1.1;
// best_line_clearance's: ±0.1 m offsets and ±0.4 m along.
constexpr double kPointSearchReach_m = 0.45;

// The most clearance the footprint keeps at `q` with its drive axis along `direction`, up to
// `cap_m` (min(that, cap_m): a line search needs no more than the least it has found).
double aligned_clearance(const SpotClearance& clearance, const DriveKinematics& k, const Eigen::Vector2d& q,
                         double direction, double cap_m = std::numeric_limits<double>::infinity()) {
  double best = 0.0;
  for (const double sign : {1.0, -1.0}) {
    if (!k.reversible && sign != k.preferred_sign) continue;
    best = std::max(
        best, clearance(pose_with_point_at(q, wrap_angle(direction - k.drive_angle_rad(sign)), k.pivot_m), cap_m));
    if (best >= cap_m) break;
  }
  return best;
}

double aligned_clearance(const CollisionWorld& world, const DriveKinematics& k, const Eigen::Vector2d& q,
                         double direction) {
  return aligned_clearance(SpotClearance(world), k, q, direction);
}

struct BestLine {
  double clearance_m = -1.0;
  Eigen::Vector2d point;
  double direction_rad;
};

// Lines within ±4 turn steps and ±5 offset steps of (centre, direction), each judged by its
// least clearance over ±0.4 m (the line, not the point: a spot next to a door must find the
// line through it); `best` keeps the best so far.
void search_lines(const SpotClearance& clearance, const DriveKinematics& k, const Eigen::Vector2d& centre,
                  double direction, double turn_step_rad, double offset_step_m, BestLine& best) {
  constexpr int kTurnSteps = 4;
  constexpr int kOffsetSteps = 5;
  for (int turn = -kTurnSteps; turn <= kTurnSteps; ++turn) {
    const double d = direction + turn * turn_step_rad;
    const Eigen::Vector2d normal(-std::sin(d), std::cos(d));
    const Eigen::Vector2d along(std::cos(d), std::sin(d));
    for (int offset = -kOffsetSteps; offset <= kOffsetSteps; ++offset) {
      const Eigen::Vector2d q = centre + offset * offset_step_m * normal;
      double v = std::numeric_limits<double>::infinity();
      for (int t = -2; t <= 2 && v > best.clearance_m; ++t) {
        v = std::min(v, aligned_clearance(clearance, k, q + 0.2 * t * along, d, v));
      }
      if (v > best.clearance_m) best = {v, q, d};
    }
  }
}

}  // namespace

PassageFinder::PassageFinder(const CollisionWorld& world, const DriveKinematics& k, const std::vector<Pose2>& guide,
                             const PassageParameters& parameters)
    : world_(world), k_(k), parameters_(parameters) {
  for (std::size_t i = 1; i < guide.size(); ++i) {
    const Eigen::Vector2d a(guide[i - 1].x_m, guide[i - 1].y_m);
    const Eigen::Vector2d b(guide[i].x_m, guide[i].y_m);
    const double length = (b - a).norm();
    if (length < 1e-6) continue;
    const double route_direction = std::atan2(b.y() - a.y(), b.x() - a.x());
    for (double s = 0.0; s < length; s += parameters.spacing_m) {
      const Eigen::Vector2d c = a + (b - a) * (s / length);
      spots_.push_back({c, route_direction, aligned_clearance(world, k, c, route_direction)});
    }
  }
}

void PassageFinder::search(Spot& spot) const {
  constexpr double kDegree_rad = std::numbers::pi / 180.0;
  // A coarse search (±20°, ±0.5 m), then a fine one around its best (±4°, ±0.1 m).
  BestLine best{-1.0, spot.centre, spot.direction_rad};
  const SpotClearance clearance(world_, k_, spot.centre, kPassageSearchReach_m);
  search_lines(clearance, k_, spot.centre, spot.direction_rad, 5.0 * kDegree_rad, 0.1, best);
  const Eigen::Vector2d coarse_point = best.point;
  search_lines(clearance, k_, coarse_point, best.direction_rad, 1.0 * kDegree_rad, 0.02, best);
  spot.searched = true;
  spot.line_clearance_m = best.clearance_m;
  spot.line_point = best.point;
  spot.line_direction_rad = best.direction_rad;
}

Passages PassageFinder::at(double margin_m) {
  const double turn_radius = turn_radius_m(world_.footprint(), k_.pivot_m);
  Passages out;
  for (Spot& spot : spots_) {
    if (spot.aligned_clearance_m >= margin_m + parameters_.room_m) continue;
    if (!spot.searched) search(spot);
    if (spot.line_clearance_m < out.bottleneck_m) {
      out.bottleneck_m = spot.line_clearance_m;
      out.bottleneck_point = spot.line_point;
    }
    if (spot.line_clearance_m < margin_m) continue;
    const Eigen::Vector2d along(std::cos(spot.line_direction_rad), std::sin(spot.line_direction_rad));
    // Also where the robot has room to turn onto the line: its footprint's farthest corner
    // from the pivot (1.18 m for S3/S4, whose pivot is off centre) plus some.
    for (const double t : {-1.0, 0.0, 1.0}) out.seeds.push_back(spot.line_point + t * along);
    for (const double t : {turn_radius + 0.3, turn_radius + 1.0}) {
      out.seeds.push_back(spot.line_point + t * along);
      out.seeds.push_back(spot.line_point - t * along);
    }
  }
  return out;
}

Passages find_passages(const CollisionWorld& world, const DriveKinematics& k, const std::vector<Pose2>& guide,
                       double margin_m, const PassageParameters& parameters) {
  return PassageFinder(world, k, guide, parameters).at(margin_m);
}

double best_line_clearance(const CollisionWorld& world, const DriveKinematics& k, const Eigen::Vector2d& point) {
  constexpr double kDegree_rad = std::numbers::pi / 180.0;
  BestLine best{-1.0, point, 0.0};
  // Each search covers ±8° of its direction in 2° steps: 20 of them, 9° apart, the half turn
  // (the other half where the robot may only drive one way).
  const int searches = k.reversible ? 20 : 40;
  const SpotClearance clearance(world, k, point, kPointSearchReach_m);
  for (int i = 0; i < searches; ++i) {
    search_lines(clearance, k, point, i * 9.0 * kDegree_rad, 2.0 * kDegree_rad, 0.02, best);
  }
  return best.clearance_m;
}

}  // namespace faultnav::detail
