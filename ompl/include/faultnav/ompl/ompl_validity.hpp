#pragma once
//! OMPL state validity and motion checking over SE(2) with faultnav's geometry.

#include <memory>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "faultnav/collision/collision_world.hpp"

namespace faultnav {

//! The pose of an SE(2) state, or of the first (SE(2)) component of a compound state.
[[nodiscard]] Pose2 pose_of(const ompl::base::StateSpace& space, const ompl::base::State* state);

//! Valid = inside the bounds and free of obstacles; clearance() is the exact footprint
//! distance to the nearest obstacle or boundary.
class SE2ValidityChecker : public ompl::base::StateValidityChecker {
 public:
  SE2ValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const CollisionWorld> world);
  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const ompl::base::State* state, double& dist) const override;
  double clearance(const ompl::base::State* state) const override;

 private:
  std::shared_ptr<const CollisionWorld> world_;
};

//! Checks a motion with faultnav::check_motion (conservative advancement), so no accepted
//! segment can cross a wall, however thin. States closer than `min_clearance_m` count as contact.
//! Throws faultnav::Error when min_clearance_m is not finite and >= 0.
class ClearanceMotionValidator : public ompl::base::MotionValidator {
 public:
  ClearanceMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const CollisionWorld> world,
                           double min_clearance_m = 1e-4);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  std::shared_ptr<const CollisionWorld> world_;
  double min_clearance_m_;
};

//! Installs both on a space information object.
void use_faultnav_checkers(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const CollisionWorld> world);

}  // namespace faultnav
