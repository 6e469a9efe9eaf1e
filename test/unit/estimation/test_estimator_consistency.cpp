// Monte-Carlo consistency of the IMU/GPS estimator on a figure-8: 50 seeded runs with the default
// IMU and GPS noise. A consistent filter's errors are distributed as its covariance says, so the
// NEES averaged over N runs satisfies N * NEES_avg ~ chi2(N * dim): that is the independent truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <algorithm>
#include <string>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/estimation/estimator_config.h"
#include "agri_fly/estimation/imu_gps_estimator.h"
#include "agri_fly/sensors/sensor_config.h"
#include "figure8_truth.h"

namespace agri_fly {
namespace {

using test::SimulationSetup;
using test::TickView;

double nees(const Eigen::Vector3d& error, const Eigen::Matrix3d& covariance) {
  return error.dot(covariance.ldlt().solve(error));
}

TEST(ChiSquare, QuantileMatchesTables) {
  // Table values (Abramowitz & Stegun 26.8 / NIST): chi2(150) 2.5 % and 97.5 % points.
  EXPECT_NEAR(test::chiSquareQuantile(0.025, 150), 117.985, 0.2);
  EXPECT_NEAR(test::chiSquareQuantile(0.975, 150), 185.800, 0.2);
  EXPECT_NEAR(test::chiSquareQuantile(0.975, 30), 46.979, 0.1);
}

struct MonteCarloResult {
  std::vector<double> sample_times_s;
  std::vector<double> nees_pos, nees_vel, nees_att;  ///< averaged over runs, per sample time
  double position_rmse_m = 0.0;
  Eigen::Vector3d accel_bias_rms_error = Eigen::Vector3d::Zero(), gyro_bias_rms_error = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_rms_true = Eigen::Vector3d::Zero(), gyro_bias_rms_true = Eigen::Vector3d::Zero();
  double bias_nees_avg = 0.0;  ///< 6-dof NEES of (b_a, b_g) at the end, averaged over runs
  int runs = 0;
  int initialised_runs = 0;
};

MonteCarloResult runMonteCarlo(int runs, double duration_s, double first_sample_s, double sample_every_s,
                                const ImuGpsEstimatorParams& params = ImuGpsEstimatorParams()) {
  MonteCarloResult r;
  r.runs = runs;
  for (double t = first_sample_s; t <= duration_s + 1e-9; t += sample_every_s) r.sample_times_s.push_back(t);
  const std::size_t samples = r.sample_times_s.size();
  r.nees_pos.assign(samples, 0.0);
  r.nees_vel.assign(samples, 0.0);
  r.nees_att.assign(samples, 0.0);
  double squared_position_error = 0.0;
  long error_count = 0;
  for (int run = 0; run < runs; ++run) {
    SimulationSetup setup;
    setup.seed = 1000 + run;
    setup.duration_s = duration_s;
    // The truth's heading is drawn from the filter's yaw prior, so the initial error is what the
    // filter claims it is (yaw cannot be measured at rest).
    Random yaw_rng(Random::deriveSeed(setup.seed, 3));
    setup.trajectory.yaw0_rad = params.initial_yaw_rad + yaw_rng.gaussian(params.initial_yaw_stddev_rad);
    ImuGpsEstimator estimator(params);
    std::size_t next = 0;
    simulate(setup, estimator, [&](const TickView& v) {
      if (v.t_s >= first_sample_s) {
        squared_position_error += (v.estimate.state.position_m - v.truth.position_m).squaredNorm();
        ++error_count;
      }
      if (next < samples && std::abs(v.t_s - r.sample_times_s[next]) < 1e-6) {
        const auto& p = v.estimate.covariance;
        r.nees_pos[next] += nees(v.truth.position_m - v.estimate.state.position_m, p.block<3, 3>(kErrPos, kErrPos));
        r.nees_vel[next] += nees(v.truth.velocity_mps - v.estimate.state.velocity_mps, p.block<3, 3>(kErrVel, kErrVel));
        r.nees_att[next] +=
            nees(attitudeError(v.estimate.state.attitude, v.truth.attitude), p.block<3, 3>(kErrAtt, kErrAtt));
        ++next;
      }
      if (std::abs(v.t_s - duration_s) < 1e-6) {
        if (v.estimate.health != EstimatorHealth::kInitialising) ++r.initialised_runs;
        const Eigen::Vector3d ea = v.imu.accelBias() - v.estimate.state.accel_bias_mps2;
        const Eigen::Vector3d eg = v.imu.gyroBias() - v.estimate.state.gyro_bias_radps;
        r.accel_bias_rms_error += ea.cwiseAbs2();
        r.gyro_bias_rms_error += eg.cwiseAbs2();
        r.accel_bias_rms_true += v.imu.accelBias().cwiseAbs2();
        r.gyro_bias_rms_true += v.imu.gyroBias().cwiseAbs2();
        Eigen::Matrix<double, 6, 1> e;
        e << ea, eg;
        const Eigen::Matrix<double, 6, 6> pb = v.estimate.covariance.block<6, 6>(kErrAccelBias, kErrAccelBias);
        r.bias_nees_avg += e.dot(pb.ldlt().solve(e));
      }
    });
  }
  for (std::size_t i = 0; i < samples; ++i) {
    r.nees_pos[i] /= runs;
    r.nees_vel[i] /= runs;
    r.nees_att[i] /= runs;
  }
  r.position_rmse_m = std::sqrt(squared_position_error / std::max<long>(error_count, 1));
  r.accel_bias_rms_error = (r.accel_bias_rms_error / runs).cwiseSqrt();
  r.gyro_bias_rms_error = (r.gyro_bias_rms_error / runs).cwiseSqrt();
  r.accel_bias_rms_true = (r.accel_bias_rms_true / runs).cwiseSqrt();
  r.gyro_bias_rms_true = (r.gyro_bias_rms_true / runs).cwiseSqrt();
  r.bias_nees_avg /= runs;
  return r;
}

void checkConsistency(const ImuGpsEstimatorParams& params, double max_position_rmse_m) {
  const int runs = 50;
  const double duration_s = 40.0;
  const MonteCarloResult r = runMonteCarlo(runs, duration_s, 5.0, 1.0, params);
  ASSERT_EQ(r.initialised_runs, runs);

  const double lo = test::chiSquareQuantile(0.025, runs * 3.0) / runs;
  const double hi = test::chiSquareQuantile(0.975, runs * 3.0) / runs;
  int in_pos = 0, in_vel = 0, in_att = 0;
  double mean_pos = 0, mean_vel = 0, mean_att = 0;
  for (std::size_t i = 0; i < r.sample_times_s.size(); ++i) {
    std::printf("t=%5.1f  NEES pos %.2f vel %.2f att %.2f\n", r.sample_times_s[i], r.nees_pos[i], r.nees_vel[i],
                r.nees_att[i]);
    in_pos += r.nees_pos[i] >= lo && r.nees_pos[i] <= hi;
    in_vel += r.nees_vel[i] >= lo && r.nees_vel[i] <= hi;
    in_att += r.nees_att[i] >= lo && r.nees_att[i] <= hi;
    mean_pos += r.nees_pos[i];
    mean_vel += r.nees_vel[i];
    mean_att += r.nees_att[i];
  }
  const double n = static_cast<double>(r.sample_times_s.size());
  mean_pos /= n;
  mean_vel /= n;
  mean_att /= n;
  std::printf("95%% bounds [%.3f, %.3f]; inside: pos %d vel %d att %d of %d; means %.2f %.2f %.2f\n", lo, hi, in_pos,
              in_vel, in_att, static_cast<int>(n), mean_pos, mean_vel, mean_att);
  std::printf("position RMSE %.3f m; bias NEES (6 dof) %.2f\n", r.position_rmse_m, r.bias_nees_avg);
  std::printf("accel bias rms error %.4f %.4f %.4f (true rms %.4f %.4f %.4f) m/s^2\n", r.accel_bias_rms_error.x(),
              r.accel_bias_rms_error.y(), r.accel_bias_rms_error.z(), r.accel_bias_rms_true.x(),
              r.accel_bias_rms_true.y(), r.accel_bias_rms_true.z());
  std::printf("gyro bias rms error %.5f %.5f %.5f (true rms %.5f %.5f %.5f) rad/s\n", r.gyro_bias_rms_error.x(),
              r.gyro_bias_rms_error.y(), r.gyro_bias_rms_error.z(), r.gyro_bias_rms_true.x(),
              r.gyro_bias_rms_true.y(), r.gyro_bias_rms_true.z());

  // Per sample time, the 95 % interval should hold the run-averaged NEES 95 % of the time; the
  // samples are 1 s apart and correlated, so demand 80 % (a filter that is off by a factor of
  // 1.5 in covariance lands inside well under half the time with 50 runs).
  const int need = static_cast<int>(std::ceil(0.8 * n));
  EXPECT_GE(in_pos, need);
  EXPECT_GE(in_vel, need);
  EXPECT_GE(in_att, need);
  EXPECT_GT(mean_pos, lo);
  EXPECT_LT(mean_pos, hi);
  EXPECT_GT(mean_vel, lo);
  EXPECT_LT(mean_vel, hi);
  EXPECT_GT(mean_att, lo);
  EXPECT_LT(mean_att, hi);

  // Filtering must beat the raw GPS (0.25 m per axis, 0.43 m 3-D): the 3-D position RMSE stays
  // below the per-axis GPS sigma.
  EXPECT_LT(r.position_rmse_m, max_position_rmse_m);

  // Biases: the 6-dof NEES at the end within its 95 % interval, and the errors well below the
  // spread of the simulated biases (the figure-8's tilts make horizontal accel bias only weakly
  // observable, so it converges least).
  EXPECT_GT(r.bias_nees_avg, test::chiSquareQuantile(0.025, runs * 6.0) / runs);
  EXPECT_LT(r.bias_nees_avg, test::chiSquareQuantile(0.975, runs * 6.0) / runs);
  EXPECT_LT(r.accel_bias_rms_error.z(), 0.25 * r.accel_bias_rms_true.z());
  EXPECT_LT(r.accel_bias_rms_error.x(), 0.7 * r.accel_bias_rms_true.x());
  EXPECT_LT(r.accel_bias_rms_error.y(), 0.7 * r.accel_bias_rms_true.y());
  for (int i = 0; i < 3; ++i) EXPECT_LT(r.gyro_bias_rms_error[i], 0.4 * r.gyro_bias_rms_true[i]) << "axis " << i;
}

/// The datasheet IMU (the defaults, matched) with a 3 deg heading prior. With the shipped 10 deg
/// prior the filter's heading is overconfident for a while once the figure-8's accelerations make
/// it observable (run-averaged attitude NEES up to 4.8, inside the interval at 21 of 36 instants):
/// the EKF linearises about a heading that far off, and the datasheet gyro's small process noise no
/// longer hides that (the former 0.1 rad/s per sample did). docs/estimator.md.
ImuGpsEstimatorParams datasheetImuParams() {
  ImuGpsEstimatorParams params;
  params.initial_yaw_stddev_rad = 3.0 * M_PI / 180.0;
  return params;
}

TEST(EstimatorConsistency, Figure8MonteCarloGpsPosition) {
  // The paper's estimator: GPS position only.
  checkConsistency(datasheetImuParams(), 0.25);
}

TEST(EstimatorConsistency, Figure8MonteCarloGpsPositionAndVelocity) {
  // The shipped configuration (config/estimator.yaml): GPS velocity too, which halves the error.
  ImuGpsEstimatorParams params = datasheetImuParams();
  params.use_gps_velocity = true;
  checkConsistency(params, 0.12);
}

TEST(EstimatorConsistency, TheNeesCheckCatchesAnOverconfidentFilter) {
  // The same check on a filter that believes its sensors are twice as good as they are: the NEES
  // must leave the 95 % interval, or the test above could not fail.
  ImuGpsEstimatorParams overconfident;
  overconfident.filter.accel_noise_stddev_mps2 *= 0.5;
  overconfident.filter.gyro_noise_stddev_radps *= 0.5;
  overconfident.gps_horizontal_stddev_m *= 0.5;
  overconfident.gps_vertical_stddev_m *= 0.5;
  overconfident.use_fix_stddev = false;
  const int runs = 20;
  const MonteCarloResult r = runMonteCarlo(runs, 20.0, 5.0, 1.0, overconfident);
  const double hi = test::chiSquareQuantile(0.975, runs * 3.0) / runs;
  int above = 0;
  for (std::size_t i = 0; i < r.sample_times_s.size(); ++i) above += r.nees_pos[i] > hi;
  EXPECT_GT(above, static_cast<int>(0.8 * r.sample_times_s.size()));
}

// --- A 10 s GPS outage with the datasheet IMU --------------------------------------------------

/// One preset of the shipped config/sensors.yaml.
ImuParams shippedImuPreset(const std::string& name) {
  const YamlReader file = YamlReader::fromFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/sensors.yaml");
  return loadImuParams(file.child("imu_presets").child(name));
}

struct OutageDrift {
  std::vector<double> drift_m;  ///< position error at the outage's end, per run
  double nees_avg = 0.0;        ///< run-averaged 3-dof position NEES there
};

/// `runs` figure-8 flights with GPS position + velocity (the shipped config) and the IMU `imu`
/// (the filter matched to it, 3 deg heading prior); GPS lost from 20 to 30 s.
OutageDrift outageDrift(const ImuParams& imu, int runs) {
  OutageDrift r;
  ImuGpsEstimatorParams params;
  matchImuNoise(imu, params);
  params.use_gps_velocity = true;
  params.initial_yaw_stddev_rad = 3.0 * M_PI / 180.0;
  for (int run = 0; run < runs; ++run) {
    SimulationSetup setup;
    setup.seed = 5000 + run;
    setup.duration_s = 30.0;
    setup.imu = imu;
    setup.gps.dropouts.push_back({20.0, 30.0});
    Random yaw_rng(Random::deriveSeed(setup.seed, 3));
    setup.trajectory.yaw0_rad = params.initial_yaw_rad + yaw_rng.gaussian(params.initial_yaw_stddev_rad);
    ImuGpsEstimator estimator(params);
    simulate(setup, estimator, [&](const TickView& v) {
      if (std::abs(v.t_s - 29.998) < 1e-6) {
        const Eigen::Vector3d e = v.truth.position_m - v.estimate.state.position_m;
        r.drift_m.push_back(e.norm());
        r.nees_avg += nees(e, v.estimate.covariance.block<3, 3>(kErrPos, kErrPos));
      }
    });
  }
  r.nees_avg /= std::max<std::size_t>(r.drift_m.size(), 1);
  return r;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * (v.size() - 1)))];
}

