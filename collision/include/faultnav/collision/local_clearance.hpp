#pragma once
//! The world's clearance near one place, for many queries there (the safety guard's coasts):
//! the obstacle parts whose bounding boxes come within a radius of a centre are gathered once,
//! by one broadphase query, and each clearance is then the exact planar distance to those parts
//! and to the boundary, with no broadphase per query.

#include <functional>
#include <limits>
#include <vector>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/collision/planar_distance.hpp"
#include "faultnav/core/span.hpp"

namespace faultnav {

//! A LocalClearance pays off in a world of many parts, for many queries in one place: below
//! this many parts the world's own query is about as fast.
inline constexpr std::size_t kLocalClearanceParts = 256;

class LocalClearance {
 public:
  //! `world` must outlive this object.
  LocalClearance(const CollisionWorld& world, const Eigen::Vector2d& centre_m, double radius_m);

  //! CollisionWorld::clearance(pose), the same number: a part left out lies at least the radius
  //! from the centre, and where that could be nearer than the gathered parts the world is asked.
  //! With a cap, min(clearance, cap_m): a caller that needs to know only whether the clearance
  //! reaches the cap (a motion check's last step) skips every part farther than it by its circle.
  [[nodiscard]] double clearance(const Pose2& pose, double cap_m = std::numeric_limits<double>::infinity()) const;

  [[nodiscard]] std::size_t part_count() const { return parts_.size(); }
  [[nodiscard]] const CollisionWorld& world() const { return *world_; }

 private:
  const CollisionWorld* world_;
  Eigen::Vector2d centre_m_;
  double radius_m_;
  std::vector<GroundPart> parts_;
};

//! check_motion (collision_world.hpp) with the clearances of `local`: the same verdict, for a
//! motion that stays where `local` gathered (a turn on the spot), without a broadphase query a step.
[[nodiscard]] MotionCheck check_motion(const LocalClearance& local, const Pose2& a, const Pose2& b,
                                       double min_clearance_m = 1e-4);
//! check_motion with each clearance from `clearance(pose, cap_m)`, which must be
//! min(world.clearance(pose), cap_m) (a LocalClearance, or one that remembers recent poses): a
//! clearance beyond the cap would not change the verdict.
[[nodiscard]] MotionCheck check_motion_with(const CollisionWorld& world, const Pose2& a, const Pose2& b,
                                            double min_clearance_m,
                                            const std::function<double(const Pose2&, double)>& clearance);

}  // namespace faultnav
