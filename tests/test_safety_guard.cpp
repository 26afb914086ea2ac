// The safety layer (safety_guard.hpp): its coast bound holds, and a command stream that
// drives straight at a wall, gated by it, stops clear of the wall.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "faultnav/core/error.hpp"
#include "faultnav/planner/safety_guard.hpp"
#include "faultnav/robot/allocation.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

CollisionWorld walled_world(const RobotParameters& robot) {
  // A 20 m room with a wall across it at x = 12.
  std::vector<Obstacle> walls;
  walls.push_back({"wall", BoxObstacle{12.25, 10.0, 0.5, 20.0, 0.0, 0.0, 1.0}});
  return CollisionWorld(Bounds2{0, 0, 20, 20}, std::move(walls),
                        Footprint{robot.footprint_length_m, robot.footprint_width_m});
}

// The robot with 40 % less wheel friction: it coasts 1.67 times as far as `robot` predicts.
MecanumModel slippery_plant(RobotParameters robot) {
  robot.wheel_friction_Nms *= 0.6;
  return MecanumModel(robot);
}

// The farthest any footprint corner travels while coasting never exceeds coast_reach_m.
TEST(SafetyGuard, CoastReachBoundsTheCoast) {
  const RobotParameters robot;
  const MecanumModel model(robot);
  const CollisionWorld world = walled_world(robot);
  const SafetyGuard guard(model, world, SafetyParameters{});
  test::Random random;
  for (int i = 0; i < test::case_count(50); ++i) {
    RobotState s{{5.0, 5.0, random.uniform(-3.0, 3.0)},
                 {random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0), random.uniform(-1.5, 1.5)}};
    const double reach = guard.coast_reach_m(s.twist);
    const auto corners0 = world.footprint_corners(s.pose);
    std::array<double, 4> travelled{};
    auto previous = corners0;
    for (int k = 0; k < 400; ++k) {
      s = integrate_rk4(model, s, WheelVector::Zero(), 0.01);
      const auto corners = world.footprint_corners(s.pose);
      for (int c = 0; c < 4; ++c) travelled[c] += (corners[c] - previous[c]).norm();
      previous = corners;
    }
    for (int c = 0; c < 4; ++c) EXPECT_LE(travelled[c], reach + 1e-9) << "case " << i << ", corner " << c;
  }
}

// Full torque straight at the wall on every wheel, every period, gated by the guard: the robot
// stops short of the wall and never touches it. Without the guard it hits it.
TEST(SafetyGuard, FullTorqueAtAWallStopsShortOfIt) {
  const RobotParameters robot;
  const MecanumModel model(robot);
  const CollisionWorld world = walled_world(robot);
  const SafetyGuard guard(model, world, SafetyParameters{});
  const WheelVector forward = saturate_uniformly(allocation_matrix(model, FaultSet{}) * BodyVector(1e4, 0.0, 0.0),
                                                 robot.max_wheel_torque_Nm);  // all out along +x
  for (const bool gated : {true, false}) {
    RobotState s{{2.0, 10.0, 0.0}, {}};
    bool hit = false;
    int withheld = 0;
    for (int k = 0; k < 1500 && !hit; ++k) {
      WheelVector torque = forward;
      if (gated && !guard.command_is_safe(s, torque, FaultSet{}, 0.02, world.clearance(s.pose))) {
        torque.setZero();
        ++withheld;
      }
      for (int j = 0; j < 2; ++j) s = integrate_rk4(model, s, torque, 0.01);
      hit = world.collides_with_obstacle(s.pose);
    }
    if (gated) {
      EXPECT_FALSE(hit);
      EXPECT_GT(withheld, 0);
      EXPECT_GE(world.clearance(s.pose), 0.5 * SafetyParameters{}.margin_m);
      EXPECT_GT(s.pose.x_m, 10.0);  // it did drive up to the wall
    } else {
      EXPECT_TRUE(hit);
    }
  }
}