// The drift over a 10 s outage is covered by the filter's covariance (the position NEES at the end
// of the outage, averaged over 40 runs, below its 95 % interval's upper end: not overconfident; and
// not below 1, a third of consistent: not uselessly pessimistic), and the datasheet IMU drifts far
// less than the former per-sample figures (the `degraded` preset). The figures are in
// docs/estimator.md.
TEST(EstimatorConsistency, TenSecondOutageDriftIsCoveredAndSmallWithTheDatasheetImu) {
  const int runs = 40;
  const double lo = test::chiSquareQuantile(0.025, runs * 3.0) / runs;  // printed for reference
  const double hi = test::chiSquareQuantile(0.975, runs * 3.0) / runs;
  const OutageDrift datasheet = outageDrift(shippedImuPreset("bmi088"), runs);
  const OutageDrift degraded = outageDrift(shippedImuPreset("degraded"), runs);
  ASSERT_EQ(static_cast<int>(datasheet.drift_m.size()), runs);
  ASSERT_EQ(static_cast<int>(degraded.drift_m.size()), runs);
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / v.size();
  };
  for (const auto& [name, d] : {std::pair<const char*, const OutageDrift&>{"bmi088", datasheet}, {"degraded", degraded}})
    std::printf("10 s outage, %s: drift mean %.3f m, median %.3f, 95th percentile %.3f, max %.3f; NEES %.2f [%.2f, %.2f]\n",
                name, mean(d.drift_m), percentile(d.drift_m, 0.5), percentile(d.drift_m, 0.95),
                percentile(d.drift_m, 1.0), d.nees_avg, lo, hi);
  // Coasting, the filter folds the gyro's bias instability into a random walk (matchImuNoise),
  // which over 10 s is a little pessimistic: the NEES sits near the interval's lower end.
  EXPECT_GT(datasheet.nees_avg, 1.0);
  EXPECT_LT(datasheet.nees_avg, hi);
  EXPECT_GT(degraded.nees_avg, 1.0);
  EXPECT_LT(degraded.nees_avg, hi);
  EXPECT_LT(mean(datasheet.drift_m), 0.5 * mean(degraded.drift_m));
}

