#include <gtest/gtest.h>

#include <optional>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "faultnav/core/error.hpp"
#include "faultnav/robot/mecanum_dynamics.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

RobotParameters random_parameters(test::Random& rnd) {
  RobotParameters p;
  p.wheel_radius_m = rnd.uniform(0.03, 0.3);
  p.footprint_length_m = rnd.uniform(0.3, 3.0);
  p.footprint_width_m = rnd.uniform(0.3, 3.0);
  p.half_wheelbase_m = rnd.uniform(0.1, 0.5) * p.footprint_length_m;
  p.half_track_m = rnd.uniform(0.1, 0.5) * p.footprint_width_m;
  p.mass_kg = rnd.uniform(5, 500);
  p.yaw_inertia_kgm2 = p.mass_kg * rnd.uniform(0.01, 1.0);
  p.wheel_inertia_kgm2 = rnd.uniform(0.001, 0.1);
  p.max_wheel_torque_Nm = rnd.uniform(1, 50);
  // At least the friction that keeps the top speed τ_max r / μ_k within validate()'s 50 m/s.
  p.wheel_friction_Nms = std::max(rnd.uniform(0.05, 5), p.max_wheel_torque_Nm * p.wheel_radius_m / 45.0);
  return p;
}

double log_uniform(test::Random& rnd, double lo, double hi) {
  return std::exp(rnd.uniform(std::log(lo), std::log(hi)));
}

// Any parameter set validate() accepts: each field log-uniform over its whole allowed range,
// redrawn until the combination (wheels under the footprint, top speed) is accepted too.
RobotParameters random_parameters_full_range(test::Random& rnd) {
  for (;;) {
    RobotParameters p;
    p.wheel_radius_m = log_uniform(rnd, 0.005, 2.0);
    p.footprint_length_m = log_uniform(rnd, 0.01, 50.0);
    p.footprint_width_m = log_uniform(rnd, 0.01, 50.0);
    p.footprint_height_m = log_uniform(rnd, 0.01, 50.0);
    p.half_wheelbase_m = log_uniform(rnd, 0.01, 10.0);
    p.half_track_m = log_uniform(rnd, 0.01, 10.0);
    p.mass_kg = log_uniform(rnd, 0.05, 1e5);
    p.yaw_inertia_kgm2 = log_uniform(rnd, 1e-6, 1e7);
    p.wheel_inertia_kgm2 = log_uniform(rnd, 1e-8, 1e3);
    p.wheel_friction_Nms = log_uniform(rnd, 1e-4, 1e5);
    p.max_wheel_torque_Nm = log_uniform(rnd, 1e-4, 1e5);
    p.torque_constant_NmA = log_uniform(rnd, 1e-4, 1e4);
    try {
      validate(p, "random");
      return p;
    } catch (const Error&) {
    }
  }
}

TEST(Dynamics, EnergyNeverGrowsWithZeroTorque) {
  // Coriolis terms do no work and friction dissipates: E(t+h) ≤ E(t) at every step.
  test::Random rnd;
  for (int c = 0; c < test::case_count(50); ++c) {
    const MecanumModel model(random_parameters(rnd));
    const double yaw_rate = model.max_yaw_rate_radps();
    RobotState s{{0, 0, rnd.uniform(-3, 3)},
                 {rnd.uniform(-2, 2), rnd.uniform(-2, 2), rnd.uniform(-yaw_rate, yaw_rate)}};
    const double h = 0.5 * model.max_stable_step_s();
    double energy = model.kinetic_energy(to_vector(s.twist));
    for (int k = 0; k < 400; ++k) {
      s = integrate_rk4(model, s, WheelVector::Zero(), h);
      const double next = model.kinetic_energy(to_vector(s.twist));
      ASSERT_LE(next, energy * (1 + 1e-12) + 1e-15) << "case " << c << " step " << k;
      energy = next;
    }
  }
}

