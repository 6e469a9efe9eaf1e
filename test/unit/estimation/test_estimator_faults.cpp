// The estimator around the filter: alignment, lockstep output, stamp ordering, convergence from a
// wrong start, and the faults a vehicle meets (dropouts, jumps, NaN samples, divergence).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "agri_fly/common/rotation.h"
#include "agri_fly/estimation/imu_gps_estimator.h"
#include "figure8_truth.h"

namespace agri_fly {
namespace {

using test::SimulationSetup;
using test::TickView;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = M_PI / 180.0;

double positionSigma(const StateEstimate& e) {
  return std::sqrt(e.covariance.block<3, 3>(kErrPos, kErrPos).trace());
}
double positionError(const TickView& v) { return (v.estimate.state.position_m - v.truth.position_m).norm(); }
double attitudeErrorDeg(const TickView& v) {
  return attitudeError(v.estimate.state.attitude, v.truth.attitude).norm() / kDeg;
}
bool near(double a, double b) { return std::abs(a - b) < 1e-6; }

TEST(ImuGpsEstimatorParams, DefaultsValidAndBadValuesNamed) {
  EXPECT_EQ(ImuGpsEstimatorParams().validate(), "");
  ImuGpsEstimatorParams p;
  p.gate_sigma = kNaN;
  EXPECT_NE(p.validate().find("gate_sigma"), std::string::npos);
  p = ImuGpsEstimatorParams();
  p.static_timeout_s = 0.5;  // shorter than the still window it waits for
  EXPECT_NE(p.validate().find("static_timeout_s"), std::string::npos);
  p = ImuGpsEstimatorParams();
  p.filter.accel_noise_stddev_mps2 = -1;
  EXPECT_NE(p.validate().find("filter: accel_noise_stddev_mps2"), std::string::npos);
}

TEST(ImuGpsEstimator, OneEstimatePerImuSampleEvenWhileInitialising) {
  SimulationSetup setup;
  setup.duration_s = 3.0;
  ImuGpsEstimatorParams params;
  params.initial_position_m = Eigen::Vector3d(7, 8, 9);
  ImuGpsEstimator estimator(params);
  int ticks = 0, initialising = 0;
  double aligned_at = -1.0;
  simulate(setup, estimator, [&](const TickView& v) {
    ++ticks;
    EXPECT_DOUBLE_EQ(v.estimate.stamp_s, v.t_s);
    EXPECT_TRUE(v.estimate.state.position_m.allFinite());
    if (v.estimate.health == EstimatorHealth::kInitialising) {
      ++initialising;
      // Large covariance while guessing.
      EXPECT_GT(positionSigma(v.estimate), 3.0);
      // The very first answer comes before any fix: the configured position.
      if (v.t_s == 0.0) {
        EXPECT_EQ(v.estimate.state.position_m, params.initial_position_m);
      }
      // Afterwards the fixes so far, which are within a metre of the truth.
      if (v.t_s > 0.05) {
        EXPECT_LT(positionError(v), 1.0);
      }
    } else if (aligned_at < 0) {
      aligned_at = v.t_s;
    }
  });
  EXPECT_EQ(ticks, 1501);
  // A still window (the truth hovers until 1.5 s) with >= 5 fixes: aligned when the window is full.
  EXPECT_NEAR(aligned_at, params.static_duration_s, 0.001);
  EXPECT_EQ(initialising, static_cast<int>(std::lround(params.static_duration_s * 500)));
}

TEST(ImuGpsEstimator, StaticAlignmentLevelsFromGravityAndTakesYawFromConfig) {
  SimulationSetup setup;
  setup.duration_s = 1.2;
  setup.trajectory.start_s = 10.0;  // still throughout
  setup.trajectory.yaw0_rad = 0.3;
  ImuGpsEstimatorParams params;
  params.initial_yaw_rad = 0.3;
  ImuGpsEstimator estimator(params);
  Eigen::Vector3d last_error;
  Eigen::Vector3d gyro_bias_error;
  simulate(setup, estimator, [&](const TickView& v) {
    last_error = attitudeError(v.estimate.state.attitude, v.truth.attitude);
    gyro_bias_error = v.imu.gyroBias() - v.estimate.state.gyro_bias_radps;
  });
  ASSERT_TRUE(estimator.initialised());
  // Tilt error is what the horizontal accelerometer bias fakes: |b_a| / g ~ 0.3 deg at 1 sigma.
  EXPECT_LT(std::hypot(last_error.x(), last_error.y()), 1.5 * kDeg);
  EXPECT_LT(std::abs(last_error.z()), 0.2 * kDeg);
  // Gyro bias from 500 still samples of 0.1 rad/s noise: 0.0045 rad/s per axis at 1 sigma.
  EXPECT_LT(gyro_bias_error.norm(), 0.015);
  EXPECT_EQ(estimator.diagnostics().health, EstimatorHealth::kOk);
}

TEST(ImuGpsEstimator, ProcessingIsIndependentOfArrivalOrderAtEqualStamps) {
  // Two estimators see the same data; one gets each fix before the IMU sample of the same stamp,
  // the other after it. Stamp order (IMU first at equal stamps) makes them bit-identical.
  SimulationSetup setup;
  setup.duration_s = 8.0;
  const test::Figure8Truth truth(setup.trajectory);
  ImuModel imu(setup.imu, 5);
  GpsModel gps(setup.gps, 6);
  ImuGpsEstimator gps_first((ImuGpsEstimatorParams())), imu_first((ImuGpsEstimatorParams()));
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * 0.002;
    const RigidBodyState s = truth.at(t);
    const ImuSample sample = imu.measure(t, s, s.acceleration_mps2, k ? 0.002 : 0.0);
    std::optional<GpsFix> fix;
    if (k % 50 == 0) fix = gps.measure(t, s.position_m, s.velocity_mps);
    if (fix) gps_first.addGpsFix(*fix);
    const StateEstimate a = gps_first.addImu(sample);
    const StateEstimate b = imu_first.addImu(sample);
    if (fix) imu_first.addGpsFix(*fix);
    ASSERT_EQ(a.state.position_m, b.state.position_m) << "t " << t;
    ASSERT_EQ(a.state.attitude.coeffs(), b.state.attitude.coeffs());
    ASSERT_EQ(a.covariance, b.covariance);
  }
  EXPECT_GT(gps_first.diagnostics().gps_accepted_count, 60u);
  EXPECT_EQ(gps_first.diagnostics().gps_late_count, 0u);
}

TEST(ImuGpsEstimator, ConvergesFrom3mAnd10DegInitialError) {
  for (int seed = 1; seed <= 5; ++seed) {
    SimulationSetup setup;
    setup.seed = 77 + seed;
    setup.duration_s = 30.0;
    setup.trajectory.start_s = 0.0;  // moving (entering the figure-8) from the first sample
    const test::Figure8Truth truth(setup.trajectory);
    const RigidBodyState t0 = truth.at(0.0);
    Random rng(seed);
    // 3 m in a random direction, 10 deg about a random axis (tilt and yaw), 1 m/s.
    const Eigen::Vector3d dp = rng.gaussian3(1.0).normalized() * 3.0;
    const Eigen::Vector3d dtheta = rng.gaussian3(1.0).normalized() * 10.0 * kDeg;
    NavState start;
    start.position_m = t0.position_m + dp;
    start.velocity_mps = t0.velocity_mps + rng.gaussian3(1.0).normalized();
    start.attitude = t0.attitude * quaternionExp(dtheta);
    ErrorStateCovariance p0 = ErrorStateCovariance::Zero();
    ImuGpsEstimatorParams params;
    // The bias priors are the simulated IMU's turn-on spreads (the filter's defaults are matched).
    const double d[5] = {3.0 * 3.0, 3.0 * 3.0, std::pow(10 * kDeg, 2), std::pow(params.accel_bias_initial_stddev_mps2, 2),
                         std::pow(params.gyro_bias_initial_stddev_radps, 2)};
    for (int b = 0; b < 5; ++b) p0.block<3, 3>(3 * b, 3 * b) = Eigen::Matrix3d::Identity() * d[b];
    ImuGpsEstimator estimator(params);
    estimator.initialize(-0.002, start, p0);
    double worst_late_position = 0, worst_late_tilt = 0, worst_late_yaw = 0;
    Eigen::Vector3d final_error, final_sigma;
    simulate(setup, estimator, [&](const TickView& v) {
      if (v.t_s >= 20.0) {
        worst_late_position = std::max(worst_late_position, positionError(v));
        const Eigen::Vector3d e = attitudeError(v.estimate.state.attitude, v.truth.attitude) / kDeg;
        worst_late_tilt = std::max(worst_late_tilt, std::hypot(e.x(), e.y()));
        worst_late_yaw = std::max(worst_late_yaw, std::abs(e.z()));
        final_error = e;
        final_sigma = v.estimate.covariance.block<3, 3>(kErrAtt, kErrAtt).diagonal().cwiseSqrt() / kDeg;
      }
      if (near(v.t_s, 0.0)) {
        EXPECT_NEAR(positionError(v), 3.0, 0.05);
      }
    });
    EXPECT_LT(worst_late_position, 0.6) << "seed " << seed;
    // Tilt is pinned by the accelerometer; heading only through the figure-8's horizontal
    // accelerations, so it settles to ~2 deg (1 sigma) rather than to zero.
    EXPECT_LT(worst_late_tilt, 2.5) << "seed " << seed;  // steady tilt sigma ~0.6 deg per axis
    EXPECT_LT(worst_late_yaw, 5.0) << "seed " << seed;
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(final_error[i]), 3.5 * final_sigma[i]) << "seed " << seed;
    // The first fixes are 3 m off a 3 m sigma: inside the 6-sigma gate, never rejected.
    EXPECT_EQ(estimator.diagnostics().gps_rejected_count, 0u);
    EXPECT_EQ(estimator.diagnostics().health, EstimatorHealth::kOk);
  }
}