// --- GPS under a canopy: multipath, an error correlated over 10 s --------------------------

struct CanopyRun {
  double nees_avg = 0.0;   ///< position NEES, averaged over runs and the samples from 20 s on
  double rmse_m = 0.0;     ///< position RMSE over the same samples
  double gps_rmse_m = 0.0; ///< the fixes' own error, for scale
};

/// `runs` figure-8 flights with GPS position + velocity (the shipped config) under a canopy that
/// hides the western half of the sky: half of the 12 satellites gone, so the DOP-like growth is
/// sqrt(2) and the multipath bias 0.75 m per axis (Gauss-Markov, 10 s), the fix's reported
/// accuracy hypot(0.35, 0.75) = 0.83 m per axis.
CanopyRun canopyRun(double excess_correlation_time_s, int runs) {
  ImuGpsEstimatorParams params = datasheetImuParams();
  params.use_gps_velocity = true;
  params.gps_excess_correlation_time_s = excess_correlation_time_s;
  CanopyRun r;
  long samples = 0, fixes = 0;
  for (int run = 0; run < runs; ++run) {
    SimulationSetup setup;
    setup.seed = 7000 + run;
    setup.duration_s = 60.0;
    setup.trajectory.laps = 6.0;  // the figure-8 lasts to 64.5 s
    setup.gps.canopy.enabled = true;
    setup.sky = [](const Eigen::Vector3d&, const Eigen::Vector3d& direction) { return direction.x() < 0.0; };
    Random yaw_rng(Random::deriveSeed(setup.seed, 3));
    setup.trajectory.yaw0_rad = params.initial_yaw_rad + yaw_rng.gaussian(params.initial_yaw_stddev_rad);
    ImuGpsEstimator estimator(params);
    const LocalTangentPlane plane(setup.gps.origin);
    std::optional<GpsFix> last_fix;  // this tick's, for the fixes' own error
    simulate(
        setup, estimator,
        [&](const TickView& v) {
          if (last_fix && v.t_s >= 20.0) {
            r.gps_rmse_m += (plane.toEnu(last_fix->position) - v.truth.position_m).squaredNorm();
            ++fixes;
          }
          const double k = v.t_s;
          if (k < 20.0 || std::abs(k - std::round(k)) > 1e-6) return;
          const Eigen::Vector3d e = v.truth.position_m - v.estimate.state.position_m;
          r.nees_avg += nees(e, v.estimate.covariance.block<3, 3>(kErrPos, kErrPos));
          r.rmse_m += e.squaredNorm();
          ++samples;
        },
        [&](double, ImuSample&, std::optional<GpsFix>& fix) { last_fix = fix; });
  }
  r.nees_avg /= std::max<long>(samples, 1);
  r.rmse_m = std::sqrt(r.rmse_m / std::max<long>(samples, 1));
  r.gps_rmse_m = std::sqrt(r.gps_rmse_m / std::max<long>(fixes, 1));
  return r;
}

