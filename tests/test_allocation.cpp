#include <gtest/gtest.h>

#include "faultnav/robot/allocation.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

TEST(Allocation, HealthyAndSingleFaultReproduceTheDemand) {
  const MecanumModel model{RobotParameters{}};
  test::Random rnd;
  for (const char* set : {"none", "1", "2", "3", "4"}) {
    const auto faults = FaultSet::parse(set);
    for (int i = 0; i < test::case_count(200); ++i) {
      const BodyVector demand(rnd.uniform(-50, 50), rnd.uniform(-50, 50), rnd.uniform(-20, 20));
      const WheelVector tau = allocate_wheel_torques(model, faults, demand);
      for (const int w : faults.wheels()) EXPECT_EQ(tau[w - 1], 0.0);
      EXPECT_LE(tau.cwiseAbs().maxCoeff(), model.parameters().max_wheel_torque_Nm + 1e-12);
      const BodyVector made = model.generalized_force(tau);
      if (tau.cwiseAbs().maxCoeff() < model.parameters().max_wheel_torque_Nm - 1e-9) {
        EXPECT_LT((made - demand).norm(), 1e-9 * (1 + demand.norm())) << set;
      } else {  // saturated: same direction, shorter
        EXPECT_NEAR(made.normalized().dot(demand.normalized()), 1.0, 1e-9) << set;
      }
    }
  }
}

TEST(Allocation, UnderActuatedSetsProjectTheDemand) {
  const MecanumModel model{RobotParameters{}};
  test::Random rnd;
  for (const char* set : {"12", "34", "23", "14", "13", "24"}) {
    const auto faults = FaultSet::parse(set);
    const auto g = allocation_matrix(model, faults);
    for (int i = 0; i < test::case_count(200); ++i) {
      const BodyVector demand(rnd.uniform(-5, 5), rnd.uniform(-5, 5), rnd.uniform(-2, 2));
      const WheelVector tau = g * demand;
      for (const int w : faults.wheels()) EXPECT_EQ(tau[w - 1], 0.0);
      // Least squares: the weighted residual is orthogonal to every healthy column.
      const Eigen::Vector3d weight(1, 1, 1.0 / model.parameters().lever_arm_m());
      const BodyVector residual = weight.asDiagonal() * (model.generalized_force(tau) - demand);
      for (int w = 1; w <= 4; ++w) {
        if (faults.failed(w)) continue;
        const BodyVector column = weight.asDiagonal() * model.force_map().col(w - 1);
        EXPECT_NEAR(residual.dot(column), 0.0, 1e-9) << set;
      }
    }
  }
}

TEST(Allocation, HandComputedForwardPush) {
  // F_x = 40 N with r = 0.1 m: τ = F r / 4 per wheel with J⁺ signs (1, 1, −1, −1).
  const MecanumModel model{RobotParameters{}};
  const WheelVector tau = allocate_wheel_torques(model, FaultSet{}, BodyVector(40, 0, 0));
  EXPECT_TRUE(tau.isApprox(WheelVector(1, 1, -1, -1)));
}

}  // namespace
}  // namespace faultnav