TEST(Dynamics, ConstantTorqueReachesPredictedSteadyVelocity) {
  // Forward drive τ = c (1, 1, −1, −1): F_x = 4c/r against damping 4μ/r², so v_x → c r / μ.
  const RobotParameters p;
  const MecanumModel model(p);
  const double c = 3.0;
  const WheelVector tau(c, c, -c, -c);
  RobotState s;
  for (int k = 0; k < 4000; ++k) s = integrate_rk4(model, s, tau, 0.005);  // 20 s ≫ time constant 0.4 s
  EXPECT_NEAR(s.twist.vx_mps, c * p.wheel_radius_m / p.wheel_friction_Nms, 1e-9);
  EXPECT_NEAR(s.twist.vy_mps, 0.0, 1e-12);
  EXPECT_NEAR(s.twist.omega_radps, 0.0, 1e-12);
  EXPECT_TRUE(to_vector(s.twist).isApprox(model.steady_twist(tau), 1e-9));
  // Pure spin τ = c (1,1,1,1): M_z = 4 c L / r against 4 μ L² / r², so ω → c r / (μ L).
  RobotState spin;
  for (int k = 0; k < 4000; ++k) spin = integrate_rk4(model, spin, WheelVector::Constant(c), 0.005);
  EXPECT_NEAR(spin.twist.omega_radps, c * p.wheel_radius_m / (p.wheel_friction_Nms * p.lever_arm_m()), 1e-9);
}

TEST(Dynamics, ForwardTwistAtNinetyDegreesMovesPlusY) {
  const MecanumModel model{RobotParameters{}};
  RobotState s{{0, 0, std::numbers::pi / 2}, {1.0, 0, 0}};
  // τ = (μ_k / r)(1, 1, −1, −1) holds v_x = 1 m/s against friction.
  const double c = model.parameters().wheel_friction_Nms / model.parameters().wheel_radius_m;
  const WheelVector hold(c, c, -c, -c);
  for (int k = 0; k < 100; ++k) s = integrate_rk4(model, s, hold, 0.01);
  EXPECT_NEAR(s.pose.x_m, 0.0, 1e-9);
  EXPECT_NEAR(s.pose.y_m, 1.0, 1e-9);
}

TEST(Dynamics, WheelSpaceFormAgreesWhenNotRotating) {
  // The paper's form M ω̇ + D ω = τ, restricted to the no-slip range ω = J⁺ ξ̇ (the fourth
  // wheel mode is a constraint force), gives the same body acceleration as the 3-DOF model
  // when ω_z = 0, i.e. without rotating-frame terms.
  test::Random rnd;
  for (int c = 0; c < test::case_count(500); ++c) {
    const MecanumModel model(random_parameters(rnd));
    const BodyVector twist(rnd.uniform(-2, 2), rnd.uniform(-2, 2), 0.0);
    const WheelVector tau(rnd.uniform(-5, 5), rnd.uniform(-5, 5), rnd.uniform(-5, 5), rnd.uniform(-5, 5));
    const auto& jinv = model.inverse_jacobian();
    const Eigen::Matrix4d m_wheel = model.wheel_space_mass_matrix();
    const Eigen::Matrix4d d_wheel = model.parameters().wheel_friction_Nms * Eigen::Matrix4d::Identity();
    const Eigen::Matrix3d reduced_mass = jinv.transpose() * m_wheel * jinv;
    const BodyVector wheel_form = reduced_mass.lu().solve(jinv.transpose() * (tau - d_wheel * jinv * twist));
    const BodyVector body_form = model.body_acceleration(twist, tau);
    EXPECT_LT((wheel_form - body_form).cwiseAbs().maxCoeff(), 1e-9 * (1 + body_form.norm()));
  }
}

