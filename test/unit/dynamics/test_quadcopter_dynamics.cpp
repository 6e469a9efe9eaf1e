#include <gtest/gtest.h>

#include <cmath>

#include "agri_fly/common/random.h"
#include "agri_fly/dynamics/quadcopter_dynamics.h"

using namespace agri_fly;

namespace {
AirframeParams largeQuad() { return loadAirframeUrdf(std::string(AGRI_FLY_SOURCE_DIR) + "/models/large_quad.urdf"); }

RigidBodyState at(const Eigen::Vector3d& p) {
  RigidBodyState s;
  s.position_m = p;
  return s;
}
}  // namespace

TEST(QuadcopterDynamics, HoverAtAnalyticRotorSpeedHoldsAltitude) {
  const AirframeParams a = largeQuad();
  QuadcopterDynamics dyn(a, DynamicsParams());
  const double w_hover = a.hoverRotorSpeed_radps(kGravity);
  // sqrt(m g / sum k_f), in closed form for four equal rotors.
  EXPECT_NEAR(w_hover, std::sqrt(0.76 * kGravity / (4 * 7.64e-6)), 1e-9);
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(4, w_hover);
  dyn.reset(at({0, 0, 3}), w);
  dyn.setRotorSpeedCommands(w);
  for (int i = 0; i < 10000; ++i) dyn.step(0.001);
  EXPECT_NEAR(dyn.state().position_m.z(), 3.0, 1e-6);
  EXPECT_LT(dyn.state().velocity_mps.norm(), 1e-6);
  EXPECT_LT(dyn.state().angular_velocity_radps.norm(), 1e-9);
  EXPECT_FALSE(dyn.onGround());
}

TEST(QuadcopterDynamics, FreeFallMatchesGravity) {
  const AirframeParams a = largeQuad();
  DynamicsParams p;
  QuadcopterDynamics dyn(a, p);
  AirframeParams no_drag = a;
  no_drag.linear_drag_N_per_mps = 0.0;
  QuadcopterDynamics vacuum(no_drag, p);
  vacuum.reset(at({0, 0, 20}));
  for (int i = 0; i < 1500; ++i) vacuum.step(0.001);
  const double t = 1.5;
  EXPECT_NEAR(vacuum.state().position_m.z(), 20.0 - 0.5 * kGravity * t * t, 1e-9);
  EXPECT_NEAR(vacuum.state().velocity_mps.z(), -kGravity * t, 1e-9);
  EXPECT_NEAR(vacuum.state().acceleration_mps2.z(), -kGravity, 1e-12);
  // With linear drag: v(t) = -(m g / c)(1 - exp(-c t / m)), closed form.
  dyn.reset(at({0, 0, 20}));
  for (int i = 0; i < 1500; ++i) dyn.step(0.001);
  const double c = a.linear_drag_N_per_mps, m = a.mass_kg;
  EXPECT_NEAR(dyn.state().velocity_mps.z(), -(m * kGravity / c) * (1 - std::exp(-c * t / m)), 1e-9);
}

TEST(QuadcopterDynamics, TorqueFreeSpinConservesMomentumAndEnergy) {
  AirframeParams a = largeQuad();
  a.linear_drag_N_per_mps = 0.0;
  a.angular_drag_Nm_per_radps = 0.0;
  // Asymmetric inertia so the motion is a genuine tumble (not a steady spin).
  a.inertia_kgm2.diagonal() << 3e-3, 5e-3, 8e-3;
  DynamicsParams p;
  p.gravity_mps2 = 0.0;
  p.ground_enabled = false;
  QuadcopterDynamics dyn(a, p);
  RigidBodyState s;
  s.angular_velocity_radps = Eigen::Vector3d(3.0, 0.1, -2.0);  // near the unstable intermediate axis
  dyn.reset(s);  // rotors at rest: no thrust, no rotor momentum
  const Eigen::Vector3d h0 = dyn.angularMomentumWorld();
  const double e0 = dyn.kineticEnergy_J();
  for (int i = 0; i < 10000; ++i) dyn.step(0.001);
  EXPECT_GT((dyn.state().angular_velocity_radps - s.angular_velocity_radps).norm(), 0.1);  // it really tumbled
  EXPECT_LT((dyn.angularMomentumWorld() - h0).norm() / h0.norm(), 1e-8);
  EXPECT_LT(std::abs(dyn.kineticEnergy_J() - e0) / e0, 1e-8);
}

