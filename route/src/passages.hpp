#pragma once
// Where a drivable route must thread through.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/robot/drive_kinematics.hpp"
#include "faultnav/route/route_parameters.hpp"

namespace faultnav::detail {

// Along a route that may take any heading (the guide route), the tight spots — where the robot
// driving along it would keep less than `margin_m` + PassageParameters::room_m — are searched
// for the line (direction within ±20°, offset within ±0.5 m, then refined to 1° and 2 cm) that
// keeps the most clearance over ±0.4 m of its length. Points on that line before, in and after
// the spot, up to where the robot can turn onto it, make samples for the pivot tree; the
// smallest such clearance is the bottleneck, which tells which margin is worth trying at all.
struct Passages {
  std::vector<Eigen::Vector2d> seeds;
  double bottleneck_m = std::numeric_limits<double>::infinity();
  // Where the bottleneck is (the point on its best line), when there is one.
  Eigen::Vector2d bottleneck_point = Eigen::Vector2d::Zero();
};

[[nodiscard]] Passages find_passages(const CollisionWorld& world, const DriveKinematics& k,
                                     const std::vector<Pose2>& guide, double margin_m,
                                     const PassageParameters& parameters);

// find_passages for one guide route at every margin the route planner tries: each spot's line is
// searched once (it does not depend on the margin; a smaller margin asks of fewer spots). The
// world must outlive it.
class PassageFinder {
 public:
  PassageFinder(const CollisionWorld& world, const DriveKinematics& k, const std::vector<Pose2>& guide,
                const PassageParameters& parameters);
  [[nodiscard]] Passages at(double margin_m);

 private:
  // A spot probed on the guide route, and the best line through it once searched.
  struct Spot {
    Eigen::Vector2d centre;
    double direction_rad;
    double aligned_clearance_m;  // driving straight along the guide there
    bool searched = false;
    double line_clearance_m = -1.0;
    Eigen::Vector2d line_point = Eigen::Vector2d::Zero();
    double line_direction_rad = 0.0;
  };

  void search(Spot& spot) const;

  const CollisionWorld& world_;
  DriveKinematics k_;
  PassageParameters parameters_;
  std::vector<Spot> spots_;
};

// The most clearance the footprint keeps over ±0.4 m of any line through `point` (within
// ±0.1 m of it), driving along it with its drive axis: what a passage there leaves the robot.
[[nodiscard]] double best_line_clearance(const CollisionWorld& world, const DriveKinematics& k,
                                         const Eigen::Vector2d& point);

}  // namespace faultnav::detail
