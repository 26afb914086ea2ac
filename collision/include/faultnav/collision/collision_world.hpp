#pragma once
//! Planar collision and nearest-obstacle queries for a rectangular robot footprint, backed by
//! FCL's dynamic AABB-tree broadphase and an exact planar narrowphase.
//!
//! 3-D obstacles are read through the robot's height band (HeightBand, height_band.hpp): what
//! reaches into the band blocks with its exact outline there, floors below it and lintels or
//! table tops above it do not. Distances are planar.

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "faultnav/collision/geometry.hpp"
#include "faultnav/collision/height_band.hpp"
#include "faultnav/collision/planar_distance.hpp"
#include "faultnav/core/pose.hpp"
#include "faultnav/core/span.hpp"

namespace faultnav {

//! The robot's planar footprint, a rectangle centred on P.
struct Footprint {
  double length_m = 1.2;  //!< along body x
  double width_m = 0.7;   //!< along body y
  //! Half the diagonal: how far a corner is from the centre, so the room any heading needs.
  [[nodiscard]] double circumradius_m() const { return 0.5 * std::hypot(length_m, width_m); }
};

//! The nearest obstacle to the footprint at a pose (the boundary counts as one).
struct NearestObstacle {
  bool in_collision = false;       //!< footprint overlaps an obstacle or leaves the bounds
  double distance_m = 0.0;         //!< D_O, footprint to obstacle; 0 in collision
  Eigen::Vector2d point_on_robot = Eigen::Vector2d::Zero();     //!< world frame
  Eigen::Vector2d point_on_obstacle = Eigen::Vector2d::Zero();  //!< world frame
  //! Direction of the obstacle seen from the robot, relative to the heading, CCW (left)
  //! positive, in (−π, π]: the angle of point_on_obstacle − point_on_robot, which is unique
  //! for convex shapes at positive distance.
  double bearing_rad = 0.0;
  int obstacle_index = -1;         //!< index into obstacles(); −1 for the boundary
  [[nodiscard]] bool is_boundary() const { return obstacle_index < 0; }
};

class CollisionWorld;
class ClearanceGrid;

//! Pose on the straight motion from a to b: position linear, heading along the shorter turn.
[[nodiscard]] Pose2 interpolate(const Pose2& a, const Pose2& b, double t);

struct MotionCheck {
  bool free = false;
  double last_free_fraction = 0.0;  //!< the motion is free on [0, this]
};

//! Checks the motion from a to b by conservative advancement: from each checked pose it steps no
//! farther than the clearance allows (no footprint point moves more than the clearance, counting
//! rotation by the footprint's circumradius), so no wall, however thin, can be crossed unseen.
//! Poses closer than `min_clearance_m` to an obstacle or the boundary count as contact. A step
//! is at least 10 µm of footprint travel, so with `min_clearance_m` below that a motion that
//! grazes an obstacle ends (free where no checked pose overlaps it).
[[nodiscard]] MotionCheck check_motion(const CollisionWorld& world, const Pose2& a, const Pose2& b,
                                       double min_clearance_m = 1e-4);

//! A pose with a NaN or infinite coordinate is nowhere: outside the bounds, in collision, at
//! distance 0 (nearest, nearest_obstacle, clearance), never valid; check_motion to or from one
//! is not free.
//!
//! Every const query may run on many threads at once (OMPL's parallel planners share one
//! validity checker): nothing a query touches is written, and the clearance grid is built once.
class CollisionWorld {
 public:
  //! Slices every obstacle through `band` (or its own limits) and builds the broadphase; throws
  //! faultnav::Error on empty bounds, an empty mesh or a bad band.
  CollisionWorld(Bounds2 bounds, std::vector<Obstacle> obstacles, Footprint footprint, HeightBand band = {});
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  [[nodiscard]] const Bounds2& bounds() const;
  [[nodiscard]] const std::vector<Obstacle>& obstacles() const;
  [[nodiscard]] const Footprint& footprint() const;
  [[nodiscard]] std::size_t triangle_count() const;
  //! The band obstacles are read through unless they set their own limits.
  [[nodiscard]] const HeightBand& band() const;
  //! Per obstacle (as obstacles()): triangles (a box counts as one) kept, dropped as ground and
  //! dropped as overhead.
  [[nodiscard]] const std::vector<BandCounts>& band_counts() const;
  //! Every obstacle's slice through the band as convex polygons (1 to kMaxPieceVertices vertices;
  //! a vertical face is a segment), the pieces the queries use. The spans live as long as the world.
  [[nodiscard]] std::vector<span<const Eigen::Vector2d>> ground_polygons() const;
  //! ground_polygons().size(), without building the list.
  [[nodiscard]] std::size_t ground_polygon_count() const;
  //! Those of ground_polygons() whose bounding boxes reach within `radius_m` (per axis) of
  //! `centre_m`: every other lies farther than `radius_m` from it. One broadphase query.
  [[nodiscard]] std::vector<span<const Eigen::Vector2d>> ground_polygons_near(const Eigen::Vector2d& centre_m,
                                                                              double radius_m) const;
  //! ground_polygons_near, each with the bounding circle the world keeps for it.
  [[nodiscard]] std::vector<GroundPart> ground_parts_near(const Eigen::Vector2d& centre_m, double radius_m) const;
  //! The point-clearance grid of this world at ClearanceGrid::default_resolution_m, built on
  //! first use (a few milliseconds; thread-safe) and kept, as the FCL trees are: planners that
  //! plan again and again on one map pay for it once.
  [[nodiscard]] const ClearanceGrid& clearance_grid() const;

  //! Footprint corners at a pose, counter-clockwise from front-left… world frame.
  [[nodiscard]] std::array<Eigen::Vector2d, 4> footprint_corners(const Pose2& pose) const;
  //! Every footprint corner inside the bounds.
  [[nodiscard]] bool inside_bounds(const Pose2& pose) const;
  //! Footprint overlaps (or touches) an obstacle; bounds not considered.
  [[nodiscard]] bool collides_with_obstacle(const Pose2& pose) const;
  //! Valid: inside the bounds and free of every obstacle.
  [[nodiscard]] bool is_valid(const Pose2& pose) const;
  //! Distance to the nearest obstacle only (no boundary); +inf when there are none.
  [[nodiscard]] NearestObstacle nearest_obstacle(const Pose2& pose) const;
  //! Nearest of the obstacles and the boundary, as the fuzzy controller needs it.
  [[nodiscard]] NearestObstacle nearest(const Pose2& pose) const;
  //! Clearance: nearest(pose).distance_m (0 when invalid).
  [[nodiscard]] double clearance(const Pose2& pose) const;

  //! Headings tried where only a position is given (a goal point): every 10°.
  static constexpr int kPointHeadings = 36;
  //! Whether the footprint is valid at `position_m` at one of kPointHeadings headings.
  [[nodiscard]] bool fits_at_some_heading(const Eigen::Vector2d& position_m) const;
  //! The roomiest of those headings' clearances (0 when none fits).
  [[nodiscard]] double best_clearance_at(const Eigen::Vector2d& position_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace faultnav
