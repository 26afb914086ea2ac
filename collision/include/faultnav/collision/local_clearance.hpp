#pragma once
//! The world's clearance near one place, for many queries there (the safety guard's coasts):
//! the obstacle parts whose bounding boxes come within a radius of a centre are gathered once,
//! by one broadphase query, and each clearance is then the exact planar distance to those parts
//! and to the boundary, with no broadphase per query.

#include <vector>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/core/span.hpp"

namespace faultnav {

class LocalClearance {
 public:
  //! `world` must outlive this object.
  LocalClearance(const CollisionWorld& world, const Eigen::Vector2d& centre_m, double radius_m);

  //! CollisionWorld::clearance(pose), the same number: a part left out lies at least the radius
  //! from the centre, and where that could be nearer than the gathered parts the world is asked.
  [[nodiscard]] double clearance(const Pose2& pose) const;

  [[nodiscard]] std::size_t part_count() const { return parts_.size(); }

 private:
  const CollisionWorld* world_;
  Eigen::Vector2d centre_m_;
  double radius_m_;
  std::vector<span<const Eigen::Vector2d>> parts_;
};

}  // namespace faultnav
