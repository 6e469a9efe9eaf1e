// The controller's stages against closed-form expectations, its arming logic, and its config.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/control/cascaded_controller.h"

namespace agri_fly {
namespace {

const std::string kSource = AGRI_FLY_SOURCE_DIR;

AirframeParams largeQuad() { return loadAirframeUrdf(kSource + "/models/large_quad.urdf"); }

RigidBodyState hoverState(const Eigen::Vector3d& p) {
  RigidBodyState s;
  s.position_m = p;
  return s;
}

// A trajectory that sits at p for `duration_s` starting at t0 (yaw given).
PolynomialTrajectory holdAt(const Eigen::Vector3d& p, double t0, double duration_s, double yaw = 0.0) {
  return PolynomialTrajectory(t0, {PolynomialTrajectory::quinticRestToRest(p, p, yaw, yaw, duration_s)});
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Controller, HoverWithNoErrorCommandsWeightAndNoTorque) {
  const AirframeParams a = largeQuad();
  CascadedController c(ControllerParams(), a);
  ASSERT_EQ(c.setTrajectory(holdAt({0, 0, 2}, 0.0, 5.0)), "");
  const ControlOutput out = c.update(1.0, hoverState({0, 0, 2}));
  ASSERT_TRUE(out.armed);
  EXPECT_NEAR(out.collective_thrust_N, a.mass_kg * kGravity, 1e-9);
  EXPECT_LT(out.torque_body_Nm.norm(), 1e-12);
  EXPECT_LT(out.desired_body_rates_radps.norm(), 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.mixer.rotor_speeds_radps[i], a.hoverRotorSpeed_radps(kGravity), 1e-6);
}

TEST(Controller, PositionLoopIsAPdWithTheConfiguredPoles) {
  ControllerParams p;
  p.drag_compensation = false;
  CascadedController c(p, largeQuad());
  TrajectoryPoint ref;
  ref.position_m = {1.0, -0.5, 2.0};
  ref.velocity_mps = {0.2, 0.0, 0.0};
  ref.acceleration_mps2 = {0.3, 0.1, -0.2};
  RigidBodyState s = hoverState({0.9, -0.4, 2.05});
  s.velocity_mps = {0.0, 0.1, 0.0};
  const ThrustCommand t = c.positionLoop(ref, s);
  // wn = 2, zeta = 0.7: kp = 4, kd = 2.8.
  const Eigen::Vector3d expected = ref.acceleration_mps2 + 2.8 * (ref.velocity_mps - s.velocity_mps) +
                                   4.0 * (ref.position_m - s.position_m);
  EXPECT_FALSE(t.clamped);
  EXPECT_LT((t.commanded_acceleration_mps2 - expected).norm(), 1e-12);
  EXPECT_NEAR(t.proper_acceleration_mps2.z(), expected.z() + kGravity, 1e-12);
}

TEST(Controller, DragCompensationCancelsTheAirframesDrag) {
  const AirframeParams a = largeQuad();
  CascadedController c(ControllerParams(), a);
  TrajectoryPoint ref;
  ref.velocity_mps = {2.0, 0.0, 0.0};
  RigidBodyState s;
  s.velocity_mps = ref.velocity_mps;
  const ThrustCommand t = c.positionLoop(ref, s);
  EXPECT_NEAR(t.commanded_acceleration_mps2.x(), a.linear_drag_N_per_mps * 2.0 / a.mass_kg, 1e-12);
}

TEST(Controller, AccelerationClampsKeepVerticalPushAndBoundTheNorm) {
  CascadedController c(ControllerParams(), largeQuad());
  TrajectoryPoint ref;
  ref.position_m = {100.0, 0.0, -100.0};  // far ahead and far below: wants to dive sideways
  const ThrustCommand t = c.positionLoop(ref, RigidBodyState());
  EXPECT_TRUE(t.clamped);
  EXPECT_NEAR(t.proper_acceleration_mps2.z(), 0.5 * kGravity, 1e-12);
  EXPECT_NEAR(t.proper_acceleration_mps2.norm(), 20.0, 1e-9);
  EXPECT_GT(t.proper_acceleration_mps2.x(), 0.0);
  EXPECT_NEAR(t.proper_acceleration_mps2.y(), 0.0, 1e-12);
}

TEST(Controller, AttitudeFromThrustPointsZAlongThrustAndXAlongYaw) {
  const Eigen::Vector3d f(1.0, 2.0, 9.0);
  const Eigen::Quaterniond q = CascadedController::attitudeFromThrust(f, 0.7);
  EXPECT_LT((q * Eigen::Vector3d::UnitZ() - f.normalized()).norm(), 1e-12);
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  // x lies in the vertical plane of the heading: perpendicular to the heading's normal.
  EXPECT_NEAR(x.dot(Eigen::Vector3d(-std::sin(0.7), std::cos(0.7), 0.0)), 0.0, 1e-12);
  EXPECT_GT(x.dot(Eigen::Vector3d(std::cos(0.7), std::sin(0.7), 0.0)), 0.0);
}

TEST(Controller, AttitudeLoopUsesTheTiltAndYawTimeConstants) {
  CascadedController c(ControllerParams(), largeQuad());
  const double roll = 0.2;
  const Eigen::Quaterniond rolled(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d w_tilt = c.attitudeLoop(rolled, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(w_tilt.x(), -roll / 0.08, 1e-9);
  EXPECT_NEAR(w_tilt.y(), 0.0, 1e-9);
  EXPECT_NEAR(w_tilt.z(), 0.0, 1e-9);

  const double yaw = 0.5;
  const Eigen::Quaterniond yawed(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d w_yaw = c.attitudeLoop(Eigen::Quaterniond::Identity(), yawed, Eigen::Vector3d::Zero());
  EXPECT_NEAR(w_yaw.z(), yaw / 0.40, 1e-9);
  EXPECT_NEAR(w_yaw.head<2>().norm(), 0.0, 1e-9);

  // A yaw error across +-pi takes the short way round.
  const Eigen::Quaterniond a(Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(-3.0, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(c.attitudeLoop(a, b, Eigen::Vector3d::Zero()).z(), (2.0 * M_PI - 6.0) / 0.40, 1e-9);
}

TEST(Controller, JerkFeedforwardMatchesTheTiltRateOfTheThrustAxis) {
  // At hover, a jerk j along x tilts the thrust axis at j/g about +y (pitch), j along y at -j/g about x.
  const Eigen::Vector3d f(0.0, 0.0, kGravity);
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d wx = CascadedController::feedforwardRates(level, f, Eigen::Vector3d(1.5, 0, 0), 0.0);
  EXPECT_NEAR(wx.y(), 1.5 / kGravity, 1e-12);
  EXPECT_NEAR(wx.x(), 0.0, 1e-12);
  const Eigen::Vector3d wy = CascadedController::feedforwardRates(level, f, Eigen::Vector3d(0, 1.5, 0), 0.3);
  EXPECT_NEAR(wy.x(), -1.5 / kGravity, 1e-12);
  EXPECT_NEAR(wy.z(), 0.3, 1e-12);

  // Brute force on a tilted thrust: the finite-difference derivative of the thrust axis.
  const Eigen::Vector3d f1(2.0, -1.0, 9.0), j(0.7, 0.4, -0.3);
  const double dt = 1e-6;
  const Eigen::Quaterniond q1 = CascadedController::attitudeFromThrust(f1, 0.4);
  const Eigen::Vector3d z_dot = ((f1 + j * dt).normalized() - (f1 - j * dt).normalized()) / (2 * dt);
  const Eigen::Vector3d w = CascadedController::feedforwardRates(q1, f1, j, 0.0);
  const Eigen::Vector3d predicted = q1 * w.cross(Eigen::Vector3d::UnitZ());
  EXPECT_LT((predicted - z_dot).norm(), 1e-6);
}

TEST(Controller, RateLoopIsInertiaTimesRateErrorOverTauPlusGyroscopicTerm) {
  const AirframeParams a = largeQuad();
  CascadedController c(ControllerParams(), a);
  const Eigen::Vector3d wd(1.0, -2.0, 0.5), w(0.5, 0.3, -0.2);
  const Eigen::Vector3d alpha((wd.x() - w.x()) / 0.04, (wd.y() - w.y()) / 0.04, (wd.z() - w.z()) / 0.20);
  const Eigen::Vector3d expected = a.inertia_kgm2 * alpha + w.cross(a.inertia_kgm2 * w);
  EXPECT_LT((c.rateLoop(wd, w) - expected).norm(), 1e-12);
}

TEST(Controller, IdlesUntilTheTrajectoryStartsThenArms) {
  const AirframeParams a = largeQuad();
  CascadedController c(ControllerParams(), a);
  const RigidBodyState ground = hoverState({0, 0, a.landing_gear_height_m});
  ControlOutput out = c.update(0.0, ground);  // no trajectory at all
  EXPECT_FALSE(out.armed);
  EXPECT_EQ(out.mixer.rotor_speeds_radps, c.idleRotorSpeeds());
  ASSERT_EQ(c.setTrajectory(holdAt({0, 0, 2}, 1.0, 3.0)), "");
  out = c.update(0.998, ground);
  EXPECT_FALSE(out.armed);
  EXPECT_EQ(out.mixer.rotor_speeds_radps[0], a.rotors[0].min_speed_radps);
  out = c.update(1.0, ground);
  EXPECT_TRUE(out.armed);
  EXPECT_GT(out.mixer.rotor_speeds_radps[0], a.hoverRotorSpeed_radps(kGravity));  // climbing to 2 m
}

TEST(Controller, ANewTrajectoryTakesOverOnlyFromItsStartTime) {
  CascadedController c(ControllerParams(), largeQuad());
  ASSERT_EQ(c.setTrajectory(holdAt({0, 0, 2}, 0.0, 10.0)), "");
  ASSERT_EQ(c.setTrajectory(holdAt({5, 0, 2}, 3.0, 10.0)), "");
  EXPECT_NEAR(c.update(2.9, hoverState({0, 0, 2})).reference.position_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(c.update(3.0, hoverState({0, 0, 2})).reference.position_m.x(), 5.0, 1e-12);
  // A later plan received with an earlier start supersedes a queued one.
  ASSERT_EQ(c.setTrajectory(holdAt({7, 0, 2}, 6.0, 10.0)), "");
  ASSERT_EQ(c.setTrajectory(holdAt({6, 0, 2}, 5.0, 10.0)), "");
  EXPECT_NEAR(c.update(5.5, hoverState({0, 0, 2})).reference.position_m.x(), 6.0, 1e-12);
  EXPECT_NEAR(c.update(6.5, hoverState({0, 0, 2})).reference.position_m.x(), 6.0, 1e-12);
}

TEST(Controller, RejectsInvalidTrajectoriesAndKeepsTheOldOne) {
  CascadedController c(ControllerParams(), largeQuad());
  ASSERT_EQ(c.setTrajectory(holdAt({1, 0, 2}, 0.0, 10.0)), "");
  PolynomialTrajectory bad = holdAt({9, 0, 2}, 0.5, 10.0);
  std::vector<PolynomialSegment> segments = bad.segments();
  segments[0].position_coefficients[1][2] = std::nan("");
  EXPECT_NE(c.setTrajectory(PolynomialTrajectory(0.5, segments)), "");
  EXPECT_NE(c.setTrajectory(PolynomialTrajectory()), "");
  EXPECT_NEAR(c.update(1.0, hoverState({1, 0, 2})).reference.position_m.x(), 1.0, 1e-12);
}

TEST(Controller, KeepsTheCurrentHeadingWhereTheTrajectoryHasNoYaw) {
  CascadedController c(ControllerParams(), largeQuad());
  PolynomialTrajectory with_yaw = holdAt({0, 0, 2}, 0.0, 1.0, 0.8);
  std::vector<PolynomialSegment> segments = holdAt({0, 0, 2}, 2.0, 1.0).segments();
  segments[0].yaw_coefficients.clear();
  ASSERT_EQ(c.setTrajectory(with_yaw), "");
  ASSERT_EQ(c.setTrajectory(PolynomialTrajectory(2.0, segments)), "");
  EXPECT_FALSE(trajectoryHasYawAt(c.activeTrajectory(), 2.5));
  EXPECT_NEAR(c.update(0.5, hoverState({0, 0, 2})).reference.yaw_rad, 0.8, 1e-12);
  EXPECT_NEAR(c.update(2.5, hoverState({0, 0, 2})).reference.yaw_rad, 0.8, 1e-12);
}

TEST(Controller, DisarmsAfterLandingUntilANewTrajectoryStarts) {
  const AirframeParams a = largeQuad();
  CascadedController c(ControllerParams(), a);
  const Eigen::Vector3d ground(0, 0, a.landing_gear_height_m);
  ASSERT_EQ(c.setTrajectory(holdAt(ground, 0.0, 1.0)), "");
  EXPECT_TRUE(c.update(0.5, hoverState(ground)).armed);
  EXPECT_TRUE(c.update(1.2, hoverState(ground)).armed);   // ended, resting, not long enough yet
  EXPECT_FALSE(c.update(1.8, hoverState(ground)).armed);  // 0.6 s at rest after the end
  EXPECT_FALSE(c.update(5.0, hoverState(ground + Eigen::Vector3d(0, 0, 1))).armed);  // stays off
  ASSERT_EQ(c.setTrajectory(holdAt(ground, 6.0, 1.0)), "");
  EXPECT_TRUE(c.update(6.0, hoverState(ground)).armed);

  // A trajectory that ends in the air never disarms.
  CascadedController hover(ControllerParams(), a);
  ASSERT_EQ(hover.setTrajectory(holdAt({0, 0, 2}, 0.0, 1.0)), "");
  for (double t = 0.0; t < 5.0; t += 0.1) hover.update(t, hoverState({0, 0, 2}));
  EXPECT_TRUE(hover.armed());
}

TEST(ControllerParams, ShippedConfigLoadsAndMatchesTheReferenceGains) {
  const ControllerParams p = loadControllerParams(YamlReader::fromFile(kSource + "/config/controller.yaml"));
  EXPECT_EQ(p.validate(), "");
  EXPECT_DOUBLE_EQ(p.position_natural_frequency_radps, 2.0);
  EXPECT_DOUBLE_EQ(p.position_damping_ratio, 0.7);
  EXPECT_DOUBLE_EQ(p.max_proper_acceleration_mps2, 20.0);
  EXPECT_DOUBLE_EQ(p.min_vertical_acceleration_g, 0.5);
  EXPECT_DOUBLE_EQ(p.attitude_time_constant_xy_s, 0.08);
  EXPECT_DOUBLE_EQ(p.attitude_time_constant_z_s, 0.40);
  EXPECT_DOUBLE_EQ(p.rate_time_constant_xy_s, 0.04);
  EXPECT_DOUBLE_EQ(p.rate_time_constant_z_s, 0.20);
}

TEST(ControllerParams, MissingOrNonNumericGainNamesFileAndKey) {
  std::ifstream in(kSource + "/config/controller.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  // Drop the rate loop's xy time constant.
  std::string missing = text;
  const auto pos = missing.find("time_constant_xy_s: 0.04");
  ASSERT_NE(pos, std::string::npos);
  missing.erase(pos, missing.find('\n', pos) - pos);
  EXPECT_EQ(errorOf([&] { loadControllerParams(YamlReader::fromString(missing, "controller.yaml")); }),
            "controller.yaml: rate.time_constant_xy_s: missing");
  std::string word = text;
  const auto wn = word.find("natural_frequency_radps: 2.0");
  ASSERT_NE(wn, std::string::npos);
  word.replace(wn, std::string("natural_frequency_radps: 2.0").size(), "natural_frequency_radps: fast");
  EXPECT_EQ(errorOf([&] { loadControllerParams(YamlReader::fromString(word, "controller.yaml")); }),
            "controller.yaml: position.natural_frequency_radps: expected a number");
  std::string negative = text;
  const auto tau = negative.find("time_constant_z_s: 0.40");
  ASSERT_NE(tau, std::string::npos);
  negative.replace(tau, std::string("time_constant_z_s: 0.40").size(), "time_constant_z_s: -0.4");
  EXPECT_EQ(errorOf([&] { loadControllerParams(YamlReader::fromString(negative, "controller.yaml")); }),
            "controller.yaml: attitude.time_constant_z_s must be positive and finite");
  EXPECT_EQ(errorOf([&] { loadControllerParams(YamlReader::fromFile("/nonexistent/controller.yaml")); }),
            "/nonexistent/controller.yaml: cannot open file");
}

TEST(ControllerParams, ValidateRejectsImpossibleCascades) {
  ControllerParams p;
  EXPECT_EQ(p.validate(), "");
  p.rate_time_constant_xy_s = 0.1;  // slower than the attitude loop it serves
  EXPECT_EQ(p.validate(), "rate.time_constant_xy_s must be shorter than attitude.time_constant_xy_s");
  p = ControllerParams();
  p.position_damping_ratio = std::nan("");
  EXPECT_EQ(p.validate(), "position.damping_ratio must be positive and finite");
  p = ControllerParams();
  p.min_vertical_acceleration_g = 3.0;
  EXPECT_NE(p.validate().find("position.min_vertical_acceleration_g"), std::string::npos);
  EXPECT_THROW(CascadedController(p, largeQuad()), std::invalid_argument);
  AirframeParams weightless = largeQuad();
  weightless.mass_kg = 0.0;
  EXPECT_THROW(CascadedController(ControllerParams(), weightless), std::invalid_argument);
}

}  // namespace
}  // namespace agri_fly