TEST(Dynamics, RefusesUnstableOrInvalidStep) {
  const MecanumModel model{RobotParameters{}};
  const RobotState s;
  EXPECT_NO_THROW((void)integrate_rk4(model, s, WheelVector::Zero(), model.max_stable_step_s()));
  EXPECT_THROW((void)integrate_rk4(model, s, WheelVector::Zero(), 1.01 * model.max_stable_step_s()), Error);
  EXPECT_THROW((void)integrate_rk4(model, s, WheelVector::Zero(), 0.0), Error);
  EXPECT_THROW((void)integrate_rk4(model, s, WheelVector::Zero(), std::nan("")), Error);
}

TEST(Dynamics, StableStepStaysFiniteOverRandomParameters) {
  test::Random rnd;
  for (int c = 0; c < test::case_count(100); ++c) {
    const MecanumModel model(random_parameters(rnd));
    RobotState s{{0, 0, 0}, {1, -1, 0}};
    const WheelVector tau = WheelVector::Constant(model.parameters().max_wheel_torque_Nm);
    for (int k = 0; k < 2000; ++k) s = integrate_rk4(model, s, tau, model.max_stable_step_s());
    EXPECT_TRUE(std::isfinite(s.pose.x_m) && std::isfinite(s.twist.vx_mps) && std::isfinite(s.twist.omega_radps));
  }
}

// Over the whole parameter range validate() accepts, any step in (0, max_stable_step_s()],
// random poses and twists, random torques within ±τ_max and any fault set (failed wheels
// unactuated, even uncontrollable sets), the state stays finite and bounded.
TEST(Dynamics, IntegrationStaysFiniteOverTheWholeAllowedRange) {
  test::Random rnd;
  int simulated = 0;
  for (int c = 0; c < test::case_count(300); ++c) {
    const RobotParameters p = random_parameters_full_range(rnd);
    std::optional<MecanumModel> built;
    try {
      built.emplace(p);
    } catch (const Error& e) {  // a robot too stiff to simulate is refused, and only that
      ASSERT_NE(std::string(e.what()).find("too stiff to simulate"), std::string::npos) << e.what();
      continue;
    }
    const MecanumModel& model = *built;
    ++simulated;
    const double top_speed_mps = p.max_wheel_torque_Nm * p.wheel_radius_m / p.wheel_friction_Nms;
    const int failed_mask = rnd.integer(0, 15);
    RobotState s{{rnd.uniform(-1e3, 1e3), rnd.uniform(-1e3, 1e3), rnd.uniform(-10, 10)},
                 {rnd.uniform(-1, 1) * top_speed_mps, rnd.uniform(-1, 1) * top_speed_mps,
                  rnd.uniform(-1, 1) * model.max_yaw_rate_radps()}};
    const double initial_energy = model.kinetic_energy(to_vector(s.twist));
    for (int k = 0; k < 500; ++k) {
      WheelVector tau;
      for (int w = 0; w < 4; ++w) {
        tau[w] = (failed_mask >> w & 1) != 0 ? 0.0 : rnd.uniform(-1, 1) * p.max_wheel_torque_Nm;
      }
      s = integrate_rk4(model, s, tau, rnd.uniform(0.01, 1.0) * model.max_stable_step_s());
    }
    SCOPED_TRACE(::testing::Message() << "case " << c << ": r " << p.wheel_radius_m << " m " << p.mass_kg << " mu "
                                      << p.wheel_friction_Nms << " tau " << p.max_wheel_torque_Nm << " step "
                                      << model.max_stable_step_s() << " faults " << failed_mask);
    ASSERT_TRUE(std::isfinite(s.pose.x_m) && std::isfinite(s.pose.y_m) && std::isfinite(s.pose.theta_rad));
    ASSERT_TRUE(std::isfinite(s.twist.vx_mps) && std::isfinite(s.twist.vy_mps) && std::isfinite(s.twist.omega_radps));
    // Power in Σ τ_i ω_i is below the loss μ Σ ω_i² once ‖ω‖ > 2 τ_max / μ_k (the rotating-frame
    // terms do no work), so E never exceeds max(E₀, ½ λ (2 τ_max / μ_k)²), λ the largest
    // generalized eigenvalue of (M_b, J⁺ᵀJ⁺).
    const Eigen::Matrix3d wheel_metric = model.inverse_jacobian().transpose() * model.inverse_jacobian();
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> eig(model.body_mass_matrix(), wheel_metric,
                                                                         Eigen::EigenvaluesOnly);
    const double wheel_speed_bound = 2.0 * p.max_wheel_torque_Nm / p.wheel_friction_Nms;
    const double energy_bound = 0.5 * eig.eigenvalues().maxCoeff() * wheel_speed_bound * wheel_speed_bound;
    EXPECT_LE(model.kinetic_energy(to_vector(s.twist)), 1.01 * std::max(initial_energy, energy_bound));
    EXPECT_LE(std::abs(s.twist.omega_radps), 1.05 * model.max_yaw_rate_radps());
  }
  EXPECT_GT(simulated, test::case_count(300) / 2);
}