TEST(ImuGpsEstimator, CoastsThroughA5sDropoutAndRecovers) {
  SimulationSetup setup;
  setup.seed = 21;
  setup.duration_s = 25.0;
  setup.gps.dropouts.push_back({10.0, 15.0});
  ImuGpsEstimator estimator((ImuGpsEstimatorParams()));
  double sigma_before = 0, sigma_end_of_dropout = 0, error_end_of_dropout = 0, worst_after = 0;
  bool degraded_in_dropout = true, ok_after = false;
  simulate(setup, estimator, [&](const TickView& v) {
    if (near(v.t_s, 9.99)) sigma_before = positionSigma(v.estimate);
    if (v.t_s > 10.6 && v.t_s < 15.0) degraded_in_dropout &= v.estimate.health == EstimatorHealth::kDegraded;
    if (near(v.t_s, 14.99)) {
      sigma_end_of_dropout = positionSigma(v.estimate);
      error_end_of_dropout = positionError(v);
    }
    if (v.t_s > 17.0) worst_after = std::max(worst_after, positionError(v));
    if (near(v.t_s, 25.0)) ok_after = v.estimate.health == EstimatorHealth::kOk;
  });
  EXPECT_TRUE(degraded_in_dropout);
  EXPECT_GT(sigma_end_of_dropout, 3.0 * sigma_before);  // the covariance grew while coasting
  EXPECT_LT(error_end_of_dropout, 3.0 * sigma_end_of_dropout);  // ... and covered the real drift
  EXPECT_LT(worst_after, 0.6);
  EXPECT_TRUE(ok_after);
  EXPECT_EQ(estimator.diagnostics().gps_rejected_count, 0u);  // the first fix back is accepted
}

