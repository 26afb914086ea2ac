#include "pivot_motion.hpp"

#include <algorithm>
#include <cmath>

namespace faultnav::detail {

int turn_chords(double turn_rad) {
  return std::max(1, static_cast<int>(std::ceil(std::abs(turn_rad) / kTurnChord_rad)));
}

PlaceChecks::PlaceChecks(const CollisionWorld& world, const Eigen::Vector2d& centre_m, double reach_m,
                         bool worth_gathering)
    : world_(world),
      centre_m_(centre_m),
      // Parts up to half a circumradius from the footprint anywhere in reach are gathered.
      radius_m_(reach_m + 1.5 * world.footprint().circumradius_m()),
      scan_(worth_gathering && world.ground_polygon_count() >= kLocalClearanceParts) {}

PlaceChecks::PlaceChecks(const CollisionWorld& world, const LocalClearance& gathered)
    : world_(world), centre_m_(Eigen::Vector2d::Zero()), radius_m_(0.0), scan_(true), local_(&gathered) {}

MotionCheck PlaceChecks::check(const Pose2& a, const Pose2& b, double min_clearance_m) {
  if (!scan_) return check_motion(world_, a, b, min_clearance_m);
  if (local_ == nullptr) local_ = &owned_.emplace(world_, centre_m_, radius_m_);
  return check_motion_with(world_, a, b, min_clearance_m,
                           [this](const Pose2& pose, double cap_m) { return clearance(pose, cap_m); });
}

double PlaceChecks::clearance(const Pose2& pose, double cap_m) {
  for (std::size_t i = 0; i < recent_count_; ++i) {
    const auto& [seen, clearance_m, seen_cap_m] = recent_[i];
    // A clearance found below its cap is exact; one at its cap is known only up to it.
    if (seen.x_m == pose.x_m && seen.y_m == pose.y_m && seen.theta_rad == pose.theta_rad &&
        (clearance_m < seen_cap_m || cap_m <= seen_cap_m)) {
      return std::min(clearance_m, cap_m);
    }
  }
  const double clearance_m = local_->clearance(pose, cap_m);
  recent_[recent_next_] = {pose, clearance_m, cap_m};
  recent_next_ = (recent_next_ + 1) % recent_.size();
  recent_count_ = std::min(recent_count_ + 1, recent_.size());
  return clearance_m;
}

PlaceGathers::PlaceGathers(const CollisionWorld& world, double reach_m, double cell_m)
    : world_(world),
      cell_m_(cell_m),
      // As PlaceChecks gathers for any place in the cell: from the cell's middle, half its
      // diagonal farther.
      radius_m_(reach_m + 1.5 * world.footprint().circumradius_m() + std::sqrt(0.5) * cell_m),
      scan_(world.ground_polygon_count() >= kLocalClearanceParts) {}

const LocalClearance* PlaceGathers::near(const Eigen::Vector2d& place_m) {
  if (!scan_) return nullptr;
  const auto column = static_cast<std::int64_t>(std::floor(place_m.x() / cell_m_));
  const auto row = static_cast<std::int64_t>(std::floor(place_m.y() / cell_m_));
  const std::uint64_t key = (static_cast<std::uint64_t>(column) << 32) ^ static_cast<std::uint64_t>(row & 0xFFFFFFFF);
  auto it = cells_.find(key);
  if (it == cells_.end()) {
    const Eigen::Vector2d middle((static_cast<double>(column) + 0.5) * cell_m_,
                                 (static_cast<double>(row) + 0.5) * cell_m_);
    it = cells_.try_emplace(key, world_, middle, radius_m_).first;
  }
  return &it->second;
}

bool turn_is_clear(PlaceChecks& checks, const Eigen::Vector2d& pivot_world, const Eigen::Vector2d& pivot_body,
                   double from_rad, double to_rad, double margin_m) {
  const double turn = wrap_angle(to_rad - from_rad);
  const int chords = turn_chords(turn);
  const double delta = turn / chords;
  const double sagitta = pivot_body.norm() * delta * delta / 8.0;
  Pose2 previous = pose_with_point_at(pivot_world, from_rad, pivot_body);
  for (int k = 1; k <= chords; ++k) {
    const Pose2 next = pose_with_point_at(pivot_world, from_rad + k * delta, pivot_body);
    if (!checks.check(previous, next, margin_m + sagitta).free) return false;
    previous = next;
  }
  return true;
}

bool turn_is_clear(const CollisionWorld& world, const Eigen::Vector2d& pivot_world, const Eigen::Vector2d& pivot_body,
                   double from_rad, double to_rad, double margin_m) {
  // One chord takes a few steps: gathering would cost more than it saves.
  const bool worth_gathering = turn_chords(wrap_angle(to_rad - from_rad)) > 1;
  PlaceChecks checks(world, pivot_world, pivot_body.norm(), worth_gathering);
  return turn_is_clear(checks, pivot_world, pivot_body, from_rad, to_rad, margin_m);
}

std::optional<double> drive_is_clear(const CollisionWorld& world, const DriveKinematics& k, const Eigen::Vector2d& from,
                                     double heading_rad, const Eigen::Vector2d& to, double margin_m) {
  const SegmentDrive drive = segment_drive(k, heading_rad, from, to);
  if (!turn_is_clear(world, from, k.pivot_m, heading_rad, drive.heading_rad, margin_m)) return std::nullopt;
  if (!check_motion(world, pose_with_point_at(from, drive.heading_rad, k.pivot_m),
                    pose_with_point_at(to, drive.heading_rad, k.pivot_m), margin_m)
           .free) {
    return std::nullopt;
  }
  return drive.heading_rad;
}

namespace {

// The whole chords a node's turns share (under kTurnChord_rad, so each is one chord).
constexpr double kMemoChord_rad = 0.05;

// Whether turning by `turn_rad` from `from.heading_rad` is clear: its whole chords, at multiples
// of kMemoChord_rad from the heading, as `memo` knows them or checked and recorded, then the
// rest of the turn as one chord. Every turn of the node to one side passes its whole chords.
bool memo_turn_is_clear(const CollisionWorld& world, const DriveKinematics& k, const PivotNode& from, double turn_rad,
                        double margin_m, TurnMemo& memo) {
  const std::size_t side = turn_rad >= 0.0 ? 0 : 1;
  const double direction = turn_rad >= 0.0 ? 1.0 : -1.0;
  const double turn = std::abs(turn_rad);
  // A turn a rounding short of a whole chord counts the chord whole.
  const int whole = static_cast<int>(std::floor(turn / kMemoChord_rad + 1e-9));
  if (whole >= memo.blocked_chord[side]) return false;
  const double rest = turn - whole * kMemoChord_rad;
  const int to_check = std::max(0, whole - memo.clear_chords[side]) + (rest > 1e-9 ? 1 : 0);
  if (to_check == 0) return true;
  PlaceChecks checks(world, from.pivot, k.pivot_m.norm(), to_check > 1);
  const auto chord_is_clear = [&](double from_turn, double to_turn) {
    return turn_is_clear(checks, from.pivot, k.pivot_m, from.heading_rad + direction * from_turn,
                         from.heading_rad + direction * to_turn, margin_m);
  };
  for (int chord = memo.clear_chords[side] + 1; chord <= whole; ++chord) {
    if (!chord_is_clear((chord - 1) * kMemoChord_rad, chord * kMemoChord_rad)) {
      memo.blocked_chord[side] = chord;
      return false;
    }
    memo.clear_chords[side] = chord;
  }
  return rest <= 1e-9 || chord_is_clear(whole * kMemoChord_rad, turn);
}

}  // namespace

std::optional<double> PivotMotion::clear(const PivotNode& from, const Eigen::Vector2d& to, TurnMemo& memo) const {
  const SegmentDrive drive = segment_drive(k_, from.heading_rad, from.pivot, to);
  const double turn = wrap_angle(drive.heading_rad - from.heading_rad);
  if (!memo_turn_is_clear(world_, k_, from, turn, margin_m_, memo)) return std::nullopt;
  if (!check_motion(world_, pose_with_point_at(from.pivot, drive.heading_rad, k_.pivot_m),
                    pose_with_point_at(to, drive.heading_rad, k_.pivot_m), margin_m_)
           .free) {
    return std::nullopt;
  }
  return drive.heading_rad;
}

double turn_radius_m(const Footprint& footprint, const Eigen::Vector2d& pivot_body) {
  const double x = 0.5 * footprint.length_m;
  const double y = 0.5 * footprint.width_m;
  double radius = 0.0;
  for (const Eigen::Vector2d& corner :
       {Eigen::Vector2d(x, y), Eigen::Vector2d(-x, y), Eigen::Vector2d(-x, -y), Eigen::Vector2d(x, -y)}) {
    radius = std::max(radius, (corner - pivot_body).norm());
  }
  return radius;
}

bool PivotMotion::at_goal(const Eigen::Vector2d& pivot, double heading_rad) const {
  const Pose2 p = pose_with_point_at(pivot, heading_rad, k_.pivot_m);
  return std::hypot(p.x_m - goal_.x(), p.y_m - goal_.y()) <= tolerance_m_;
}

// Where the pivot must stop depends on the heading it arrives with, which depends on where it
// stops: a few fixed-point steps settle it.
Eigen::Vector2d PivotMotion::goal_pivot_from(const PivotNode& from) const {
  constexpr int kFixedPointSteps = 5;
  Eigen::Vector2d target = goal_;
  for (int it = 0; it < kFixedPointSteps; ++it) {
    const double heading = segment_drive(k_, from.heading_rad, from.pivot, target).heading_rad;
    target = goal_ + world_point({0.0, 0.0, heading}, k_.pivot_m);
  }
  return target;
}

std::vector<Pose2> PivotMotion::poses(const std::vector<PivotNode>& nodes) const {
  std::vector<Pose2> route;
  route.reserve(nodes.size());
  for (const PivotNode& n : nodes) route.push_back(pose_with_point_at(n.pivot, n.heading_rad, k_.pivot_m));
  return route;
}

}  // namespace faultnav::detail
