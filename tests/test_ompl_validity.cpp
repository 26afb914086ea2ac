#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "faultnav/ompl/ompl_validity.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

namespace ob = ompl::base;

struct Fixture {
  std::shared_ptr<CollisionWorld> world;
  ob::SpaceInformationPtr si;
};

Fixture thin_wall_world(double thickness) {
  BoxObstacle wall;
  wall.center_x_m = 5;
  wall.center_y_m = 5;
  wall.length_m = thickness;
  wall.width_m = 8;
  Fixture f;
  f.world = std::make_shared<CollisionWorld>(Bounds2{0, 0, 10, 10}, std::vector<Obstacle>{{"wall", wall}},
                                             Footprint{1.2, 0.7});
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(0);
  b.setHigh(10);
  space->setBounds(b);
  f.si = std::make_shared<ob::SpaceInformation>(space);
  use_faultnav_checkers(f.si, f.world);
  f.si->setup();
  return f;
}

TEST(OmplValidity, CheckerAgreesWithTheWorld) {
  auto f = thin_wall_world(0.5);
  test::Random rnd;
  ob::ScopedState<ob::SE2StateSpace> s(f.si);
  for (int i = 0; i < test::case_count(2000); ++i) {
    const Pose2 p{rnd.uniform(0, 10), rnd.uniform(0, 10), rnd.uniform(-3, 3)};
    s->setXY(p.x_m, p.y_m);
    s->setYaw(p.theta_rad);
    EXPECT_EQ(f.si->isValid(s.get()), f.world->is_valid(p));
    EXPECT_DOUBLE_EQ(f.si->getStateValidityChecker()->clearance(s.get()), f.world->clearance(p));
  }
}

TEST(OmplValidity, MotionThroughAThinWallIsNeverAccepted) {
  // A 1 mm wall between two valid states 6 m apart: a fixed-resolution checker at OMPL's
  // default 1 % of the space extent would step 0.14 m and could miss it.
  auto f = thin_wall_world(0.001);
  ob::ScopedState<ob::SE2StateSpace> a(f.si);
  ob::ScopedState<ob::SE2StateSpace> b(f.si);
  test::Random rnd;
  for (int i = 0; i < test::case_count(500); ++i) {
    a->setXY(rnd.uniform(1, 4), rnd.uniform(2, 8));
    a->setYaw(rnd.uniform(-3, 3));
    b->setXY(rnd.uniform(6, 9), rnd.uniform(2, 8));
    b->setYaw(rnd.uniform(-3, 3));
    if (!f.si->isValid(a.get()) || !f.si->isValid(b.get())) continue;
    EXPECT_FALSE(f.si->checkMotion(a.get(), b.get()));
  }
  // A free motion beside the wall is accepted.
  a->setXY(2, 0.6);
  a->setYaw(0);
  b->setXY(8, 0.6);
  b->setYaw(0);
  EXPECT_TRUE(f.si->checkMotion(a.get(), b.get()));
}

TEST(OmplValidity, LastValidStateStopsBeforeTheWall) {
  auto f = thin_wall_world(0.2);
  ob::ScopedState<ob::SE2StateSpace> a(f.si);
  ob::ScopedState<ob::SE2StateSpace> b(f.si);
  a->setXY(2, 5);
  a->setYaw(0);
  b->setXY(8, 5);
  b->setYaw(0);
  ob::State* last = f.si->allocState();
  std::pair<ob::State*, double> last_valid{last, 0.0};
  EXPECT_FALSE(f.si->getMotionValidator()->checkMotion(a.get(), b.get(), last_valid));
  const double x = last->as<ob::SE2StateSpace::StateType>()->getX();
  EXPECT_LT(x, 5 - 0.1 - 0.6 + 1e-9);
  EXPECT_GT(x, 5 - 0.1 - 0.6 - 0.01);
  f.si->freeState(last);
}

}  // namespace
}  // namespace faultnav
