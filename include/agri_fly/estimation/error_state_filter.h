#pragma once
// The error-state (indirect) Kalman filter at the heart of the IMU/GPS estimator.
//
// The nominal state (position, velocity, attitude quaternion, accelerometer and gyro biases) is
// integrated from IMU samples; a 15-dof error state (dp, dv, dtheta, dba, dbg) carries the
// covariance. Attitude error is local (body frame): q_true = q_nominal * Exp(dtheta), which keeps
// the covariance 3x3 and free of the quaternion's unit-norm constraint.
//
// Measurement model assumed for the IMU (it matches agri_fly::ImuModel):
//   specific_force = R^T (a - g) + b_a + n_a,   angular_velocity = w + b_g + n_g
// with g = (0, 0, -kGravity) in ENU world, n_a / n_g white per sample, biases a random walk.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace agri_fly {

/// Size of the error state and the offsets of its blocks.
constexpr int kErrorStateDim = 15;
constexpr int kErrPos = 0, kErrVel = 3, kErrAtt = 6, kErrAccelBias = 9, kErrGyroBias = 12;

using ErrorStateCovariance = Eigen::Matrix<double, kErrorStateDim, kErrorStateDim>;
using ErrorStateVector = Eigen::Matrix<double, kErrorStateDim, 1>;

/// The filter's nominal (best-guess) navigation state.
struct NavState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();          ///< world ENU
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();        ///< world ENU
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body (FLU) -> world
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();     ///< body frame
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();     ///< body frame
};

/// Noise model of the filter. Defaults match agri_fly::ImuParams / GpsParams so a filter built
/// with defaults is statistically matched to the default simulated sensors.
struct ErrorStateFilterParams {
  /// IMU rate the per-sample noise figures refer to [Hz]; converts them to noise densities so a
  /// step of any length gets the right process noise.
  /// Defaults: matchImuNoise(ImuParams()) (estimator_config.h), the BMI088 at 500 Hz.
  double imu_rate_hz = 500.0;
  double accel_noise_stddev_mps2 = 0.038371;   ///< white noise per IMU sample
  double gyro_noise_stddev_radps = 0.0054627;  ///< white noise per IMU sample
  double accel_bias_random_walk_mps2_sqrts = 1.0e-4;     ///< bias diffusion [m/s^2/sqrt(s)]
  double gyro_bias_random_walk_radps_sqrts = 1.00937e-5; ///< bias diffusion [rad/s/sqrt(s)]

  /// "" if usable, else the reason.
  std::string validate() const;
};

/// Innovation statistics of one measurement (before it is applied).
struct InnovationCheck {
  Eigen::Vector3d innovation = Eigen::Vector3d::Zero();  ///< measured - predicted [m or m/s]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< S = H P H^T + R
  double nis = 0.0;  ///< normalised innovation squared y^T S^-1 y (chi-square, 3 dof, if consistent)
  bool finite = false;  ///< false when the innovation or S is unusable (NaN, not positive definite)
};

class ErrorStateFilter {
 public:
  explicit ErrorStateFilter(const ErrorStateFilterParams& params = ErrorStateFilterParams());

  /// Sets the nominal state and its error covariance (15x15, order dp dv dtheta dba dbg).
  void reset(const NavState& state, const ErrorStateCovariance& covariance);

  /// Propagates by dt_s [s] with the mean of two consecutive raw IMU samples (body frame,
  /// specific force [m/s^2] and angular velocity [rad/s]); midpoint integration keeps the
  /// discretisation error well below the sensor noise at 500 Hz. dt_s must be > 0.
  void predict(const Eigen::Vector3d& specific_force_prev_mps2, const Eigen::Vector3d& angular_velocity_prev_radps,
               const Eigen::Vector3d& specific_force_mps2, const Eigen::Vector3d& angular_velocity_radps, double dt_s);

  /// Innovation of a world-frame position measurement [m] with covariance [m^2] (not applied).
  InnovationCheck checkPosition(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& covariance_m2) const;
  /// Innovation of a world-frame velocity measurement [m/s] with covariance [m^2/s^2] (not applied).
  InnovationCheck checkVelocity(const Eigen::Vector3d& velocity_mps, const Eigen::Matrix3d& covariance_m2ps2) const;

  /// Applies a position / velocity measurement (Joseph-form update, then error injection).
  void updatePosition(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& covariance_m2);
  void updateVelocity(const Eigen::Vector3d& velocity_mps, const Eigen::Matrix3d& covariance_m2ps2);

  /// Generic update with a 3-row measurement z = h(x) + v: `residual` = z - h(x_nominal),
  /// `jacobian` = dh/d(error state). Used for alignment pseudo-measurements as well.
  void update(const Eigen::Vector3d& residual, const Eigen::Matrix<double, 3, kErrorStateDim>& jacobian,
              const Eigen::Matrix3d& noise_covariance);

  /// Moves the state to a trusted position [m] and replaces the position block of the covariance
  /// with `covariance_m2`, dropping its correlations: the recovery after repeated gate rejections.
  void resetPosition(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& covariance_m2);
  /// Replaces the velocity block of the covariance with stddev_mps^2 I (dropping its
  /// correlations): after a position reset the old velocity confidence is no longer earned.
  void resetVelocityCovariance(double stddev_mps);

  const NavState& state() const { return state_; }
  const ErrorStateCovariance& covariance() const { return covariance_; }
  const ErrorStateFilterParams& params() const { return params_; }
  /// True when every state and covariance entry is finite.
  bool finite() const;

 private:
  InnovationCheck check(const Eigen::Vector3d& residual, const Eigen::Matrix3d& predicted_covariance,
                        const Eigen::Matrix3d& noise) const;
  void inject(const ErrorStateVector& correction);

  ErrorStateFilterParams params_;
  NavState state_;
  ErrorStateCovariance covariance_ = ErrorStateCovariance::Identity();
};

/// Local attitude error dtheta [rad] such that truth = estimate * Exp(dtheta) (body frame).
Eigen::Vector3d attitudeError(const Eigen::Quaterniond& estimate, const Eigen::Quaterniond& truth);
/// Exp map of a rotation vector [rad] to a unit quaternion.
Eigen::Quaterniond quaternionExp(const Eigen::Vector3d& rotation_vector_rad);

}  // namespace agri_fly