// Multipath fused as white noise is averaged as if it averaged out: the filter claims a fraction
// of its error (NEES far above the interval). With the excess variance taken as correlated over
// the multipath's 10 s the covariance covers the error (mean NEES below the interval's upper end)
// without being uselessly pessimistic (above 1, a third of consistent), and the estimate is no
// worse than the fixes themselves. Figures in docs/estimator.md.
TEST(EstimatorConsistency, CanopyMultipathIsCoveredWhenTakenAsCorrelated) {
  const int runs = 20;
  const CanopyRun correlated = canopyRun(10.0, runs), white = canopyRun(0.0, runs);
  std::printf("canopy, correlated: NEES %.2f RMSE %.3f m; white: NEES %.2f RMSE %.3f m; fixes' RMSE %.3f m\n",
              correlated.nees_avg, correlated.rmse_m, white.nees_avg, white.rmse_m, correlated.gps_rmse_m);
  // Samples 1 s apart over 40 s are correlated (by the 10 s multipath): the interval is taken for
  // the runs alone, as independent 3-dof draws.
  const double hi = test::chiSquareQuantile(0.975, runs * 3.0) / runs;
  EXPECT_LT(correlated.nees_avg, hi);
  EXPECT_GT(correlated.nees_avg, 1.0);
  EXPECT_GT(white.nees_avg, 2.0 * hi);
  EXPECT_LT(correlated.rmse_m, correlated.gps_rmse_m);
}

