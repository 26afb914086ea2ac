// The safety layer (safety_guard.hpp): its coast bound holds, a command stream that drives
// straight at a wall, gated by it, stops clear of the wall, and its stoppable speed coasts to
// the margin and no farther.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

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

// The default robot before the wall, and a guard with the default parameters.
struct WalledGuard {
  RobotParameters robot;
  MecanumModel model{robot};
  CollisionWorld world = walled_world(robot);
  SafetyGuard guard{model, world, SafetyParameters{}};
};

// The robot with 40 % less wheel friction: it coasts 1.67 times as far as `robot` predicts.
MecanumModel slippery_plant(RobotParameters robot) {
  robot.wheel_friction_Nms *= 0.6;
  return MecanumModel(robot);
}

// The robot with 60 % more chassis mass and yaw inertia: it coasts 1.56 times as far (1.51
// times the turn), and its velocity turns less with its heading.
MecanumModel heavy_plant(RobotParameters robot) {
  robot.mass_kg *= 1.6;
  robot.yaw_inertia_kgm2 *= 1.6;
  return MecanumModel(robot);
}

// The farthest any footprint corner travels while coasting never exceeds coast_reach_m.
TEST(SafetyGuard, CoastReachBoundsTheCoast) {
  const WalledGuard walled;
  const MecanumModel& model = walled.model;
  const CollisionWorld& world = walled.world;
  const SafetyGuard& guard = walled.guard;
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
  const WalledGuard walled;
  const RobotParameters& robot = walled.robot;
  const MecanumModel& model = walled.model;
  const CollisionWorld& world = walled.world;
  const SafetyGuard& guard = walled.guard;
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

// Counts of the coasts coast_is_safe passed and refused.
struct CoastVerdicts {
  int passed = 0;
  int refused = 0;
};

// coast_is_safe (in closed form for a Mecanum base) against finely simulated coasts from random
// states in [x0, x1] × [y0, y1]: every coast it passes keeps the floor, for the believed model,
// a plant with 40 % less friction (it coasts 1.67 times as far; the stretch allows 1.7) and a
// heavier one; and it passes the coasts that stay clear by the whole stretched path.
CoastVerdicts check_coasts(const CollisionWorld& world, const Bounds2& region, int seed) {
  const RobotParameters robot;
  const MecanumModel model(robot);
  const MecanumModel plant = slippery_plant(robot);
  const MecanumModel heavy = heavy_plant(robot);
  const SafetyGuard guard(model, world, SafetyParameters{});
  const double floor_m = SafetyParameters{}.margin_m;
  test::Random random(seed);
  CoastVerdicts verdicts;
  for (int i = 0; i < test::case_count(300); ++i) {
    const RobotState s{{random.uniform(region.x_min_m, region.x_max_m), random.uniform(region.y_min_m, region.y_max_m),
                        random.uniform(-3.2, 3.2)},
                       {random.uniform(-1.5, 1.5), random.uniform(-1.5, 1.5), random.uniform(-2.0, 2.0)}};
    if (world.clearance(s.pose) < floor_m) continue;
    if (guard.coast_is_safe(s, floor_m)) {
      ++verdicts.passed;
      EXPECT_GE(coast_min_clearance(model, world, s), floor_m) << "case " << i;
      EXPECT_GE(coast_min_clearance(plant, world, s), floor_m) << "case " << i;
      EXPECT_GE(coast_min_clearance(heavy, world, s), floor_m) << "case " << i;
    } else {
      ++verdicts.refused;
      // The whole stretched path fits in the clearance: nothing can refuse it.
      EXPECT_LT(world.clearance(s.pose) - guard.coast_reach_m(s.twist), floor_m) << "case " << i;
    }
  }
  return verdicts;
}

TEST(SafetyGuard, ACoastItPassesKeepsTheFloor) {
  const CoastVerdicts verdicts = check_coasts(walled_world(RobotParameters{}), Bounds2{8.5, 4.0, 11.3, 16.0}, 5);
  EXPECT_GT(verdicts.passed, test::case_count(300) / 10);
  EXPECT_GT(verdicts.refused, test::case_count(300) / 10);
}

// Pillars in a wide room: a coast can pass one on its way and end far from every one, so the
// clearance along it is least in the middle, not at either end.
CollisionWorld pillar_world(const RobotParameters& robot) {
  std::vector<Obstacle> pillars;
  for (int i = 0; i < 2; ++i) {
    pillars.push_back({"pillar" + std::to_string(i), BoxObstacle{15.0 + 10.0 * i, 20.0, 0.3, 0.3, 0.0, 0.0, 1.0}});
  }
  return CollisionWorld(Bounds2{0, 0, 40, 40}, std::move(pillars),
                        Footprint{robot.footprint_length_m, robot.footprint_width_m});
}

TEST(SafetyGuard, ACoastPastPillarsKeepsTheFloor) {
  const CoastVerdicts verdicts = check_coasts(pillar_world(RobotParameters{}), Bounds2{12.0, 17.0, 28.0, 23.0}, 6);
  EXPECT_GT(verdicts.passed, test::case_count(300) / 10);
  EXPECT_GT(verdicts.refused, test::case_count(300) / 30);
}

// Coasts along the wall, a few centimetres off it, at up to 0.6 m/s, turning a little: the
// stretch lengthens them along their line, so they pass, and every plant's coast keeps the
// floor. An allowance for the stretch taken in any direction (0.7 × the path) refuses them all.
TEST(SafetyGuard, ACoastAlongAWallIsPassed) {
  const WalledGuard walled;
  const RobotParameters& robot = walled.robot;
  const MecanumModel& model = walled.model;
  const CollisionWorld& world = walled.world;
  const SafetyGuard& guard = walled.guard;
  const double floor_m = SafetyParameters{}.margin_m;
  test::Random random(8);
  const double half_width_m = 0.5 * robot.footprint_width_m;
  for (int i = 0; i < test::case_count(50); ++i) {
    const double side_m = random.uniform(0.05, 0.09);
    const double speed = random.uniform(0.35, 0.6) * (random.integer(0, 1) == 0 ? 1.0 : -1.0);
    // Heading along +y with the wall (x = 12) on the robot's right; the body moves along its x.
    const RobotState s{{12.0 - side_m - half_width_m, 10.0, 0.5 * std::numbers::pi},
                       {speed, 0.0, random.uniform(-0.01, 0.01)}};
    const double path_m = guard.coast_reach_m(s.twist) / SafetyParameters{}.coast_stretch;
    ASSERT_LT(world.clearance(s.pose) - 0.7 * path_m, floor_m) << "case " << i;  // the wide allowance refuses it
    EXPECT_TRUE(guard.coast_is_safe(s, floor_m)) << "case " << i;
    for (const MecanumModel& plant : {model, slippery_plant(robot), heavy_plant(robot)}) {
      EXPECT_GE(coast_min_clearance(plant, world, s), floor_m) << "case " << i;
    }
  }
}

// Coasts aimed through a pillar a fifth of the way along their predicted path, from a start
// clear of it, to an end far beyond it: every one that meets the pillar is refused, though the
// coast's start and end are both clear.
TEST(SafetyGuard, ACoastThroughAPillarIsRefused) {
  RobotParameters robot;
  robot.wheel_friction_Nms *= 0.05;  // coasts of metres: long enough to pass a pillar
  const MecanumModel model(robot);
  const CollisionWorld world = pillar_world(robot);
  const SafetyGuard guard(model, world, SafetyParameters{});
  const double floor_m = SafetyParameters{}.margin_m;
  test::Random random(7);
  int meeting = 0;
  for (int i = 0; i < test::case_count(100); ++i) {
    const Eigen::Vector2d pillar(random.integer(0, 1) == 0 ? 15.0 : 25.0, 20.0);
    const double course = random.uniform(-3.2, 3.2);
    const double yaw = random.uniform(-3.2, 3.2);
    const double speed = random.uniform(0.8, 1.5);
    const Twist2 twist{speed * std::cos(course - yaw), speed * std::sin(course - yaw), 0.0};
    const double path_m = guard.coast_reach_m(twist) / SafetyParameters{}.coast_stretch;
    const Eigen::Vector2d start = pillar - 0.2 * path_m * Eigen::Vector2d(std::cos(course), std::sin(course));
    const RobotState s{{start.x(), start.y(), yaw}, twist};
    if (world.clearance(s.pose) < floor_m || coast_min_clearance(model, world, s) >= floor_m) continue;
    ++meeting;
    EXPECT_FALSE(guard.coast_is_safe(s, floor_m)) << "case " << i;
  }
  EXPECT_GT(meeting, test::case_count(100) / 2);
}

// A robot with two failed wheels, at rest just outside the margin facing a wall (where the layer
// leaves it after a drift): backing straight away from the wall is let through, at every
// clearance from inside the margin to twice it. Were a healthy wheel to fail too, the other
// alone would turn the robot and swing a front corner a little closer: those sets need keep only
// half the margin, or the robot could never leave.
TEST(SafetyGuard, ARobotStoppedAtAWallMayBackAway) {
  const RobotParameters robot;
  const MecanumModel model(robot);
  const CollisionWorld world = walled_world(robot);
  const SafetyParameters params;
  const SafetyGuard guard(model, world, params);
  const FaultSet failed = FaultSet::parse("14");
  const WheelVector back =
      saturate_uniformly(allocation_matrix(model, failed) * BodyVector(-1e4, 0.0, 0.0), robot.max_wheel_torque_Nm);
  const double front_m = 0.5 * robot.footprint_length_m;
  for (const double clearance_factor : {0.8, 1.05, 1.2, 1.5, 1.9}) {
    const double clearance_m = clearance_factor * params.margin_m;
    const RobotState s{{12.0 - front_m - clearance_m, 10.0, 0.0}, {}};
    ASSERT_NEAR(world.clearance(s.pose), clearance_m, 1e-9);
    const GuardedCommand verdict = guard.guard(s, back, failed, 0.02, clearance_m);
    EXPECT_FALSE(verdict.withheld) << "clearance " << clearance_m;
    // Driving on into the wall instead is withheld inside the margin.
    if (clearance_factor < 1.0) {
      EXPECT_TRUE(guard.guard(s, -back, failed, 0.02, clearance_m).withheld);
    }
  }
}

TEST(SafetyGuard, TheStoppableSpeedCoastsToTheMarginAndNoFarther) {
  const WalledGuard walled;
  const CollisionWorld& world = walled.world;
  const SafetyGuard& guard = walled.guard;
  const double margin_m = SafetyParameters{}.margin_m;
  // Head-on at the wall along body x and along the S5 diagonal, the heading turned so that the
  // drive points at +x.
  for (const Eigen::Vector2d& direction :
       {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0 / std::numbers::sqrt2, 1.0 / std::numbers::sqrt2)}) {
    const double heading = -std::atan2(direction.y(), direction.x());
    for (const double clearance_m : {0.03, 0.05, 0.2}) {
      const Pose2 probe{10.0, 10.0, heading};
      const Pose2 pose{probe.x_m + world.clearance(probe) - clearance_m, 10.0, heading};
      ASSERT_NEAR(world.clearance(pose), clearance_m, 1e-9);
      const double speed = guard.stoppable_speed_mps(direction, clearance_m - margin_m);
      const auto coasting_at = [&](double v) { return RobotState{pose, {v * direction.x(), v * direction.y(), 0.0}}; };
      EXPECT_TRUE(guard.coast_is_safe(coasting_at(0.99 * speed), margin_m)) << clearance_m;
      EXPECT_FALSE(guard.coast_is_safe(coasting_at(1.05 * speed), margin_m)) << clearance_m;
    }
  }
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
