#include "faultnav/ompl/ompl_validity.hpp"

#include <ompl/base/spaces/SE2StateSpace.h>

#include <cmath>

#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"

namespace faultnav {

namespace ob = ompl::base;

Pose2 pose_of(const ob::StateSpace& space, const ob::State* state) {
  const ob::State* se2 = state;
  if (space.getType() != ob::STATE_SPACE_SE2) {
    if (!space.isCompound()) throw Error("OMPL state space is neither SE(2) nor compound with SE(2) first");
    se2 = state->as<ob::CompoundState>()->components[0];
  }
  const auto* s = se2->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

SE2ValidityChecker::SE2ValidityChecker(const ob::SpaceInformationPtr& si, std::shared_ptr<const CollisionWorld> world)
    : ob::StateValidityChecker(si), world_(std::move(world)) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool SE2ValidityChecker::isValid(const ob::State* state) const {
  return world_->is_valid(pose_of(*si_->getStateSpace(), state));
}

bool SE2ValidityChecker::isValid(const ob::State* state, double& dist) const {
  const auto nearest = world_->nearest(pose_of(*si_->getStateSpace(), state));
  dist = nearest.distance_m;
  return !nearest.in_collision;
}

double SE2ValidityChecker::clearance(const ob::State* state) const {
  return world_->clearance(pose_of(*si_->getStateSpace(), state));
}

ClearanceMotionValidator::ClearanceMotionValidator(const ob::SpaceInformationPtr& si,
                                                   std::shared_ptr<const CollisionWorld> world, double min_clearance_m)
    : ob::MotionValidator(si), world_(std::move(world)), min_clearance_m_(min_clearance_m) {
  require_non_negative(min_clearance_m_, "ClearanceMotionValidator", "min_clearance_m");
}

bool ClearanceMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  std::pair<ob::State*, double> unused{nullptr, 0.0};
  return checkMotion(s1, s2, unused);
}

bool ClearanceMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                           std::pair<ob::State*, double>& last_valid) const {
  const ob::StateSpace& space = *si_->getStateSpace();
  const MotionCheck check = check_motion(*world_, pose_of(space, s1), pose_of(space, s2), min_clearance_m_);
  if (!check.free && last_valid.first != nullptr) space.interpolate(s1, s2, check.last_free_fraction, last_valid.first);
  last_valid.second = check.last_free_fraction;
  if (check.free) {
    ++valid_;
  } else {
    ++invalid_;
  }
  return check.free;
}

void use_faultnav_checkers(const ob::SpaceInformationPtr& si, std::shared_ptr<const CollisionWorld> world) {
  si->setStateValidityChecker(std::make_shared<SE2ValidityChecker>(si, world));
  si->setMotionValidator(std::make_shared<ClearanceMotionValidator>(si, std::move(world)));
}

}  // namespace faultnav