TEST(Dynamics, TorqueLimits) {
  RobotParameters p;
  p.max_wheel_torque_Nm = 5;
  p.max_wheel_speed_radps = 10;
  const WheelVector limited = limit_torques(WheelVector(7, -9, 2, 4), WheelVector(0, 0, 11, -12), p);
  // Saturated to ±5; wheel 3 is over speed and pushed further → 0; wheel 4 is braked → kept.
  EXPECT_TRUE(limited.isApprox(WheelVector(5, -5, 0, 4)));
}

// Below 10 µs a run would take millions of sub-steps per simulated second: such a robot is
// refused with the parameters that make it stiff. Above it, the default step follows the
// robot: equal sub-steps of a control period, none longer than 10 ms or its stable step.
TEST(Dynamics, StiffRobotIsRefusedAndTheDefaultStepFollowsTheRobot) {
  RobotParameters stiff = load_robot_parameters(test::source_path("robot/edu_mecanum_small.yaml"));
  stiff.mass_kg = 0.1;  // grams typed as kilograms: 0.1 kg, 1e-7 kg m² wheels against 50 N m s
  stiff.yaw_inertia_kgm2 = 1e-5;
  stiff.wheel_inertia_kgm2 = 1e-7;
  stiff.wheel_friction_Nms = 50.0;
  stiff.max_wheel_torque_Nm = 40.0;
  try {
    (void)MecanumModel(stiff);
    FAIL() << "a robot with a stable step below 10 us was accepted";
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const char* field : {"too stiff", "wheel_inertia_kgm2", "wheel_friction_Nms", "max_wheel_torque_Nm"}) {
      EXPECT_NE(message.find(field), std::string::npos) << message;
    }
  }
  const MecanumModel omnirob(load_robot_parameters());
  EXPECT_DOUBLE_EQ(integration_step_s(omnirob, 0.02), 0.01);  // 10 ms: below its 77 ms stable step
  const MecanumModel fast(load_robot_parameters(test::source_path("robot/kuka_youbot_base_like.yaml")));
  ASSERT_LT(fast.max_stable_step_s(), 0.01);
  const double step = integration_step_s(fast, 0.02);
  EXPECT_LE(step, fast.max_stable_step_s());
  EXPECT_NEAR(0.02 / step, std::round(0.02 / step), 1e-9);  // the period split evenly
  EXPECT_GT(step, 0.5 * fast.max_stable_step_s());           // into as few steps as it allows
  EXPECT_DOUBLE_EQ(integration_step_s(fast, 0.02, 0.5 * fast.max_stable_step_s()), 0.5 * fast.max_stable_step_s());
  EXPECT_THROW((void)integration_step_s(fast, 0.02, 1.01 * fast.max_stable_step_s()), Error);
  EXPECT_THROW((void)integration_step_s(fast, 0.02, -1.0), Error);
}

}  // namespace
}  // namespace faultnav