TEST(ImuGpsEstimator, RejectsA20mOutlier) {
  SimulationSetup setup;
  setup.seed = 22;
  setup.duration_s = 15.0;
  setup.gps.jumps.push_back({12.0, 12.05, Eigen::Vector3d(20.0, 0.0, 0.0)});  // exactly one fix
  ImuGpsEstimator estimator((ImuGpsEstimatorParams()));
  double worst = 0;
  simulate(setup, estimator, [&](const TickView& v) {
    if (v.t_s > 11.0) worst = std::max(worst, positionError(v));
  });
  const auto& d = estimator.diagnostics();
  EXPECT_EQ(d.gps_rejected_count, 1u);
  EXPECT_EQ(d.reset_count, 0u);
  EXPECT_LT(worst, 0.6);
  EXPECT_EQ(d.health, EstimatorHealth::kOk);
}

TEST(ImuGpsEstimator, PersistentJumpIsTrustedAfterRepeatedRejections) {
  // A 20 m jump that lasts 4 s: after 10 rejections the estimator believes the GPS (it is the
  // only absolute reference), reports diverged until it has re-converged, and does it again
  // when the jump ends.
  SimulationSetup setup;
  setup.seed = 23;
  setup.duration_s = 24.0;
  setup.gps.jumps.push_back({10.0, 14.0, Eigen::Vector3d(20.0, 0.0, 0.0)});
  ImuGpsEstimatorParams params;
  ImuGpsEstimator estimator(params);
  bool diverged_seen = false;
  double offset_during = 0;
  simulate(setup, estimator, [&](const TickView& v) {
    diverged_seen |= v.estimate.health == EstimatorHealth::kDiverged;
    if (near(v.t_s, 13.5)) offset_during = v.estimate.state.position_m.x() - v.truth.position_m.x();
  });
  const auto& d = estimator.diagnostics();
  EXPECT_EQ(d.reset_count, 2u);
  EXPECT_EQ(d.gps_rejected_count, 2u * params.max_consecutive_rejections);  // the resetting fix is a rejection too
  EXPECT_TRUE(diverged_seen);
  EXPECT_GE(d.divergence_count, 2u);
  EXPECT_NEAR(offset_during, 20.0, 1.0);
  EXPECT_EQ(d.health, EstimatorHealth::kOk);
}