TEST(QuadcopterDynamics, RotorStepFollowsFirstOrderLag) {
  const AirframeParams a = largeQuad();
  QuadcopterDynamics dyn(a, DynamicsParams());
  const double w0 = 300.0, w1 = 700.0, tau = a.rotors[0].time_constant_up_s;
  dyn.reset(at({0, 0, 50}), Eigen::VectorXd::Constant(4, w0));
  dyn.setRotorSpeedCommands(Eigen::VectorXd::Constant(4, w1));
  for (int i = 1; i <= 100; ++i) {
    dyn.step(0.001);
    const double expected = w1 + (w0 - w1) * std::exp(-i * 0.001 / tau);
    ASSERT_NEAR(dyn.rotorSpeeds_radps()[0], expected, 1e-5) << "step " << i;  // RK4 error ~(h/tau)^5/120
  }
  // Commands are clamped to the rotor's speed range.
  dyn.setRotorSpeedCommands(Eigen::VectorXd::Constant(4, 1e6));
  EXPECT_DOUBLE_EQ(dyn.rotorSpeedCommands_radps()[0], a.rotors[0].max_speed_radps);
  dyn.setRotorSpeedCommands(Eigen::VectorXd::Constant(4, std::nan("")));
  EXPECT_DOUBLE_EQ(dyn.rotorSpeedCommands_radps()[0], a.rotors[0].min_speed_radps);
}

TEST(QuadcopterDynamics, DifferentialThrustProducesExpectedTorques) {
  const AirframeParams a = largeQuad();
  QuadcopterDynamics dyn(a, DynamicsParams());
  RigidBodyState s;
  // Only the CCW rotors spin: net yaw torque is clockwise (-z) and equals 2 k_q w^2.
  Eigen::VectorXd w(4);
  w << 500, 500, 0, 0;
  const Wrench f = dyn.wrench(s, w);
  EXPECT_NEAR(f.torque_body_Nm.z(), -2 * a.rotors[0].torque_coefficient * 500 * 500, 1e-12);
  // Front-right rotor alone: r x F lifts the nose (-y torque) and the right side (-x torque).
  w << 500, 0, 0, 0;
  const Wrench g = dyn.wrench(s, w);
  const double f0 = a.rotors[0].thrust_coefficient * 500 * 500;
  EXPECT_NEAR(g.torque_body_Nm.x(), a.rotors[0].position_m.y() * f0, 1e-12);
  EXPECT_NEAR(g.torque_body_Nm.y(), -a.rotors[0].position_m.x() * f0, 1e-12);
  EXPECT_LT(g.torque_body_Nm.x(), 0.0);
  EXPECT_LT(g.torque_body_Nm.y(), 0.0);
}

TEST(QuadcopterDynamics, NeverGoesBelowTheGround) {
  const AirframeParams a = largeQuad();
  QuadcopterDynamics dyn(a, DynamicsParams());
  Random rng(3);
  double max_impact = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    RigidBodyState s = at({0, 0, rng.uniform(0.5, 10.0)});
    s.velocity_mps = Eigen::Vector3d(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-20, 0));
    s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(rng.uniform(-1, 1), Eigen::Vector3d::UnitX()));
    dyn.reset(s);
    for (int i = 0; i < 4000; ++i) {
      Eigen::VectorXd cmd = Eigen::VectorXd::Constant(4, rng.uniform(0, 500));
      dyn.setRotorSpeedCommands(cmd);
      dyn.step(0.001);
      max_impact = std::max(max_impact, dyn.lastImpactSpeed_mps());
      ASSERT_GE(dyn.state().position_m.z(), a.landing_gear_height_m - 1e-12);
    }
    EXPECT_TRUE(dyn.onGround());
    EXPECT_EQ(dyn.state().velocity_mps.norm(), 0.0);
  }
  EXPECT_GT(max_impact, 5.0);
}

TEST(QuadcopterDynamics, RestsOnGroundAndTakesOff) {
  const AirframeParams a = largeQuad();
  QuadcopterDynamics dyn(a, DynamicsParams());
  dyn.reset(at({1, 2, 0}));
  EXPECT_TRUE(dyn.onGround());
  EXPECT_DOUBLE_EQ(dyn.state().position_m.z(), a.landing_gear_height_m);
  for (int i = 0; i < 500; ++i) dyn.step(0.001);
  EXPECT_DOUBLE_EQ(dyn.state().position_m.z(), a.landing_gear_height_m);
  const double w_up = 1.2 * a.hoverRotorSpeed_radps(kGravity);
  dyn.setRotorSpeedCommands(Eigen::VectorXd::Constant(4, w_up));
  for (int i = 0; i < 1000; ++i) dyn.step(0.001);
  EXPECT_FALSE(dyn.onGround());
  EXPECT_GT(dyn.state().position_m.z(), a.landing_gear_height_m + 0.3);
}

TEST(QuadcopterDynamics, RejectsOversizedSteps) {
  QuadcopterDynamics dyn(largeQuad(), DynamicsParams());
  EXPECT_THROW(dyn.step(0.002), std::invalid_argument);
  EXPECT_THROW(dyn.step(0.0), std::invalid_argument);
  EXPECT_THROW(dyn.setRotorSpeedCommands(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}
