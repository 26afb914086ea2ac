#include "faultnav/collision/ompl_validity.hpp"

#include <ompl/base/spaces/SE2StateSpace.h>

#include <cmath>

#include "faultnav/robot/error.hpp"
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
    : ob::MotionValidator(si),
      world_(std::move(world)),
      min_clearance_m_(min_clearance_m),
      circumradius_m_(0.5 * std::hypot(world_->footprint().length_m, world_->footprint().width_m)) {}

bool ClearanceMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  std::pair<ob::State*, double> unused{nullptr, 0.0};
  return checkMotion(s1, s2, unused);
}

bool ClearanceMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                           std::pair<ob::State*, double>& last_valid) const {
  const ob::StateSpace& space = *si_->getStateSpace();
  const Pose2 a = pose_of(space, s1);
  const Pose2 b = pose_of(space, s2);
  // Upper bound on how far any footprint point moves per unit of the interpolation parameter.
  const double sweep = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) + circumradius_m_ * std::abs(wrap_angle(b.theta_rad - a.theta_rad));
  ob::State* probe = si_->allocState();
  double t = 0.0;
  double last_ok = 0.0;
  bool ok = true;
  while (true) {
    si_->getStateSpace()->interpolate(s1, s2, t, probe);
    const auto nearest = world_->nearest(pose_of(space, probe));
    if (nearest.in_collision || nearest.distance_m < min_clearance_m_) {
      ok = false;
      break;
    }
    last_ok = t;
    if (t >= 1.0 || sweep <= 0.0) break;
    // 0.9: approach a wall geometrically so that the last valid state ends up close to it.
    t = std::min(1.0, t + 0.9 * nearest.distance_m / sweep);
  }
  if (!ok && last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, last_ok, last_valid.first);
  last_valid.second = last_ok;
  si_->freeState(probe);
  if (ok) {
    ++valid_;
  } else {
    ++invalid_;
  }
  return ok;
}

void use_faultnav_checkers(const ob::SpaceInformationPtr& si, std::shared_ptr<const CollisionWorld> world) {
  si->setStateValidityChecker(std::make_shared<SE2ValidityChecker>(si, world));
  si->setMotionValidator(std::make_shared<ClearanceMotionValidator>(si, std::move(world)));
}

}  // namespace faultnav
