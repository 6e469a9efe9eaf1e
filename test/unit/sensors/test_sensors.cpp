#include <gtest/gtest.h>

#include <cmath>

#include "agri_fly/sensors/gps_model.h"
#include "agri_fly/sensors/imu_model.h"
#include "agri_fly/sensors/sensor_config.h"

using namespace agri_fly;

namespace {
struct RunningStats {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  int n = 0;
  void add(const Eigen::Vector3d& v) {
    sum += v;
    sum_sq += v.cwiseProduct(v);
    ++n;
  }
  Eigen::Vector3d mean() const { return sum / n; }
  Eigen::Vector3d stddev() const { return (sum_sq / n - mean().cwiseProduct(mean())).cwiseSqrt(); }
};
}  // namespace

TEST(ImuModel, AtRestMeasuresGravityUpPlusBiasAndConfiguredNoise) {
  ImuParams p;
  p.accel_bias_random_walk_mps2_sqrts = 0.0;
  p.gyro_bias_random_walk_radps_sqrts = 0.0;
  ImuModel imu(p, 11);
  RigidBodyState rest;
  RunningStats accel, gyro;
  for (int i = 0; i < 40000; ++i) {
    const auto s = imu.measure(i * 0.002, rest, Eigen::Vector3d::Zero(), 0.002);
    accel.add(s.specific_force_mps2 - imu.accelBias());
    gyro.add(s.angular_velocity_radps - imu.gyroBias());
  }
  // Sample statistics of 40k draws: mean within ~4 sigma/sqrt(n), stddev within 2 %.
  EXPECT_LT((accel.mean() - Eigen::Vector3d(0, 0, kGravity)).norm(), 4 * 0.2 / std::sqrt(40000.0) * 1.8);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(accel.stddev()[a], 0.2, 0.004);
    EXPECT_NEAR(gyro.stddev()[a], 0.1, 0.002);
  }
}

TEST(ImuModel, SpecificForceRotatesIntoBody) {
  // Rolled 90 deg about x: gravity's reaction (+z world) appears along -y body... R^T * (0,0,g).
  const Eigen::Quaterniond roll90(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d f = specificForce(roll90, Eigen::Vector3d::Zero());
  EXPECT_NEAR((f - Eigen::Vector3d(0, kGravity, 0)).norm(), 0.0, 1e-9);
  // Free fall measures nothing.
  EXPECT_NEAR(specificForce(roll90, Eigen::Vector3d(0, 0, -kGravity)).norm(), 0.0, 1e-9);
}

TEST(ImuModel, BiasRandomWalkVarianceGrowsLinearly) {
  ImuParams p;
  p.accel_bias_initial_stddev_mps2 = 0.0;
  p.accel_bias_random_walk_mps2_sqrts = 0.01;
  const double T = 10.0, dt = 0.01;
  RunningStats bias;
  for (int run = 0; run < 400; ++run) {
    ImuModel imu(p, 1000 + run);
    for (double t = 0; t < T - 1e-9; t += dt) imu.measure(t, RigidBodyState(), Eigen::Vector3d::Zero(), dt);
    bias.add(imu.accelBias());
  }
  const double expected = 0.01 * std::sqrt(T);  // stddev after T seconds
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(bias.stddev()[a], expected, 0.15 * expected);
}

TEST(ImuModel, SameSeedSameSequence) {
  ImuModel a(ImuParams(), 5), b(ImuParams(), 5), c(ImuParams(), 6);
  for (int i = 0; i < 100; ++i) {
    const auto sa = a.measure(i, RigidBodyState(), Eigen::Vector3d::Zero(), 0.002);
    const auto sb = b.measure(i, RigidBodyState(), Eigen::Vector3d::Zero(), 0.002);
    const auto sc = c.measure(i, RigidBodyState(), Eigen::Vector3d::Zero(), 0.002);
    EXPECT_EQ(sa.specific_force_mps2, sb.specific_force_mps2);
    EXPECT_NE(sa.specific_force_mps2, sc.specific_force_mps2);
  }
}

TEST(GpsModel, FixesAreUnbiasedWithConfiguredNoise) {
  GpsParams p;
  GpsModel gps(p, 3);
  const Eigen::Vector3d truth(12.0, -30.0, 2.0);
  RunningStats err;
  for (int i = 0; i < 20000; ++i) {
    const auto fix = gps.measure(i * 0.1, truth, Eigen::Vector3d::Zero());
    ASSERT_TRUE(fix.has_value());
    err.add(gps.tangentPlane().toEnu(fix->position) - truth);
  }
  EXPECT_LT(err.mean().norm(), 0.02);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(err.stddev()[a], 0.25, 0.01);
}

TEST(GpsModel, ScheduledDropoutsAndJumps) {
  GpsParams p;
  p.horizontal_noise_stddev_m = p.vertical_noise_stddev_m = 0.0;
  p.dropouts = {{2.0, 3.0}};
  p.jumps = {{5.0, 5.5, Eigen::Vector3d(20, 0, 0)}};
  GpsModel gps(p, 3);
  int missing = 0;
  for (int i = 0; i < 100; ++i) {
    const double t = i * 0.1;
    const auto fix = gps.measure(t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const bool in_dropout = t >= 2.0 - 1e-9 && t < 3.0 - 1e-9;
    EXPECT_EQ(fix.has_value(), !in_dropout) << t;
    missing += !fix.has_value();
    if (fix) {
      const double east = gps.tangentPlane().toEnu(fix->position).x();
      const bool jumped = t >= 5.0 - 1e-9 && t < 5.5 - 1e-9;
      EXPECT_NEAR(east, jumped ? 20.0 : 0.0, 1e-6) << t;
    }
  }
  EXPECT_EQ(missing, 10);
}

TEST(GpsModel, RandomOutageFractionMatchesRenewalTheory) {
  GpsParams p;
  p.dropout_probability_per_s = 0.05;
  p.dropout_mean_duration_s = 2.0;
  GpsModel gps(p, 9);
  int missing = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) missing += !gps.measure(i * 0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  // Alternating renewal process: fraction down = mean_down / (mean_up + mean_down).
  const double expected = 2.0 / (1.0 / 0.05 + 2.0);
  EXPECT_NEAR(static_cast<double>(missing) / n, expected, 0.015);
}

TEST(SensorConfig, LoadsAndRejectsBadValues) {
  const auto ok = YamlReader::fromString(
      "gps:\n  origin: {latitude_deg: 38.5, longitude_deg: -121.7, altitude_m: 20}\n  dropouts: [{start_s: 1, end_s: 4}]\n",
      "sensors.yaml");
  const GpsParams gps = loadGpsParams(ok.child("gps"));
  EXPECT_DOUBLE_EQ(gps.origin.latitude_deg, 38.5);
  ASSERT_EQ(gps.dropouts.size(), 1u);
  const auto bad = YamlReader::fromString("imu:\n  accel_noise_stddev_mps2: -1\n", "sensors.yaml");
  try {
    loadImuParams(bad.child("imu"));
    FAIL() << "negative noise accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "sensors.yaml");
    EXPECT_EQ(e.key(), "imu.accel_noise_stddev_mps2");
    EXPECT_EQ(e.reason(), "must be >= 0 m/s^2, got -1");
  }
  const auto nan_key = YamlReader::fromString("gps:\n  rate_hz: abc\n", "sensors.yaml");
  try {
    loadGpsParams(nan_key.child("gps"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "gps.rate_hz");
  }
}
