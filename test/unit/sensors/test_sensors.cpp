#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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

/// Only white noise: no turn-on bias, random walk or bias instability.
ImuParams whiteOnly(double rate_hz) {
  ImuParams p;  // BMI088 densities
  p.rate_hz = rate_hz;
  p.accel_bias_initial_stddev_mps2 = p.gyro_bias_initial_stddev_radps = 0.0;
  p.accel_bias_random_walk_mps2_sqrts = p.gyro_bias_random_walk_radps_sqrts = 0.0;
  p.accel_bias_instability_mps2 = p.gyro_bias_instability_radps = 0.0;
  return p;
}

/// Overlapping Allan variance of x (one axis, sample interval dt) at cluster time m * dt.
double allanVariance(const std::vector<double>& x, int m) {
  std::vector<double> cum(x.size() + 1, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) cum[i + 1] = cum[i] + x[i];
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k + 2 * m <= x.size(); ++k, ++n) {
    const double a = (cum[k + m] - cum[k]) / m, b = (cum[k + 2 * m] - cum[k + m]) / m;
    sum += (b - a) * (b - a);
  }
  return sum / (2.0 * n);
}

TEST(ImuModel, AtRestMeasuresGravityUpPlusBiasAndPerSampleNoiseOfTheDensity) {
  // Per-sample white noise of density N at rate r is N sqrt(r) (sigma_d = N / sqrt(dt)), at any rate.
  for (double rate : {100.0, 500.0, 2000.0}) {
    const ImuParams p = whiteOnly(rate);
    ImuModel imu(p, 11);
    RigidBodyState rest;
    RunningStats accel, gyro;
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
      const auto s = imu.measure(i / rate, rest, Eigen::Vector3d::Zero(), 1.0 / rate);
      accel.add(s.specific_force_mps2);
      gyro.add(s.angular_velocity_radps);
    }
    const double sa = 1.716e-3 * std::sqrt(rate), sg = 2.443e-4 * std::sqrt(rate);
    EXPECT_NEAR(p.accelNoiseStddevPerSample(), sa, 1e-12);
    EXPECT_LT((accel.mean() - Eigen::Vector3d(0, 0, kGravity)).norm(), 4 * sa / std::sqrt(n) * 1.8) << rate;
    // The stddev of a sample stddev of n draws is sigma / sqrt(2n) = 0.35 % here: 2 % is 5.6 of them.
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(accel.stddev()[a], sa, 0.02 * sa) << rate;
      EXPECT_NEAR(gyro.stddev()[a], sg, 0.02 * sg) << rate;
    }
  }
}

TEST(ImuModel, AllanDeviationOfAStaticDatasheetImuIsTheDensityAtAnyRate) {
  // A static BMI088 (every error source on) for 300 s. At tau = 0.1 s and 1 s the white noise
  // dominates: sigma_A(tau) = N / sqrt(tau), whatever the sample rate. The other terms are below
  // 0.1 % of it there: random walk K sqrt(tau / 3), Gauss-Markov about B sqrt(tau / T_c).
  for (double rate : {200.0, 1000.0}) {
    ImuParams p;
    p.rate_hz = rate;
    ImuModel imu(p, 21);
    const int n = static_cast<int>(300 * rate);
    std::vector<std::vector<double>> accel(3, std::vector<double>(n)), gyro(3, std::vector<double>(n));
    for (int i = 0; i < n; ++i) {
      const auto s = imu.measure(i / rate, RigidBodyState(), Eigen::Vector3d::Zero(), 1.0 / rate);
      for (int a = 0; a < 3; ++a) {
        accel[a][i] = s.specific_force_mps2[a];
        gyro[a][i] = s.angular_velocity_radps[a];
      }
    }
    for (double tau : {0.1, 1.0}) {
      const int m = static_cast<int>(std::lround(tau * rate));
      double va = 0.0, vg = 0.0;  // averaged over the three axes
      for (int a = 0; a < 3; ++a) {
        va += allanVariance(accel[a], m) / 3.0;
        vg += allanVariance(gyro[a], m) / 3.0;
      }
      // Relative error of an overlapping Allan deviation from T / tau = 300 clusters on three axes:
      // about 1 / sqrt(2 * 300 * 3 * 1.5) = 2 %; 8 % is four of them.
      EXPECT_NEAR(std::sqrt(va), p.accel_noise_density_mps2_sqrthz / std::sqrt(tau),
                  0.08 * p.accel_noise_density_mps2_sqrthz / std::sqrt(tau)) << rate << " Hz, tau " << tau;
      EXPECT_NEAR(std::sqrt(vg), p.gyro_noise_density_radps_sqrthz / std::sqrt(tau),
                  0.08 * p.gyro_noise_density_radps_sqrthz / std::sqrt(tau)) << rate << " Hz, tau " << tau;
    }
  }
}

