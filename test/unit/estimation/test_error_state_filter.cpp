// The error-state filter against closed forms and brute-force references.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "agri_fly/common/random.h"
#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/common/rotation.h"
#include "agri_fly/estimation/error_state_filter.h"

namespace agri_fly {
namespace {

ErrorStateCovariance randomCovariance(Random& rng) {
  Eigen::Matrix<double, kErrorStateDim, kErrorStateDim> a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = rng.gaussian(0.1);
  return a * a.transpose() + 1e-3 * ErrorStateCovariance::Identity();
}

const Eigen::Vector3d kRestForce(0.0, 0.0, kGravity);

TEST(Rotation, ExpAndErrorAreInverse) {
  Random rng(3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond q = quaternionExp(rng.gaussian3(1.0));
    const Eigen::Vector3d d = rng.gaussian3(0.5);
    EXPECT_LT((attitudeError(q, q * quaternionExp(d)) - d).norm(), 1e-12);
  }
  // Exp of a rotation about z by a is the AngleAxis of a.
  const Eigen::Quaterniond q = quaternionExp(Eigen::Vector3d(0, 0, 0.7));
  EXPECT_NEAR(q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()))), 0.0, 1e-14);
}

TEST(ErrorStateFilter, RestIsAFixedPoint) {
  ErrorStateFilter filter;
  NavState s;
  s.position_m = Eigen::Vector3d(1, 2, 3);
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  filter.reset(s, ErrorStateCovariance::Identity() * 0.01);
  for (int i = 0; i < 5000; ++i) filter.predict(kRestForce, Eigen::Vector3d::Zero(), kRestForce, Eigen::Vector3d::Zero(), 0.002);
  EXPECT_LT((filter.state().position_m - s.position_m).norm(), 1e-9);
  EXPECT_LT(filter.state().velocity_mps.norm(), 1e-9);
  EXPECT_LT(filter.state().attitude.angularDistance(s.attitude), 1e-12);
}

