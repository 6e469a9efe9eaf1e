// The controller flying the lead's QuadcopterDynamics: 1 ms RK4 physics, 500 Hz control, like
// the simulator's lockstep. The truth is the analytic figure-8 and the hover equilibrium.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "agri_fly/control/cascaded_controller.h"
#include "agri_fly/dynamics/quadcopter_dynamics.h"
#include "agri_fly/sensors/imu_model.h"

namespace agri_fly {
namespace {

AirframeParams loadModel(const std::string& name) {
  return loadAirframeUrdf(std::string(AGRI_FLY_SOURCE_DIR) + "/models/" + name + ".urdf");
}

// Figure-8 x = A sin(th), y = B/2 sin(2 th) around `centre`, with th' ramping smoothly from 0 to
// w (smoothstep on th') over ramp_s, `loops` full periods at w, and the mirror ramp out. Peak
// speed (at the crossing) is w sqrt(A^2 + B^2). Total phase: exactly `loops` turns.
struct Figure8 {
  Eigen::Vector3d centre{0.0, 0.0, 2.0};
  double a_m = 3.0, b_m = 2.0, peak_speed_mps = 2.0, ramp_s = 2.0;
  int loops = 1;

  double rate() const { return peak_speed_mps / std::hypot(a_m, b_m); }
  // The ramps add half a ramp of phase each, so the cruise is shortened to close the loops.
  double cruise_s() const { return loops * 2.0 * M_PI / rate() - ramp_s; }
  double duration() const { return 2.0 * ramp_s + cruise_s(); }

  // Phase and its first two derivatives at t since the figure-8 began.
  void phase(double t, double& th, double& th_d, double& th_dd) const {
    const double w = rate();
    auto ramp_in = [&](double u, double& p, double& pd, double& pdd) {  // u in [0, 1]
      p = w * ramp_s * (u * u * u - 0.5 * u * u * u * u);
      pd = w * (3 * u * u - 2 * u * u * u);
      pdd = w * (6 * u - 6 * u * u) / ramp_s;
    };
    if (t <= ramp_s) {
      ramp_in(std::clamp(t / ramp_s, 0.0, 1.0), th, th_d, th_dd);
    } else if (t <= ramp_s + cruise_s()) {
      th = w * ramp_s * 0.5 + w * (t - ramp_s);
      th_d = w;
      th_dd = 0.0;
    } else {
      // Mirror of the ramp in about the end: th(T - s) = total - th_in(s).
      const double total = w * ramp_s + w * cruise_s();
      double p, pd, pdd;
      ramp_in(std::clamp((duration() - t) / ramp_s, 0.0, 1.0), p, pd, pdd);
      th = total - p;
      th_d = pd;
      th_dd = -pdd;
    }
  }

