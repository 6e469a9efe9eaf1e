#include <gtest/gtest.h>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/mission/figure8.h"

using namespace agri_fly;

TEST(Figure8, InterpolationMatchesTheAnalyticCurve) {
  Figure8Params p;
  const PolynomialTrajectory traj = makeFigure8Trajectory(p);
  EXPECT_EQ(traj.validate(1e-9), "");
  const double t0 = p.start_time_s + p.takeoff_duration_s + p.hover_duration_s;
  double max_error = 0.0, peak_speed = 0.0;
  for (double t = 0; t <= figure8Duration_s(p); t += 0.013) {
    const TrajectoryPoint truth = figure8Reference(p, t);
    const TrajectoryPoint interp = traj.evaluate(t0 + t);
    max_error = std::max(max_error, (truth.position_m - interp.position_m).norm());
    EXPECT_LT((truth.velocity_mps - interp.velocity_mps).norm(), 1e-3);
    peak_speed = std::max(peak_speed, interp.velocity_mps.norm());
  }
  EXPECT_LT(max_error, 1e-4);
  EXPECT_NEAR(peak_speed, p.peak_speed_mps, 0.01);
}

TEST(Figure8, AnalyticDerivativesAreConsistent) {
  Figure8Params p;
  const double h = 1e-5;
  for (double t : {0.3, 1.0, 1.9, 5.0, 11.0, figure8Duration_s(p) - 0.5}) {
    const TrajectoryPoint a = figure8Reference(p, t - h), b = figure8Reference(p, t + h), c = figure8Reference(p, t);
    EXPECT_LT(((b.position_m - a.position_m) / (2 * h) - c.velocity_mps).norm(), 1e-6) << t;
    EXPECT_LT(((b.velocity_mps - a.velocity_mps) / (2 * h) - c.acceleration_mps2).norm(), 1e-5) << t;
    EXPECT_LT(((b.acceleration_mps2 - a.acceleration_mps2) / (2 * h) - c.jerk_mps3).norm(), 1e-4) << t;
  }
}

TEST(Figure8, StartsAndEndsAtRestOnTheGround) {
  Figure8Params p;
  p.start_m = Eigen::Vector3d(1, -2, 0.06);
  const PolynomialTrajectory traj = makeFigure8Trajectory(p);
  const TrajectoryPoint first = traj.evaluate(0.0);
  EXPECT_TRUE(first.position_m.isApprox(p.start_m));
  EXPECT_EQ(first.velocity_mps.norm(), 0.0);
  const TrajectoryPoint top = traj.evaluate(p.start_time_s + p.takeoff_duration_s);
  EXPECT_NEAR(top.position_m.z(), p.start_m.z() + p.altitude_m, 1e-12);
  const TrajectoryPoint end = traj.evaluate(traj.endTime() + 1.0);
  EXPECT_NEAR((end.position_m - (p.start_m - Eigen::Vector3d(0, 0, p.landing_overshoot_m))).norm(), 0.0, 1e-12);
  // Descent never faster than the configured landing speed.
  double max_descent = 0.0;
  for (double t = traj.endTime() - 10; t < traj.endTime(); t += 0.01)
    max_descent = std::max(max_descent, -traj.evaluate(t).velocity_mps.z());
  EXPECT_NEAR(max_descent, p.landing_speed_mps, 1e-3);
}

TEST(Figure8, RejectsImpossibleParameters) {
  Figure8Params p;
  p.peak_speed_mps = -1;
  EXPECT_THROW(makeFigure8Trajectory(p), std::invalid_argument);
  p = Figure8Params();
  p.loops = 0;
  EXPECT_NE(p.validate(), "");
}

TEST(Figure8Config, ShippedFileIsTheDocumentedFlight) {
  const agri_fly::Figure8Config c = agri_fly::loadFigure8Config(
      agri_fly::YamlReader::fromFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/figure8.yaml"));
  // The defaults of Figure8Params document the demo; the shipped file flies it.
  const agri_fly::Figure8Params d;
  EXPECT_DOUBLE_EQ(c.flight.peak_speed_mps, d.peak_speed_mps);
  EXPECT_DOUBLE_EQ(c.flight.altitude_m, d.altitude_m);
  EXPECT_EQ(c.flight.loops, d.loops);
  EXPECT_DOUBLE_EQ(c.time_limit_s, 60.0);
}

TEST(Figure8Config, ErrorsNameFileAndKey) {
  auto errorOf = [](const std::string& text) {
    try {
      agri_fly::loadFigure8Config(agri_fly::YamlReader::fromString(text, "figure8.yaml"));
    } catch (const agri_fly::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ok =
      "start_time_s: 1\naltitude_m: 2\nx_amplitude_m: 3\ny_amplitude_m: 2\npeak_speed_mps: 2\nloops: 1\n"
      "ramp_duration_s: 2\ntakeoff_duration_s: 3\nhover_duration_s: 1\nlanding_speed_mps: 0.5\n"
      "landing_overshoot_m: 0.15\nknot_interval_s: 0.2\ntime_limit_s: 60\n";
  EXPECT_EQ(errorOf(ok), "");
  EXPECT_EQ(errorOf(ok + "loop: 2\n"), "figure8.yaml: loop: unknown key; did you mean 'loops'?");
  std::string fast = ok;
  fast.replace(fast.find("peak_speed_mps: 2"), 17, "peak_speed_mps: 12");
  EXPECT_EQ(errorOf(fast), "figure8.yaml: peak_speed_mps: must be in (0, 10] m/s, got 12");
  std::string no_limit = ok.substr(0, ok.find("time_limit_s"));
  EXPECT_EQ(errorOf(no_limit), "figure8.yaml: time_limit_s: missing");
}