TEST(ImuGpsEstimator, NanSamplesAreRejectedAndCounted) {
  SimulationSetup setup;
  setup.seed = 24;
  setup.duration_s = 14.0;
  ImuGpsEstimator estimator((ImuGpsEstimatorParams()));
  double worst = 0;
  bool degraded_seen = false;
  simulate(
      setup, estimator,
      [&](const TickView& v) {
        EXPECT_TRUE(v.estimate.state.position_m.allFinite());
        EXPECT_TRUE(v.estimate.covariance.allFinite());
        if (v.t_s > 9.0) worst = std::max(worst, positionError(v));
        degraded_seen |= v.estimate.health == EstimatorHealth::kDegraded;
      },
      [&](double t, ImuSample& imu, std::optional<GpsFix>& fix) {
        if (t >= 10.0 && t < 10.01) imu.specific_force_mps2.y() = kNaN;          // 5 IMU samples
        if (t >= 10.5 && t < 10.51) imu.angular_velocity_radps.x() = kNaN;      // 5 more
        if (fix && t >= 11.0 && t < 11.3) fix->position.latitude_deg = kNaN;    // 3 fixes
      });
  const auto& d = estimator.diagnostics();
  EXPECT_EQ(d.imu_nan_count, 10u);
  EXPECT_EQ(d.gps_nan_count, 3u);
  EXPECT_EQ(d.gps_rejected_count, 0u);
  EXPECT_TRUE(degraded_seen);
  EXPECT_LT(worst, 0.6);
  EXPECT_EQ(d.health, EstimatorHealth::kOk);
}

TEST(ImuGpsEstimator, LongDropoutIsReportedAsDivergedAndRecovers) {
  SimulationSetup setup;
  setup.seed = 25;
  setup.duration_s = 30.0;
  setup.gps.dropouts.push_back({6.0, 20.0});
  ImuGpsEstimatorParams params;
  params.diverged_position_stddev_m = 2.0;
  ImuGpsEstimator estimator(params);
  std::vector<EstimatorHealth> sequence;
  simulate(setup, estimator, [&](const TickView& v) {
    if (sequence.empty() || sequence.back() != v.estimate.health) sequence.push_back(v.estimate.health);
  });
  using H = EstimatorHealth;
  const std::vector<H> expected = {H::kInitialising, H::kOk, H::kDegraded, H::kDiverged, H::kOk};
  EXPECT_EQ(sequence, expected);
  EXPECT_EQ(estimator.diagnostics().divergence_count, 1u);
}