TEST(ImuModel, BiasInstabilityIsAStationaryGaussMarkovProcessAtAnyStep) {
  // b' = phi b + sqrt(1 - phi^2) B n: variance B^2 at every time, correlation exp(-lag / tau).
  for (double dt : {0.01, 0.001}) {
    ImuParams p = whiteOnly(1.0 / dt);
    p.gyro_bias_instability_radps = 0.01;
    p.bias_instability_time_s = 2.0;
    const double lag = 1.0;
    double c00 = 0.0, c01 = 0.0, c11 = 0.0;
    const int runs = 400;
    for (int run = 0; run < runs; ++run) {
      ImuModel imu(p, 3000 + run);
      const Eigen::Vector3d b0 = imu.gyroBias();
      for (int i = 0; i < static_cast<int>(std::lround(lag / dt)); ++i)
        imu.measure(i * dt, RigidBodyState(), Eigen::Vector3d::Zero(), dt);
      const Eigen::Vector3d b1 = imu.gyroBias();
      c00 += b0.squaredNorm();
      c01 += b0.dot(b1);
      c11 += b1.squaredNorm();
    }
    const double n = 3.0 * runs;
    // Sample variance of 1200 draws: relative stddev sqrt(2 / 1200) = 4 %; correlation: (1 - rho^2) / sqrt(n) = 0.018.
    EXPECT_NEAR(std::sqrt(c00 / n), 0.01, 0.1 * 0.01) << dt;
    EXPECT_NEAR(std::sqrt(c11 / n), 0.01, 0.1 * 0.01) << dt;
    EXPECT_NEAR(c01 / std::sqrt(c00 * c11), std::exp(-lag / 2.0), 0.06) << dt;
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

TEST(ImuModel, BiasRandomWalkVarianceGrowsLinearlyAtAnyStep) {
  // K^2 T after T seconds, for a coarse and a fine step (sigma per step K sqrt(dt)).
  for (double dt : {0.01, 0.001}) {
    ImuParams p = whiteOnly(1.0 / dt);
    p.accel_bias_random_walk_mps2_sqrts = 0.01;
    const double T = 4.0;
    RunningStats bias;
    for (int run = 0; run < 300; ++run) {
      ImuModel imu(p, 1000 + run);
      for (int i = 0; i < static_cast<int>(std::lround(T / dt)); ++i)
        imu.measure(i * dt, RigidBodyState(), Eigen::Vector3d::Zero(), dt);
      bias.add(imu.accelBias());
    }
    const double expected = 0.01 * std::sqrt(T);  // stddev after T seconds
    // 300 draws per axis: relative stddev of the sample stddev 4 %; 15 % is 3.7 of them.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(bias.stddev()[a], expected, 0.15 * expected) << dt;
  }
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
  const auto bad = YamlReader::fromString("imu:\n  accel_bias_initial_stddev_mps2: -1\n", "sensors.yaml");
  try {
    loadImuParams(bad.child("imu"));
    FAIL() << "negative noise accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "sensors.yaml");
    EXPECT_EQ(e.key(), "imu.accel_bias_initial_stddev_mps2");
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

namespace {
const char* kGps = "gps: {rate_hz: 10}\n";
const char* kPresets =
    "imu_presets:\n"
    "  fast: {accel_noise_density_mps2_sqrthz: 0.001, gyro_noise_density_radps_sqrthz: 0.0001}\n"
    "  degraded: {accel_noise_density_mps2_sqrthz: 8.944e-3, gyro_noise_density_radps_sqrthz: 4.472e-3}\n";
std::string sensorsError(const std::string& yaml) {
  try {
    loadSensorConfig(YamlReader::fromString(yaml, "sensors.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SensorConfig, ImuPresetIsSelectedAndOverriddenByName) {
  const auto c = loadSensorConfig(
      YamlReader::fromString(std::string("imu: {preset: degraded, rate_hz: 500}\n") + kGps + kPresets, "sensors.yaml"));
  // The old per-sample figures at 500 Hz.
  EXPECT_NEAR(c.imu.accelNoiseStddevPerSample(), 0.2, 1e-4);
  EXPECT_NEAR(c.imu.gyroNoiseStddevPerSample(), 0.1, 1e-4);
  EXPECT_DOUBLE_EQ(c.imu.gyro_bias_instability_radps, ImuParams().gyro_bias_instability_radps);  // not in the preset
  const auto o = loadSensorConfig(YamlReader::fromString(
      std::string("imu: {preset: fast, gyro_noise_density_radps_sqrthz: 0.0003}\n") + kGps + kPresets, "s.yaml"));
  EXPECT_DOUBLE_EQ(o.imu.accel_noise_density_mps2_sqrthz, 0.001);
  EXPECT_DOUBLE_EQ(o.imu.gyro_noise_density_radps_sqrthz, 0.0003);
  EXPECT_EQ(sensorsError(std::string("imu: {preset: bmi08}\n") + kGps + kPresets),
            "sensors.yaml: imu.preset: unknown preset 'bmi08' (imu_presets has: fast, degraded)");
  EXPECT_EQ(sensorsError(std::string("imu: {preset: fast}\n") + kGps),
            "sensors.yaml: imu.preset: unknown preset 'fast' (imu_presets has: none)");
  EXPECT_NE(sensorsError(std::string("imu: {preset: fast}\n") + kGps +
                         "imu_presets:\n  fast: {gyro_noise_density_radps_sqrthz: -1}\n")
                .find("sensors.yaml: imu_presets.fast.gyro_noise_density_radps_sqrthz: must be >= 0"),
            std::string::npos);
  EXPECT_NE(sensorsError(std::string("imu: {accel_noise_stddev_mps2: 0.2}\n") + kGps).find("imu.accel_noise_stddev_mps2"),
            std::string::npos);
}

TEST(SensorConfig, ShippedFileDefaultsToTheBmi088AndHasTheDegradedPreset) {
  const std::string path = std::string(AGRI_FLY_SOURCE_DIR) + "/config/sensors.yaml";
  const auto file = YamlReader::fromFile(path);
  const ImuParams shipped = loadSensorConfig(file).imu, d;
  EXPECT_EQ(file.getString("imu.preset"), "bmi088");
  EXPECT_DOUBLE_EQ(shipped.accel_noise_density_mps2_sqrthz, d.accel_noise_density_mps2_sqrthz);
  EXPECT_DOUBLE_EQ(shipped.gyro_noise_density_radps_sqrthz, d.gyro_noise_density_radps_sqrthz);
  EXPECT_DOUBLE_EQ(shipped.gyro_bias_instability_radps, d.gyro_bias_instability_radps);
  EXPECT_DOUBLE_EQ(shipped.gyro_bias_random_walk_radps_sqrts, d.gyro_bias_random_walk_radps_sqrts);
  const ImuParams old = loadImuParams(file.child("imu_presets").child("degraded"));
  EXPECT_NEAR(old.accelNoiseStddevPerSample(), 0.2, 1e-4);
  EXPECT_NEAR(old.gyroNoiseStddevPerSample(), 0.1, 1e-4);
  EXPECT_DOUBLE_EQ(old.accel_bias_random_walk_mps2_sqrts, 0.002);
}

namespace {
/// Canopy GPS fixes at a fixed point through `sky`: the normalised error (error / reported std)
/// per axis, the fix count, and the last reported std.
struct CanopyRun {
  RunningStats normalised, error;
  int fixes = 0, visible = -1;
  double reported_h = 0.0, reported_v = 0.0;
};
CanopyRun runCanopy(const GpsParams& p, const SkyOcclusionQuery& sky, int n, std::uint64_t seed) {
  GpsModel gps(p, seed);
  gps.setSkyOcclusion(sky);
  const Eigen::Vector3d truth(3.0, 40.0, 2.0);
  CanopyRun r;
  for (int i = 0; i < n; ++i) {
    const auto fix = gps.measure(i * 0.1, truth, Eigen::Vector3d::Zero());
    r.visible = gps.satellitesVisible();
    if (!fix) continue;
    ++r.fixes;
    const Eigen::Vector3d e = gps.tangentPlane().toEnu(fix->position) - truth;
    r.error.add(e);
    r.normalised.add(e.cwiseQuotient(
        Eigen::Vector3d(fix->horizontal_stddev_m, fix->horizontal_stddev_m, fix->vertical_stddev_m)));
    r.reported_h = fix->horizontal_stddev_m;
    r.reported_v = fix->vertical_stddev_m;
  }
  return r;
}
GpsParams canopyParams() {
  GpsParams p;
  p.canopy.enabled = true;
  p.canopy.multipath_time_s = 0.5;  // short, so that 2000 s of fixes hold many independent biases
  return p;
}
}  // namespace

TEST(GpsCanopy, OpenSkySeesEverySatelliteWithTheOpenFieldNoise) {
  const GpsParams p = canopyParams();
  const CanopyRun r = runCanopy(p, [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return false; }, 20000, 4);
  EXPECT_EQ(r.visible, 12);
  EXPECT_EQ(r.fixes, 20000);
  EXPECT_DOUBLE_EQ(r.reported_h, 0.25);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.error.stddev()[a], 0.25, 0.01);
  // The grid: 12 distinct unit directions, all above the mask.
  for (int i = 0; i < p.canopy.satellites(); ++i) {
    EXPECT_NEAR(p.canopy.direction(i).norm(), 1.0, 1e-12);
    EXPECT_GT(p.canopy.direction(i).z(), std::sin(15.0 * M_PI / 180.0));
  }
}

TEST(GpsCanopy, AHiddenThirdOfTheSkyGrowsTheNoiseAddsMultipathAndReportsBoth) {
  // A row of trees to the east: every satellite with an eastward component hidden. On the 3 x 4
  // grid that is 4 of 12 (one per outer ring at azimuth 90, two on the middle ring at 45 and 135).
  const GpsParams p = canopyParams();
  const SkyOcclusionQuery east = [](const Eigen::Vector3d&, const Eigen::Vector3d& d) { return d.x() > 0.1; };
  const CanopyRun r = runCanopy(p, east, 20000, 5);
  EXPECT_EQ(r.visible, 8);
  // The model: noise x sqrt(12 / 8), multipath std 1.5 m x the hidden third.
  const double h = std::hypot(0.25 * std::sqrt(12.0 / 8.0), 1.5 / 3.0);
  EXPECT_NEAR(r.reported_h, h, 1e-12);
  for (int a = 0; a < 3; ++a) {
    // The errors have the reported spread: normalised std 1 (2000 s, 0.5 s bias correlation:
    // some 2000 independent biases; 6 % is about 3 of the estimate's sigma), mean ~0.
    EXPECT_NEAR(r.normalised.stddev()[a], 1.0, 0.06) << a;
    EXPECT_NEAR(r.normalised.mean()[a], 0.0, 0.08) << a;
  }
  EXPECT_GT(r.error.stddev()[0], 1.5 * 0.25);  // clearly worse than the open field
}

TEST(GpsCanopy, NoFixWhenFewerThanTheMinimumAreInView) {
  const GpsParams p = canopyParams();
  // Fully covered: nothing in view, never a fix.
  const CanopyRun covered = runCanopy(p, [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return true; }, 500, 6);
  EXPECT_EQ(covered.visible, 0);
  EXPECT_EQ(covered.fixes, 0);
  // Only the top ring (4 satellites, elevation > 60 deg) in view: exactly the minimum, fixes.
  const SkyOcclusionQuery top = [](const Eigen::Vector3d&, const Eigen::Vector3d& d) { return d.z() < 0.85; };
  EXPECT_EQ(runCanopy(p, top, 500, 6).visible, 4);
  EXPECT_EQ(runCanopy(p, top, 500, 6).fixes, 500);
  GpsParams five = p;
  five.canopy.min_satellites = 5;
  EXPECT_EQ(runCanopy(five, top, 500, 6).fixes, 0);
}

TEST(GpsCanopy, SameSeedSameFixesAndTheRaysStartAtTheAntenna) {
  const GpsParams p = canopyParams();
  std::vector<Eigen::Vector3d> origins;
  const SkyOcclusionQuery half = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    origins.push_back(o);
    return d.y() > 0.0;
  };
  GpsModel a(p, 8), b(p, 8);
  a.setSkyOcclusion(half);
  b.setSkyOcclusion(half);
  for (int i = 0; i < 50; ++i) {
    const auto fa = a.measure(i * 0.1, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero());
    const auto fb = b.measure(i * 0.1, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero());
    ASSERT_EQ(fa.has_value(), fb.has_value());
    if (fa) {
      EXPECT_EQ(fa->position.latitude_deg, fb->position.latitude_deg);
    }
  }
  ASSERT_FALSE(origins.empty());
  EXPECT_TRUE(origins.front().isApprox(Eigen::Vector3d(1, 2, 3.05)));
}

TEST(GpsCanopy, ConfigLoadsAndRefusesAnImpossibleMinimum) {
  const auto ok = YamlReader::fromString("gps:\n  canopy: {enabled: true, rings: 2, satellites_per_ring: 6}\n", "s.yaml");
  const GpsParams p = loadGpsParams(ok.child("gps"));
  EXPECT_TRUE(p.canopy.enabled);
  EXPECT_EQ(p.canopy.satellites(), 12);
  const auto bad = YamlReader::fromString("gps:\n  canopy: {rings: 1, satellites_per_ring: 3}\n", "s.yaml");
  try {
    loadGpsParams(bad.child("gps"));
    FAIL() << "a minimum above the constellation accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "gps.canopy.min_satellites") << e.what();
  }
}