// The same drive with a plant that has 40 % less wheel friction than the guard believes: it
// coasts 1.67 times as far as predicted. coast_stretch (1.7) keeps it off the wall and outside
// most of the margin; without the stretch it ends closer to the wall.
TEST(SafetyGuard, TheStretchCoversAPlantThatCoastsFarther) {
  const RobotParameters robot;
  const MecanumModel believed(robot);
  const MecanumModel plant = slippery_plant(robot);
  const CollisionWorld world = walled_world(robot);
  const WheelVector forward = saturate_uniformly(allocation_matrix(believed, FaultSet{}) * BodyVector(1e4, 0.0, 0.0),
                                                 robot.max_wheel_torque_Nm);
  const auto closest_approach = [&](double stretch) {
    SafetyParameters params;
    params.coast_stretch = stretch;
    const SafetyGuard guard(believed, world, params);
    RobotState s{{2.0, 10.0, 0.0}, {}};
    double closest = world.clearance(s.pose);
    for (int k = 0; k < 1500; ++k) {
      WheelVector torque = forward;
      if (!guard.command_is_safe(s, torque, FaultSet{}, 0.02, world.clearance(s.pose))) torque.setZero();
      for (int j = 0; j < 2; ++j) s = integrate_rk4(plant, s, torque, 0.01);
      closest = std::min(closest, world.clearance(s.pose));
    }
    return closest;
  };
  const double stretched = closest_approach(SafetyParameters{}.coast_stretch);
  EXPECT_GT(stretched, 0.5 * SafetyParameters{}.margin_m);
  EXPECT_LT(closest_approach(1.0), stretched);
}

// The lowest clearance of a coast of `plant` from `s`, simulated finely for 12 s.
double coast_min_clearance(const MecanumModel& plant, const CollisionWorld& world, RobotState s) {
  double lowest = world.clearance(s.pose);
  for (int k = 0; k < 2400; ++k) {
    s = integrate_rk4(plant, s, WheelVector::Zero(), 0.005);
    lowest = std::min(lowest, world.clearance(s.pose));
  }
  return lowest;
}

// coast_is_safe (in closed form for a Mecanum base) against finely simulated coasts: every coast
// it passes keeps the floor, for the believed model and for a plant with 40 % less friction (it
// coasts 1.67 times as far; the stretch allows 1.7); and it passes the coasts that stay clear
// by the whole stretched path.
TEST(SafetyGuard, ACoastItPassesKeepsTheFloor) {
  const RobotParameters robot;
  const MecanumModel model(robot);
  const MecanumModel plant = slippery_plant(robot);
  const CollisionWorld world = walled_world(robot);
  const SafetyGuard guard(model, world, SafetyParameters{});
  const double floor_m = SafetyParameters{}.margin_m;
  test::Random random(5);
  int passed = 0;
  int refused = 0;
  for (int i = 0; i < test::case_count(300); ++i) {
    const RobotState s{{random.uniform(8.5, 11.3), random.uniform(4.0, 16.0), random.uniform(-3.2, 3.2)},
                       {random.uniform(-1.5, 1.5), random.uniform(-1.5, 1.5), random.uniform(-2.0, 2.0)}};
    if (world.clearance(s.pose) < floor_m) continue;
    const bool safe = guard.coast_is_safe(s, floor_m);
    const double believed_low = coast_min_clearance(model, world, s);
    if (safe) {
      ++passed;
      EXPECT_GE(believed_low, floor_m) << "case " << i;
      EXPECT_GE(coast_min_clearance(plant, world, s), floor_m) << "case " << i;
    } else {
      ++refused;
      // The whole stretched path fits in the clearance: nothing can refuse it.
      EXPECT_LT(world.clearance(s.pose) - guard.coast_reach_m(s.twist), floor_m) << "case " << i;
    }
  }
  EXPECT_GT(passed, test::case_count(300) / 10);
  EXPECT_GT(refused, test::case_count(300) / 10);
}

TEST(SafetyGuard, BadParametersAreRefused) {
  SafetyParameters p;
  p.margin_m = -0.1;
  EXPECT_THROW(validate(p, "test"), Error);
  p = {};
  p.coast_step_s = std::nan("");
  EXPECT_THROW(validate(p, "test"), Error);
  p = {};
  p.coast_stretch = 0.9;  // a coast shorter than predicted is not an allowance
  EXPECT_THROW(validate(p, "test"), Error);
  p.coast_stretch = std::nan("");
  EXPECT_THROW(validate(p, "test"), Error);
  p = {};
  p.halvings = -1;
  EXPECT_THROW(validate(p, "test"), Error);
  EXPECT_NO_THROW(validate(SafetyParameters{}, "test"));
}

}  // namespace
}  // namespace faultnav