TEST(ImuGpsEstimator, NonFiniteFilterIsDetectedAndWarmRestarted) {
  SimulationSetup setup;
  setup.seed = 26;
  setup.duration_s = 16.0;
  ImuGpsEstimator estimator((ImuGpsEstimatorParams()));
  std::vector<EstimatorHealth> sequence;
  double worst_end = 0;
  simulate(
      setup, estimator,
      [&](const TickView& v) {
        EXPECT_TRUE(v.estimate.state.position_m.allFinite()) << v.t_s;
        EXPECT_TRUE(v.estimate.covariance.allFinite()) << v.t_s;
        if (sequence.empty() || sequence.back() != v.estimate.health) sequence.push_back(v.estimate.health);
        if (v.t_s > 10.0) worst_end = std::max(worst_end, positionError(v));
      },
      [&](double t, ImuSample& imu, std::optional<GpsFix>&) {
        if (near(t, 5.0)) imu.specific_force_mps2.x() = 1e308;  // finite, but overflows the state
      });
  using H = EstimatorHealth;
  const std::vector<H> expected = {H::kInitialising, H::kOk, H::kDiverged, H::kOk};
  EXPECT_EQ(sequence, expected);
  EXPECT_EQ(estimator.diagnostics().divergence_count, 1u);
  EXPECT_LT(worst_end, 0.6);
}

TEST(ImuGpsEstimator, StartInFlightAlignsFromFixesAfterTheTimeout) {
  // The figure-8 began 5 s before the first sample: no still window ever comes (the GPS speed
  // test sees the motion even where the accelerometer alone would not).
  SimulationSetup setup;
  setup.seed = 28;
  setup.duration_s = 30.0;
  setup.trajectory.start_s = -5.0;
  const test::Figure8Truth truth(setup.trajectory);
  const Eigen::Quaterniond q0 = truth.at(0.0).attitude;
  ImuGpsEstimatorParams params;
  // The operator knows the heading to within a few degrees.
  params.initial_yaw_rad = yawOf(q0) + 5.0 * kDeg;
  ImuGpsEstimator estimator(params);
  double aligned_at = -1, worst_end = 0, worst_att_end = 0;
  simulate(setup, estimator, [&](const TickView& v) {
    if (aligned_at < 0 && v.estimate.health != EstimatorHealth::kInitialising) aligned_at = v.t_s;
    if (v.t_s > 20.0) {
      worst_end = std::max(worst_end, positionError(v));
      worst_att_end = std::max(worst_att_end, attitudeErrorDeg(v));
    }
  });
  EXPECT_NEAR(aligned_at, params.static_timeout_s, 0.01);
  EXPECT_LT(worst_end, 0.6);
  EXPECT_LT(worst_att_end, 5.0);
}

TEST(ImuGpsEstimator, GpsVelocityImprovesTheVelocityEstimate) {
  double rms[2];
  for (int use = 0; use < 2; ++use) {
    SimulationSetup setup;
    setup.seed = 27;
    setup.duration_s = 20.0;
    ImuGpsEstimatorParams params;
    params.use_gps_velocity = use == 1;
    ImuGpsEstimator estimator(params);
    double sum = 0;
    long n = 0;
    simulate(setup, estimator, [&](const TickView& v) {
      if (v.t_s > 5.0) {
        sum += (v.estimate.state.velocity_mps - v.truth.velocity_mps).squaredNorm();
        ++n;
      }
    });
    rms[use] = std::sqrt(sum / n);
    if (use) {
      EXPECT_GT(estimator.diagnostics().velocity_accepted_count, 150u);
    }
  }
  EXPECT_LT(rms[1], 0.8 * rms[0]);
}

TEST(ImuGpsEstimator, LateFixesAreCountedAndOldOnesDropped) {
  ImuGpsEstimatorParams params;
  ImuGpsEstimator estimator(params);
  NavState s;
  estimator.initialize(0.0, s, ErrorStateCovariance::Identity());
  ImuSample sample;
  sample.specific_force_mps2 = Eigen::Vector3d(0, 0, kGravity);
  for (int k = 1; k <= 100; ++k) {
    sample.stamp_s = k * 0.002;
    estimator.addImu(sample);
  }
  GpsFix fix;
  fix.position = estimator.tangentPlane().toGeodetic(Eigen::Vector3d(0.1, 0, 0));
  fix.horizontal_stddev_m = fix.vertical_stddev_m = 0.25;
  fix.stamp_s = 0.15;  // 50 ms behind: applied now
  estimator.addGpsFix(fix);
  fix.stamp_s = 0.05;  // 150 ms behind: dropped
  estimator.addGpsFix(fix);
  EXPECT_EQ(estimator.diagnostics().gps_late_count, 2u);
  EXPECT_EQ(estimator.diagnostics().gps_accepted_count, 1u);
}

}  // namespace
}  // namespace agri_fly