  TrajectoryPoint at(double t) const {
    double th, th_d, th_dd;
    phase(t, th, th_d, th_dd);
    TrajectoryPoint p;
    const Eigen::Vector3d d1(a_m * std::cos(th), b_m * std::cos(2 * th), 0.0);
    const Eigen::Vector3d d2(-a_m * std::sin(th), -2.0 * b_m * std::sin(2 * th), 0.0);
    p.position_m = centre + Eigen::Vector3d(a_m * std::sin(th), 0.5 * b_m * std::sin(2 * th), 0.0);
    p.velocity_mps = th_d * d1;
    p.acceleration_mps2 = th_dd * d1 + th_d * th_d * d2;
    return p;
  }
};

// Take-off from `ground` to the figure-8 centre, hover, figure-8, hover, land 0.1 m "into" the
// ground so the vehicle settles. Figure-8 part starts at start + takeoff + hover.
struct Flight {
  PolynomialTrajectory trajectory;
  double figure8_start_s = 0.0;
  double figure8_end_s = 0.0;
};

Flight makeFlight(const Figure8& f8, const Eigen::Vector3d& ground, double start_s) {
  const double takeoff_s = 3.0, hover_s = 1.0, land_s = 4.0, knot_s = 0.1;
  std::vector<PolynomialSegment> segments;
  segments.push_back(PolynomialTrajectory::quinticRestToRest(ground, f8.centre, 0.0, 0.0, takeoff_s));
  segments.push_back(PolynomialTrajectory::quinticRestToRest(f8.centre, f8.centre, 0.0, 0.0, hover_s));
  const int knots = static_cast<int>(std::ceil(f8.duration() / knot_s));
  const double step = f8.duration() / knots;
  for (int k = 0; k < knots; ++k)
    segments.push_back(PolynomialTrajectory::quinticHermite(f8.at(k * step), f8.at((k + 1) * step), step));
  segments.push_back(PolynomialTrajectory::quinticRestToRest(f8.centre, f8.centre, 0.0, 0.0, hover_s));
  segments.push_back(PolynomialTrajectory::quinticRestToRest(f8.centre, ground - Eigen::Vector3d(0, 0, 0.1), 0.0,
                                                             0.0, land_s));
  Flight out;
  out.trajectory = PolynomialTrajectory(start_s, segments);
  out.figure8_start_s = start_s + takeoff_s + hover_s;
  out.figure8_end_s = out.figure8_start_s + f8.duration();
  return out;
}

double tiltOf(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

// Runs physics at 1 ms and control every 2 ms from tick 0 to end_s. `gyro` supplies the rate
// the controller sees (truth by default); `observe` sees every control tick.
struct Loop {
  QuadcopterDynamics dynamics;
  CascadedController controller;
  Loop(const AirframeParams& a, const ControllerParams& c) : dynamics(a, DynamicsParams()), controller(c, a) {}

  void run(double end_s, const std::function<Eigen::Vector3d(double, const RigidBodyState&)>& gyro,
           const std::function<void(double, const RigidBodyState&, const ControlOutput&)>& observe) {
    const long ticks = std::lround(end_s / 0.001);
    for (long tick = 0; tick <= ticks; ++tick) {
      const double t = tick * 0.001;
      if (tick % 2 == 0) {
        RigidBodyState sensed = dynamics.state();
        if (gyro) sensed.angular_velocity_radps = gyro(t, dynamics.state());
        const ControlOutput out = controller.update(t, sensed);
        dynamics.setRotorSpeedCommands(out.mixer.rotor_speeds_radps);
        if (observe) observe(t, dynamics.state(), out);
      }
      dynamics.step(0.001);
    }
  }
};

struct FlightStats {
  double rmse_m = 0.0, max_error_m = 0.0, max_tilt_rad = 0.0, min_z_m = 1e9;
  bool disarmed_at_end = false;
  RigidBodyState final_state;
};

FlightStats flyFigure8(const AirframeParams& airframe, const std::function<Eigen::Vector3d(double, const RigidBodyState&)>& gyro) {
  Figure8 f8;
  const Eigen::Vector3d ground(0.0, 0.0, airframe.landing_gear_height_m);
  const Flight flight = makeFlight(f8, ground, 0.5);
  Loop loop(airframe, ControllerParams());
  RigidBodyState start;
  start.position_m = ground;
  loop.dynamics.reset(start);
  EXPECT_EQ(loop.controller.setTrajectory(flight.trajectory), "");
  FlightStats stats;
  double sum_sq = 0.0;
  int n = 0;
  loop.run(flight.trajectory.endTime() + 1.5, gyro, [&](double t, const RigidBodyState& s, const ControlOutput& out) {
    stats.min_z_m = std::min(stats.min_z_m, s.position_m.z());
    stats.max_tilt_rad = std::max(stats.max_tilt_rad, tiltOf(s.attitude));
    if (t >= flight.figure8_start_s && t <= flight.figure8_end_s) {
      const double e = (f8.at(t - flight.figure8_start_s).position_m - s.position_m).norm();
      sum_sq += e * e;
      stats.max_error_m = std::max(stats.max_error_m, e);
      ++n;
    }
    stats.disarmed_at_end = !out.armed;
  });
  stats.rmse_m = std::sqrt(sum_sq / std::max(n, 1));
  stats.final_state = loop.dynamics.state();
  return stats;
}

TEST(Figure8Reference, PeaksAtTheRequestedSpeedAndIsSmooth) {
  Figure8 f8;
  double peak = 0.0;
  for (double t = 0.0; t <= f8.duration(); t += 0.001) peak = std::max(peak, f8.at(t).velocity_mps.norm());
  EXPECT_NEAR(peak, 2.0, 1e-3);
  // The analytic velocity is the derivative of the analytic position (guards the helper).
  for (double t : {0.3, 1.7, 5.0, f8.duration() - 0.5}) {
    const Eigen::Vector3d fd = (f8.at(t + 1e-6).position_m - f8.at(t - 1e-6).position_m) / 2e-6;
    EXPECT_LT((fd - f8.at(t).velocity_mps).norm(), 1e-6);
    const Eigen::Vector3d fa = (f8.at(t + 1e-6).velocity_mps - f8.at(t - 1e-6).velocity_mps) / 2e-6;
    EXPECT_LT((fa - f8.at(t).acceleration_mps2).norm(), 1e-5);
  }
  EXPECT_LT((f8.at(f8.duration()).position_m - f8.centre).norm(), 1e-9);
  EXPECT_LT(f8.at(f8.duration()).velocity_mps.norm(), 1e-9);
}

class Figure8Tracking : public ::testing::TestWithParam<std::string> {};

TEST_P(Figure8Tracking, PerfectStateTracksWithinFiveCentimetres) {
  const AirframeParams airframe = loadModel(GetParam());
  const FlightStats stats = flyFigure8(airframe, nullptr);
  RecordProperty("rmse_mm", static_cast<int>(std::lround(1000 * stats.rmse_m)));
  EXPECT_LT(stats.rmse_m, 0.05);
  EXPECT_LT(stats.max_error_m, 0.10);
  EXPECT_LT(stats.max_tilt_rad, 0.5);
  EXPECT_GE(stats.min_z_m, airframe.landing_gear_height_m - 1e-9);
  // Landed where it took off and idled the motors.
  EXPECT_TRUE(stats.disarmed_at_end);
  EXPECT_LT(stats.final_state.position_m.head<2>().norm(), 0.05);
  EXPECT_LT(stats.final_state.velocity_mps.norm(), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Airframes, Figure8Tracking, ::testing::Values("large_quad", "mini_quad"));

TEST(Figure8Tracking, WithoutFeedforwardItTracksWorse) {
  // Guards the feedforward path: the same flight with rate feedforward and drag compensation off
  // must be measurably worse, or the feedforward is not doing anything.
  const AirframeParams airframe = loadModel("large_quad");
  const FlightStats with = flyFigure8(airframe, nullptr);
  Figure8 f8;
  const Eigen::Vector3d ground(0.0, 0.0, airframe.landing_gear_height_m);
  const Flight flight = makeFlight(f8, ground, 0.5);
  ControllerParams plain;
  plain.rate_feedforward = false;
  plain.drag_compensation = false;
  Loop loop(airframe, plain);
  RigidBodyState start;
  start.position_m = ground;
  loop.dynamics.reset(start);
  ASSERT_EQ(loop.controller.setTrajectory(flight.trajectory), "");
  double sum_sq = 0.0;
  int n = 0;
  loop.run(flight.figure8_end_s, nullptr, [&](double t, const RigidBodyState& s, const ControlOutput&) {
    if (t >= flight.figure8_start_s) {
      sum_sq += (f8.at(t - flight.figure8_start_s).position_m - s.position_m).squaredNorm();
      ++n;
    }
  });
  EXPECT_GT(std::sqrt(sum_sq / n), 1.5 * with.rmse_m);
}

TEST(Figure8Tracking, StaysStableWithImuGyroNoise) {
  const AirframeParams airframe = loadModel("large_quad");
  ImuModel imu(ImuParams(), 7);
  auto noisy_gyro = [&](double t, const RigidBodyState& truth) {
    return imu.measure(t, truth, truth.acceleration_mps2, 0.002).angular_velocity_radps;
  };
  const FlightStats stats = flyFigure8(airframe, noisy_gyro);
  RecordProperty("rmse_mm", static_cast<int>(std::lround(1000 * stats.rmse_m)));
  EXPECT_LT(stats.rmse_m, 0.08);
  EXPECT_LT(stats.max_tilt_rad, 0.5);
  EXPECT_TRUE(stats.disarmed_at_end);
  EXPECT_LT(stats.final_state.position_m.head<2>().norm(), 0.1);

  // Same seed, same flight, bit for bit.
  ImuModel imu2(ImuParams(), 7);
  auto noisy_gyro2 = [&](double t, const RigidBodyState& truth) {
    return imu2.measure(t, truth, truth.acceleration_mps2, 0.002).angular_velocity_radps;
  };
  const FlightStats again = flyFigure8(airframe, noisy_gyro2);
  EXPECT_EQ(again.final_state.position_m, stats.final_state.position_m);
  EXPECT_EQ(again.rmse_m, stats.rmse_m);
}

struct Disturbance {
  const char* name;
  Eigen::Vector3d axis;
  double yaw_rad;
};

class AttitudeDisturbance : public ::testing::TestWithParam<Disturbance> {};

TEST_P(AttitudeDisturbance, RecoversFromThirtyDegrees) {
  const AirframeParams airframe = loadModel("large_quad");
  const Eigen::Vector3d hover_point(0.0, 0.0, 2.0);
  Loop loop(airframe, ControllerParams());
  ASSERT_EQ(loop.controller.setTrajectory(
                PolynomialTrajectory(0.0, {PolynomialTrajectory::quinticRestToRest(hover_point, hover_point, 0, 0, 10)})),
            "");
  RigidBodyState s;
  s.position_m = hover_point;
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(30.0 * M_PI / 180.0, GetParam().axis.normalized()));
  s.attitude = Eigen::AngleAxisd(GetParam().yaw_rad, Eigen::Vector3d::UnitZ()) * tilt;
  ASSERT_NEAR(tiltOf(s.attitude), 30.0 * M_PI / 180.0, 1e-9);
  loop.dynamics.reset(s, Eigen::VectorXd::Constant(4, airframe.hoverRotorSpeed_radps(kGravity)));
  double tilt_at_half_second = 0.0, max_tilt_after_1s = 0.0, min_z = 1e9;
  loop.run(6.0, nullptr, [&](double t, const RigidBodyState& st, const ControlOutput&) {
    if (std::abs(t - 0.5) < 1e-9) tilt_at_half_second = tiltOf(st.attitude);
    if (t >= 1.0) max_tilt_after_1s = std::max(max_tilt_after_1s, tiltOf(st.attitude));
    min_z = std::min(min_z, st.position_m.z());
  });
  const RigidBodyState& end = loop.dynamics.state();
  // The tilt decays with the 0.08 s attitude constant plus inner lag: below 5 deg after 0.5 s
  // (the 0.40 s yaw constant would leave ~9 deg), the rest being what the position loop asks
  // for to fly back.
  EXPECT_LT(tilt_at_half_second, 5.0 * M_PI / 180.0);
  EXPECT_LT(max_tilt_after_1s, 5.0 * M_PI / 180.0);
  EXPECT_GT(min_z, 1.5);
  EXPECT_LT((end.position_m - hover_point).norm(), 0.05);
  EXPECT_LT(end.velocity_mps.norm(), 0.05);
  EXPECT_LT(tiltOf(end.attitude), 0.5 * M_PI / 180.0);
  // Yaw goes back to the reference heading 0.
  const Eigen::Vector3d x = end.attitude * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x.y(), x.x()), 0.0, 2.0 * M_PI / 180.0);
}

INSTANTIATE_TEST_SUITE_P(Cases, AttitudeDisturbance,
                         ::testing::Values(Disturbance{"roll", {1, 0, 0}, 0.0}, Disturbance{"pitch", {0, 1, 0}, 0.0},
                                           Disturbance{"oblique_and_yawed", {1, -1, 0}, 0.5}),
                         [](const ::testing::TestParamInfo<Disturbance>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace agri_fly
