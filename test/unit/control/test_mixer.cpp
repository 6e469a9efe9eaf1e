// Mixer: allocation round trips against the dynamics' own wrench, and the saturation priorities.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "agri_fly/common/random.h"
#include "agri_fly/control/mixer.h"
#include "agri_fly/dynamics/quadcopter_dynamics.h"

namespace agri_fly {
namespace {

AirframeParams loadModel(const std::string& name) {
  return loadAirframeUrdf(std::string(AGRI_FLY_SOURCE_DIR) + "/models/" + name + ".urdf");
}

// A flat hexarotor with alternating spins: more rotors than wrench axes, so the mixer must use
// the pseudo-inverse.
AirframeParams hexarotor() {
  AirframeParams a = loadModel("large_quad");
  const RotorParams templ = a.rotors.front();
  a.rotors.clear();
  for (int i = 0; i < 6; ++i) {
    RotorParams r = templ;
    r.name = "rotor_" + std::to_string(i);
    const double angle = M_PI / 6.0 + i * M_PI / 3.0;
    r.position_m = Eigen::Vector3d(0.2 * std::cos(angle), 0.2 * std::sin(angle), 0.03);
    r.spin_direction = (i % 2 == 0) ? 1 : -1;
    a.rotors.push_back(r);
  }
  return a;
}

bool inBounds(const Mixer& m, const Eigen::VectorXd& f, double tol) {
  return ((f - m.minThrusts_N()).array() >= -tol).all() && ((m.maxThrusts_N() - f).array() >= -tol).all();
}

class MixerRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(MixerRoundTrip, UnsaturatedCommandsAreReproducedByTheDynamics) {
  const AirframeParams airframe = GetParam() == "hexa" ? hexarotor() : loadModel(GetParam());
  const Mixer mixer(airframe);
  DynamicsParams dp;
  dp.gravity_mps2 = 0.0;  // so the dynamics' force is thrust alone
  const QuadcopterDynamics dynamics(airframe, dp);
  const double n = static_cast<double>(airframe.rotors.size());
  const double f_lo = mixer.minThrusts_N().maxCoeff(), f_hi = mixer.maxThrusts_N().minCoeff();
  const double arm = airframe.rotors.front().position_m.head<2>().norm();
  const double kappa = airframe.rotors.front().torque_coefficient / airframe.rotors.front().thrust_coefficient;
  Random rng(42);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Mid-range thrust with torques that need at most a fifth of the per-rotor headroom.
    const double thrust = n * rng.uniform(f_lo + 0.3 * (f_hi - f_lo), f_lo + 0.7 * (f_hi - f_lo));
    const double margin = 0.2 * (f_hi - f_lo);
    const Eigen::Vector3d torque(rng.symmetric(margin * arm), rng.symmetric(margin * arm), rng.symmetric(margin * kappa));
    const MixerOutput out = mixer.mix(thrust, torque);
    ASSERT_EQ(out.yaw_scale, 1.0);
    ASSERT_EQ(out.roll_pitch_scale, 1.0);
    ASSERT_FALSE(out.thrust_clamped);
    // The truth is the lead's dynamics model, not the mixer's own allocation matrix.
    const Wrench w = dynamics.wrench(RigidBodyState(), out.rotor_speeds_radps);
    EXPECT_NEAR(w.force_world_N.z(), thrust, 1e-9 * thrust);
    EXPECT_NEAR(w.force_world_N.head<2>().norm(), 0.0, 1e-12);
    EXPECT_LT((w.torque_body_Nm - torque).norm(), 1e-9 * (1.0 + torque.norm()));
    ++checked;
  }
  EXPECT_EQ(checked, 200);
}

INSTANTIATE_TEST_SUITE_P(Airframes, MixerRoundTrip, ::testing::Values("large_quad", "mini_quad", "hexa"));

TEST(Mixer, HoverThrustGivesTheAnalyticHoverSpeed) {
  const AirframeParams a = loadModel("large_quad");
  const Mixer mixer(a);
  const MixerOutput out = mixer.mix(a.mass_kg * kGravity, Eigen::Vector3d::Zero());
  const double hover = std::sqrt(a.mass_kg * kGravity / (4.0 * a.rotors[0].thrust_coefficient));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.rotor_speeds_radps[i], hover, 1e-9);
  EXPECT_NEAR(hover, a.hoverRotorSpeed_radps(kGravity), 1e-9);
}

