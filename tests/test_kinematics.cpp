#include <gtest/gtest.h>

#include <numbers>

#include "faultnav/robot/mecanum_kinematics.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

TEST(Kinematics, ForwardTimesInverseIsIdentity) {
  // J_v J⁺ = I₃ exactly for any r and a + b: J_v is the pseudo-inverse of J⁺.
  test::Random rnd;
  for (int i = 0; i < test::case_count(200); ++i) {
    const double r = rnd.uniform(0.02, 0.5);
    const double l = rnd.uniform(0.1, 3.0);
    const Eigen::Matrix3d product = forward_jacobian(r, l) * inverse_jacobian(r, l);
    EXPECT_LT((product - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Kinematics, TwistRoundTripThroughWheelSpeeds) {
  test::Random rnd;
  for (int i = 0; i < test::case_count(10000); ++i) {
    const double r = rnd.uniform(0.02, 0.5);
    const double l = rnd.uniform(0.1, 3.0);
    const BodyVector twist(rnd.uniform(-3, 3), rnd.uniform(-3, 3), rnd.uniform(-3, 3));
    const WheelVector wheels = inverse_jacobian(r, l) * twist;
    const BodyVector back = forward_jacobian(r, l) * wheels;
    EXPECT_LT((back - twist).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Kinematics, WheelSpeedsOfPureMotions) {
  // Hand-computed from J⁺ with r = 0.1, a + b = 0.5.
  const auto jinv = inverse_jacobian(0.1, 0.5);
  const WheelVector forward = jinv * BodyVector(1, 0, 0);
  EXPECT_TRUE(forward.isApprox(WheelVector(10, 10, -10, -10)));
  const WheelVector left = jinv * BodyVector(0, 1, 0);
  EXPECT_TRUE(left.isApprox(WheelVector(10, -10, -10, 10)));
  const WheelVector spin = jinv * BodyVector(0, 0, 1);
  EXPECT_TRUE(spin.isApprox(WheelVector(5, 5, 5, 5)));
}

TEST(Kinematics, BodyToWorldRotatesCounterClockwise) {
  // The paper's eq. (2) prints the transpose; body v_x at θ = 90° must move along +y.
  const Eigen::Vector3d world = body_to_world(std::numbers::pi / 2, BodyVector(1, 0, 0));
  EXPECT_NEAR(world.x(), 0.0, 1e-15);
  EXPECT_NEAR(world.y(), 1.0, 1e-15);
  test::Random rnd;
  for (int i = 0; i < test::case_count(1000); ++i) {
    const double theta = rnd.uniform(-10, 10);
    const BodyVector body(rnd.uniform(-2, 2), rnd.uniform(-2, 2), rnd.uniform(-2, 2));
    EXPECT_LT((world_to_body(theta, body_to_world(theta, body)) - body).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Kinematics, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-12);  // (−π, π]
  EXPECT_NEAR(wrap_angle(-0.5 - 4 * std::numbers::pi), -0.5, 1e-12);
}

}  // namespace
}  // namespace faultnav