TEST(ErrorStateFilter, ConstantAccelerationAndRateMatchClosedForm) {
  // Level body, yawed by 90 deg, accelerating at 1.5 m/s^2 along body x (= world y).
  ErrorStateFilter filter;
  NavState s;
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  s.velocity_mps = Eigen::Vector3d(0.5, 0, 0);
  s.accel_bias_mps2 = Eigen::Vector3d(0.1, 0, 0);  // the filter subtracts its bias estimate
  filter.reset(s, ErrorStateCovariance::Identity());
  const Eigen::Vector3d f(1.6, 0.0, kGravity);
  const double dt = 0.002, t = 2.0;
  for (int i = 0; i < 1000; ++i) filter.predict(f, Eigen::Vector3d::Zero(), f, Eigen::Vector3d::Zero(), dt);
  const Eigen::Vector3d expected = s.velocity_mps * t + 0.5 * Eigen::Vector3d(0, 1.5, 0) * t * t;
  EXPECT_LT((filter.state().position_m - expected).norm(), 1e-9);
  EXPECT_LT((filter.state().velocity_mps - Eigen::Vector3d(0.5, 3.0, 0)).norm(), 1e-9);

  // Pure rotation at 0.8 rad/s about body z for 2 s (minus a 0.05 rad/s gyro bias estimate).
  ErrorStateFilter spin;
  NavState r;
  r.gyro_bias_radps = Eigen::Vector3d(0, 0, 0.05);
  spin.reset(r, ErrorStateCovariance::Identity());
  const Eigen::Vector3d w(0, 0, 0.85);
  for (int i = 0; i < 1000; ++i) spin.predict(kRestForce, w, kRestForce, w, dt);
  const Eigen::Quaterniond expected_q(Eigen::AngleAxisd(1.6, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(spin.state().attitude.angularDistance(expected_q), 1e-9);
}

TEST(ErrorStateFilter, CovariancePropagationMatchesDenseBruteForce) {
  // Reference: the full 15x15 F built entry by entry, P' = F P F^T + Q.
  Random rng(7);
  ErrorStateFilterParams params;
  for (int trial = 0; trial < 20; ++trial) {
    ErrorStateFilter filter(params);
    NavState s;
    s.attitude = quaternionExp(rng.gaussian3(1.0));
    s.velocity_mps = rng.gaussian3(2.0);
    s.accel_bias_mps2 = rng.gaussian3(0.1);
    s.gyro_bias_radps = rng.gaussian3(0.01);
    const ErrorStateCovariance p0 = randomCovariance(rng);
    filter.reset(s, p0);
    const Eigen::Vector3d f0 = rng.gaussian3(3.0) + kRestForce, w0 = rng.gaussian3(1.0);
    const Eigen::Vector3d f1 = rng.gaussian3(3.0) + kRestForce, w1 = rng.gaussian3(1.0);
    const double dt = 0.001 + 0.004 * rng.uniform();
    filter.predict(f0, w0, f1, w1, dt);

    const Eigen::Vector3d f = 0.5 * (f0 + f1) - s.accel_bias_mps2, w = 0.5 * (w0 + w1) - s.gyro_bias_radps;
    const Eigen::Matrix3d r_mid = (s.attitude * quaternionExp(0.5 * w * dt)).toRotationMatrix();
    ErrorStateCovariance F = ErrorStateCovariance::Identity();
    F.block<3, 3>(kErrPos, kErrVel) = Eigen::Matrix3d::Identity() * dt;
    F.block<3, 3>(kErrVel, kErrAtt) = -r_mid * skew(f) * dt;
    F.block<3, 3>(kErrVel, kErrAccelBias) = -r_mid * dt;
    F.block<3, 3>(kErrAtt, kErrAtt) = quaternionExp(-w * dt).toRotationMatrix();
    F.block<3, 3>(kErrAtt, kErrGyroBias) = -Eigen::Matrix3d::Identity() * dt;
    ErrorStateCovariance Q = ErrorStateCovariance::Zero();
    const double r = params.imu_rate_hz;
    for (int i = 0; i < 3; ++i) {
      Q(kErrVel + i, kErrVel + i) = std::pow(params.accel_noise_stddev_mps2, 2) * dt / r;
      Q(kErrAtt + i, kErrAtt + i) = std::pow(params.gyro_noise_stddev_radps, 2) * dt / r;
      Q(kErrAccelBias + i, kErrAccelBias + i) = std::pow(params.accel_bias_random_walk_mps2_sqrts, 2) * dt;
      Q(kErrGyroBias + i, kErrGyroBias + i) = std::pow(params.gyro_bias_random_walk_radps_sqrts, 2) * dt;
    }
    const ErrorStateCovariance expected = F * p0 * F.transpose() + Q;
    EXPECT_LT((filter.covariance() - expected).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}

TEST(ErrorStateFilter, CovarianceGrowthAtRestMatchesContinuousClosedForm) {
  // Only accelerometer white noise, level at rest: velocity variance q t and position variance
  // q t^3 / 3 per axis, q = sigma^2 / rate (the noise density squared).
  ErrorStateFilterParams params;
  params.accel_noise_stddev_mps2 = 0.2;
  params.gyro_noise_stddev_radps = 0.0;
  params.accel_bias_random_walk_mps2_sqrts = 0.0;
  params.gyro_bias_random_walk_radps_sqrts = 0.0;
  ErrorStateFilter filter(params);
  filter.reset(NavState(), ErrorStateCovariance::Zero());
  const double t = 10.0, dt = 0.002;
  for (int i = 0; i < 5000; ++i) filter.predict(kRestForce, Eigen::Vector3d::Zero(), kRestForce, Eigen::Vector3d::Zero(), dt);
  const double q = 0.2 * 0.2 / 500.0;
  EXPECT_NEAR(filter.covariance()(kErrVel, kErrVel), q * t, 1e-12);
  EXPECT_NEAR(filter.covariance()(kErrPos, kErrPos) / (q * t * t * t / 3.0), 1.0, 1e-3);

  // Gyro noise alone grows the heading variance linearly.
  ErrorStateFilterParams gyro_only = params;
  gyro_only.accel_noise_stddev_mps2 = 0.0;
  gyro_only.gyro_noise_stddev_radps = 0.1;
  ErrorStateFilter yaw(gyro_only);
  yaw.reset(NavState(), ErrorStateCovariance::Zero());
  for (int i = 0; i < 5000; ++i) yaw.predict(kRestForce, Eigen::Vector3d::Zero(), kRestForce, Eigen::Vector3d::Zero(), dt);
  EXPECT_NEAR(yaw.covariance()(kErrAtt + 2, kErrAtt + 2), 0.01 / 500.0 * t, 1e-12);
}

TEST(ErrorStateFilter, PositionUpdateMatchesTextbookKalman) {
  Random rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    ErrorStateFilter filter;
    NavState s;
    s.position_m = rng.gaussian3(5.0);
    s.attitude = quaternionExp(rng.gaussian3(1.0));
    const ErrorStateCovariance p0 = randomCovariance(rng);
    filter.reset(s, p0);
    const Eigen::Vector3d z = s.position_m + rng.gaussian3(0.5);
    const Eigen::Matrix3d r = Eigen::Vector3d(0.06, 0.07, 0.09).asDiagonal();
    const InnovationCheck check = filter.checkPosition(z, r);
    filter.updatePosition(z, r);

    Eigen::Matrix<double, 3, kErrorStateDim> h = Eigen::Matrix<double, 3, kErrorStateDim>::Zero();
    h.block<3, 3>(0, kErrPos).setIdentity();
    const Eigen::Matrix3d S = h * p0 * h.transpose() + r;
    const Eigen::Matrix<double, kErrorStateDim, 3> K = p0 * h.transpose() * S.inverse();
    const ErrorStateVector dx = K * (z - s.position_m);
    // With the optimal gain, Joseph form equals (I - K H) P; then the injection's reset Jacobian
    // G = I - [dtheta / 2]x on the attitude block.
    ErrorStateCovariance G = ErrorStateCovariance::Identity();
    G.block<3, 3>(kErrAtt, kErrAtt) -= skew(0.5 * dx.segment<3>(kErrAtt));
    const ErrorStateCovariance p_simple = G * (ErrorStateCovariance::Identity() - K * h) * p0 * G.transpose();
    EXPECT_NEAR(check.nis, (z - s.position_m).dot(S.inverse() * (z - s.position_m)), 1e-9);
    EXPECT_LT((filter.state().position_m - (s.position_m + dx.segment<3>(kErrPos))).norm(), 1e-10);
    EXPECT_LT((filter.state().velocity_mps - dx.segment<3>(kErrVel)).norm(), 1e-10);
    EXPECT_LT(attitudeError(s.attitude * quaternionExp(dx.segment<3>(kErrAtt)), filter.state().attitude).norm(), 1e-10);
    EXPECT_LT((filter.covariance() - p_simple).cwiseAbs().maxCoeff(), 1e-10);
    // Symmetric and positive definite.
    EXPECT_LT((filter.covariance() - filter.covariance().transpose()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_GT(filter.covariance().selfadjointView<Eigen::Lower>().eigenvalues().minCoeff(), 0.0);
  }
}

TEST(ErrorStateFilter, NonFiniteInnovationIsFlagged) {
  ErrorStateFilter filter;
  filter.reset(NavState(), ErrorStateCovariance::Identity());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(filter.checkPosition(Eigen::Vector3d(nan, 0, 0), Eigen::Matrix3d::Identity()).finite);
  EXPECT_FALSE(filter.checkVelocity(Eigen::Vector3d::Zero(), -2.0 * Eigen::Matrix3d::Identity()).finite);
  EXPECT_TRUE(filter.checkPosition(Eigen::Vector3d(1, 0, 0), Eigen::Matrix3d::Identity()).finite);
  EXPECT_TRUE(filter.finite());
}

TEST(ErrorStateFilterParams, ValidateNamesTheBadField) {
  EXPECT_EQ(ErrorStateFilterParams().validate(), "");
  ErrorStateFilterParams p;
  p.imu_rate_hz = 0.0;
  EXPECT_NE(p.validate().find("imu_rate_hz"), std::string::npos);
  p = ErrorStateFilterParams();
  p.gyro_noise_stddev_radps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(p.validate().find("gyro_noise_stddev_radps"), std::string::npos);
  p = ErrorStateFilterParams();
  p.accel_bias_random_walk_mps2_sqrts = -1.0;
  EXPECT_NE(p.validate().find("accel_bias_random_walk"), std::string::npos);
}

}  // namespace
}  // namespace agri_fly