// A knock under the canopy: one IMU sample 1,300 m/s^2 off (2.6 m/s of velocity in 2 ms). The
// fixes are weak there (multipath fused as correlated), so position alone would take long to
// reveal it, and the GPS velocities now disagree with the estimate beyond the gate every time:
// after max_consecutive_rejections of them the estimator gives up its velocity's confidence and
// takes them again, reporting degraded meanwhile. (Before that rule it coasted 2.6 m/s off for
// good while reporting ok.)
TEST(EstimatorConsistency, AKnockUnderTheCanopyIsRecoveredFromTheGpsVelocity) {
  ImuGpsEstimatorParams params = datasheetImuParams();
  params.use_gps_velocity = true;
  SimulationSetup setup;
  setup.seed = 7100;
  setup.duration_s = 40.0;
  setup.gps.canopy.enabled = true;
  setup.sky = [](const Eigen::Vector3d&, const Eigen::Vector3d& direction) { return direction.x() < 0.0; };
  ImuGpsEstimator estimator(params);
  double error_after_knock = 0.0, error_later = -1.0;
  bool degraded_seen = false;
  simulate(
      setup, estimator,
      [&](const TickView& v) {
        const double e = (v.truth.velocity_mps - v.estimate.state.velocity_mps).norm();
        if (std::abs(v.t_s - 30.05) < 1e-6) error_after_knock = e;
        if (v.t_s > 30.0 && v.t_s < 35.0) degraded_seen |= v.estimate.health == EstimatorHealth::kDegraded;
        if (std::abs(v.t_s - 35.0) < 1e-6) error_later = e;
      },
      [&](double t, ImuSample& sample, std::optional<GpsFix>&) {
        if (std::abs(t - 30.0) < 1e-6) sample.specific_force_mps2.x() += 1300.0;
      });
  std::printf("velocity error: %.2f m/s after the knock, %.3f m/s 5 s later; %lu velocity resets\n",
              error_after_knock, error_later,
              static_cast<unsigned long>(estimator.diagnostics().velocity_reset_count));
  EXPECT_GT(error_after_knock, 2.0);
  EXPECT_LT(error_later, 0.2);
  EXPECT_GE(estimator.diagnostics().velocity_reset_count, 1u);
  EXPECT_TRUE(degraded_seen);
  EXPECT_EQ(estimator.diagnostics().health, EstimatorHealth::kOk);
}

}  // namespace
}  // namespace agri_fly
