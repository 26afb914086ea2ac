#pragma once
// The route follower's motions, as the route planner checks them: turn about the pivot, then
// drive the pivot straight with the drive axis along the way (DriveKinematics).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/local_clearance.hpp"
#include "faultnav/robot/drive_kinematics.hpp"

namespace faultnav::detail {

// Turns are checked in chords of at most this.
inline constexpr double kTurnChord_rad = 0.1;

[[nodiscard]] int turn_chords(double turn_rad);

// The exact checks of motions that all stay near one place (a turn on the spot, a lattice node's
// turns and steps). In a world of many parts the parts near it are gathered at the first check
// and scanned by every other; the verdicts are check_motion's on the world.
class PlaceChecks {
 public:
  // Every motion checked keeps the footprint's centre within `reach_m` of `centre_m`; with
  // `worth_gathering` false (a motion or two of a few steps) each check asks the world.
  PlaceChecks(const CollisionWorld& world, const Eigen::Vector2d& centre_m, double reach_m,
              bool worth_gathering = true);
  // With parts gathered elsewhere for every motion checked here (PlaceGathers).
  PlaceChecks(const CollisionWorld& world, const LocalClearance& gathered);
  // It may point into itself (the parts it gathered).
  PlaceChecks(const PlaceChecks&) = delete;
  PlaceChecks& operator=(const PlaceChecks&) = delete;
  [[nodiscard]] MotionCheck check(const Pose2& a, const Pose2& b, double min_clearance_m);
  [[nodiscard]] const CollisionWorld& world() const { return world_; }

 private:
  [[nodiscard]] double clearance(const Pose2& pose, double cap_m);

  const CollisionWorld& world_;
  Eigen::Vector2d centre_m_;
  double radius_m_;
  bool scan_;
  std::optional<LocalClearance> owned_;
  const LocalClearance* local_ = nullptr;  // owned_'s, or the one given
  // The last poses asked: a chord starts where the one before ended, and a node's steps start
  // where its turns end.
  struct Seen {
    Pose2 pose;
    double clearance_m = 0.0;
    double cap_m = 0.0;
  };
  std::array<Seen, 4> recent_{};
  std::size_t recent_count_ = 0;
  std::size_t recent_next_ = 0;
};

// Parts gathered once per square cell of the plane, for the PlaceChecks of every place in it
// (a search's nodes): the search visits each cell many times. Nothing where the world has too
// few parts for a gathering to pay off.
class PlaceGathers {
 public:
  // Every motion checked keeps the footprint's centre within `reach_m` of its place.
  PlaceGathers(const CollisionWorld& world, double reach_m, double cell_m);
  [[nodiscard]] const LocalClearance* near(const Eigen::Vector2d& place_m);

 private:
  const CollisionWorld& world_;
  double cell_m_;
  double radius_m_;
  bool scan_;
  std::unordered_map<std::uint64_t, LocalClearance> cells_;
};

// Turning about a body point: the pose sequence, checked chord by chord. A chord of angle δ
// strays at most |p| δ²/8 from the arc, which the margin absorbs.
[[nodiscard]] bool turn_is_clear(const CollisionWorld& world, const Eigen::Vector2d& pivot_world,
                                 const Eigen::Vector2d& pivot_body, double from_rad, double to_rad, double margin_m);
// The same, with the checks of a place the turn stays in.
[[nodiscard]] bool turn_is_clear(PlaceChecks& checks, const Eigen::Vector2d& pivot_world,
                                 const Eigen::Vector2d& pivot_body, double from_rad, double to_rad, double margin_m);

// Driving the pivot straight from `from` to `to` facing `heading_rad` first: the turn there,
// then the straight drive. Returns the heading it drives with, or nothing when not clear.
[[nodiscard]] std::optional<double> drive_is_clear(const CollisionWorld& world, const DriveKinematics& k,
                                                   const Eigen::Vector2d& from, double heading_rad,
                                                   const Eigen::Vector2d& to, double margin_m);

// What is known of a node's turns about its pivot at one margin, per side (left, right): how
// many whole chords (0.05 rad each, from its heading) are clear, and the first one found
// blocked. A tree's node is extended many times, each time with another turn, and every turn to
// one side passes over the same chords.
struct TurnMemo {
  std::array<int, 2> clear_chords{0, 0};
  std::array<int, 2> blocked_chord{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
};

// The footprint's farthest corner from a body point: the radius it sweeps turning about it.
[[nodiscard]] double turn_radius_m(const Footprint& footprint, const Eigen::Vector2d& pivot_body);

// A pivot position with the heading the robot arrives there with; `parent` indexes the node
// it came from (-1: none), in a tree or a search.
struct PivotNode {
  Eigen::Vector2d pivot;
  double heading_rad;
  int parent;
};

// The motions of one robot towards one goal at one margin, on which the pivot tree, the
// smoothers and the shuffle search agree. The world must outlive it.
class PivotMotion {
 public:
  PivotMotion(const CollisionWorld& world, const DriveKinematics& kinematics, const Eigen::Vector2d& goal,
              double tolerance_m, double margin_m)
      : world_(world), k_(kinematics), goal_(goal), tolerance_m_(tolerance_m), margin_m_(margin_m) {}

  // The heading the robot drives `from` → `to` with, or nothing where that is not clear.
  [[nodiscard]] std::optional<double> clear(const PivotNode& from, const Eigen::Vector2d& to) const {
    return drive_is_clear(world_, k_, from.pivot, from.heading_rad, to, margin_m_);
  }
  // The same, with the node's turns checked through its memo.
  [[nodiscard]] std::optional<double> clear(const PivotNode& from, const Eigen::Vector2d& to, TurnMemo& memo) const;
  // Whether the centre is within the tolerance of the goal.
  [[nodiscard]] bool at_goal(const Eigen::Vector2d& pivot, double heading_rad) const;
  // Where the pivot must stop, driving from `from`, for the centre to be at the goal.
  [[nodiscard]] Eigen::Vector2d goal_pivot_from(const PivotNode& from) const;
  // The poses of the nodes.
  [[nodiscard]] std::vector<Pose2> poses(const std::vector<PivotNode>& nodes) const;

  [[nodiscard]] const CollisionWorld& world() const { return world_; }
  [[nodiscard]] const DriveKinematics& kinematics() const { return k_; }
  [[nodiscard]] const Eigen::Vector2d& goal() const { return goal_; }
  [[nodiscard]] double tolerance_m() const { return tolerance_m_; }
  [[nodiscard]] double margin_m() const { return margin_m_; }

 private:
  const CollisionWorld& world_;
  DriveKinematics k_;
  Eigen::Vector2d goal_;
  double tolerance_m_;
  double margin_m_;
};

}  // namespace faultnav::detail
