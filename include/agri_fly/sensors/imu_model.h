#pragma once
// A MEMS IMU: white noise plus random-walk bias on accelerometer and gyro, seeded.
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "agri_fly/common/random.h"
#include "agri_fly/common/rigid_body_state.h"

namespace agri_fly {

struct ImuParams {
  double rate_hz = 500.0;
  double accel_noise_stddev_mps2 = 0.2;         ///< white noise per sample (Agri-fly: 0.2)
  double gyro_noise_stddev_radps = 0.1;         ///< white noise per sample (Agri-fly: 0.1)
  double accel_bias_initial_stddev_mps2 = 0.05; ///< bias drawn once at start
  double gyro_bias_initial_stddev_radps = 0.005;
  double accel_bias_random_walk_mps2_sqrts = 0.002;   ///< bias diffusion [m/s^2 / sqrt(s)]
  double gyro_bias_random_walk_radps_sqrts = 0.0002;  ///< [rad/s / sqrt(s)]

  std::string validate() const;
};

struct ImuSample {
  double stamp_s = 0.0;
  Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();  ///< body (FLU) frame; +g up at rest
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  ///< body frame
};

class ImuModel {
 public:
  ImuModel(const ImuParams& params, std::uint64_t seed);

  /// A measurement of the true state. `acceleration_mps2` is the true world acceleration.
  /// Advances the bias random walk by dt_s (the time since the previous sample).
  ImuSample measure(double stamp_s, const RigidBodyState& truth, const Eigen::Vector3d& acceleration_mps2,
                    double dt_s);

  const Eigen::Vector3d& accelBias() const { return accel_bias_mps2_; }
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_radps_; }
  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
  Random rng_;
  Eigen::Vector3d accel_bias_mps2_;
  Eigen::Vector3d gyro_bias_radps_;
};

/// The noiseless specific force of a body with world acceleration a and attitude q: R^T (a - g).
Eigen::Vector3d specificForce(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& acceleration_mps2);

}  // namespace agri_fly