TEST(Mixer, YawIsGivenUpFirst) {
  const AirframeParams a = loadModel("large_quad");
  const Mixer mixer(a);
  const double thrust = a.mass_kg * kGravity;
  const Eigen::Vector3d torque(0.05, -0.03, 5.0);  // far more yaw than the rotors can give
  const MixerOutput out = mixer.mix(thrust, torque);
  EXPECT_FALSE(out.thrust_clamped);
  EXPECT_EQ(out.roll_pitch_scale, 1.0);
  EXPECT_GT(out.yaw_scale, 0.0);
  EXPECT_LT(out.yaw_scale, 1.0);
  EXPECT_NEAR(out.thrust_N, thrust, 1e-9);
  EXPECT_NEAR(out.torque_body_Nm.x(), torque.x(), 1e-9);
  EXPECT_NEAR(out.torque_body_Nm.y(), torque.y(), 1e-9);
  EXPECT_NEAR(out.torque_body_Nm.z(), out.yaw_scale * torque.z(), 1e-9);
  EXPECT_TRUE(inBounds(mixer, out.rotor_thrusts_N, 1e-9));
  // Maximal: a little more yaw than kept would put some rotor out of range.
  const Eigen::Vector4d more(thrust, torque.x(), torque.y(), (out.yaw_scale + 1e-6) * torque.z());
  EXPECT_FALSE(inBounds(mixer, mixer.inverseAllocation() * more, 1e-12));
}

TEST(Mixer, RollPitchIsScaledKeepingItsDirectionBeforeThrustIsTouched) {
  const AirframeParams a = loadModel("large_quad");
  const Mixer mixer(a);
  const double thrust = a.mass_kg * kGravity;
  const Eigen::Vector3d torque(3.0, 1.5, 0.2);
  const MixerOutput out = mixer.mix(thrust, torque);
  EXPECT_FALSE(out.thrust_clamped);
  EXPECT_EQ(out.yaw_scale, 0.0);
  EXPECT_GT(out.roll_pitch_scale, 0.0);
  EXPECT_LT(out.roll_pitch_scale, 1.0);
  EXPECT_NEAR(out.thrust_N, thrust, 1e-9);
  EXPECT_NEAR(out.torque_body_Nm.x(), out.roll_pitch_scale * 3.0, 1e-9);
  EXPECT_NEAR(out.torque_body_Nm.y(), out.roll_pitch_scale * 1.5, 1e-9);
  EXPECT_NEAR(out.torque_body_Nm.z(), 0.0, 1e-9);
  EXPECT_TRUE(inBounds(mixer, out.rotor_thrusts_N, 1e-9));
  const Eigen::Vector4d more(thrust, (out.roll_pitch_scale + 1e-6) * 3.0, (out.roll_pitch_scale + 1e-6) * 1.5, 0.0);
  EXPECT_FALSE(inBounds(mixer, mixer.inverseAllocation() * more, 1e-12));
}

TEST(Mixer, ThrustOutOfReachIsClampedToTheRotorLimits) {
  const AirframeParams a = loadModel("large_quad");
  const Mixer mixer(a);
  const MixerOutput high = mixer.mix(10.0 * a.totalMaxThrust_N(), Eigen::Vector3d(0.1, 0.0, 0.1));
  EXPECT_TRUE(high.thrust_clamped);
  EXPECT_NEAR(high.thrust_N, a.totalMaxThrust_N(), 1e-9);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(high.rotor_speeds_radps[i], a.rotors[i].max_speed_radps, 1e-9);

  const MixerOutput low = mixer.mix(0.0, Eigen::Vector3d(0.1, 0.0, 0.1));
  EXPECT_TRUE(low.thrust_clamped);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(low.rotor_speeds_radps[i], a.rotors[i].min_speed_radps, 1e-9);
}

TEST(Mixer, NonFiniteCommandsGiveSafeSpeeds) {
  const AirframeParams a = loadModel("large_quad");
  const Mixer mixer(a);
  const MixerOutput out = mixer.mix(std::nan(""), Eigen::Vector3d(std::nan(""), 0.0, 0.0));
  ASSERT_TRUE(out.rotor_speeds_radps.allFinite());
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(out.rotor_speeds_radps[i], a.rotors[i].min_speed_radps);
    EXPECT_LE(out.rotor_speeds_radps[i], a.rotors[i].max_speed_radps);
  }
}

TEST(Mixer, RejectsAirframesItCannotControl) {
  AirframeParams collinear = loadModel("large_quad");
  for (auto& r : collinear.rotors) r.position_m.y() = 0.0;  // all on the x axis: no roll torque
  EXPECT_NE(Mixer::check(collinear).find("cannot produce"), std::string::npos);
  EXPECT_THROW(Mixer{collinear}, std::invalid_argument);

  AirframeParams no_thrust = loadModel("large_quad");
  no_thrust.rotors[2].thrust_coefficient = 0.0;
  EXPECT_NE(Mixer::check(no_thrust).find("rotor 2"), std::string::npos);

  AirframeParams none = loadModel("large_quad");
  none.rotors.clear();
  EXPECT_EQ(Mixer::check(none), "airframe has no rotors");
  EXPECT_EQ(Mixer::check(loadModel("large_quad")), "");
}

}  // namespace
}  // namespace agri_fly
