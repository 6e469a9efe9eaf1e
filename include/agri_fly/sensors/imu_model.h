#pragma once
// A MEMS IMU from its datasheet figures: white noise of a given density, a turn-on bias, a bias
// random walk and a bias instability (first-order Gauss-Markov), on accelerometer and gyro, seeded.
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "agri_fly/common/random.h"
#include "agri_fly/common/rigid_body_state.h"

namespace agri_fly {

/// Continuous-time noise figures (the units a datasheet or an Allan plot gives) and the output rate.
/// Defaults: the Bosch BMI088 preset of config/sensors.yaml (docs/vehicle.md has the sources).
struct ImuParams {
  double rate_hz = 500.0;  ///< output data rate; one sample every 1 / rate_hz
  double accel_noise_density_mps2_sqrthz = 1.716e-3;  ///< white noise N [m/s^2/sqrt(Hz)] (175 ug/sqrt(Hz))
  double gyro_noise_density_radps_sqrthz = 2.443e-4;  ///< white noise N [rad/s/sqrt(Hz)] (0.014 deg/s/sqrt(Hz))
  double accel_bias_initial_stddev_mps2 = 0.05;      ///< turn-on bias, drawn once (after level calibration)
  double gyro_bias_initial_stddev_radps = 0.01745;   ///< turn-on bias (1 deg/s zero-rate offset)
  double accel_bias_random_walk_mps2_sqrts = 1.0e-4;   ///< bias diffusion K [m/s^2 / sqrt(s)]
  double gyro_bias_random_walk_radps_sqrts = 1.0e-5;   ///< bias diffusion K [rad/s / sqrt(s)]
  double accel_bias_instability_mps2 = 0.0;          ///< Gauss-Markov bias, steady-state std B [m/s^2]
  double gyro_bias_instability_radps = 9.70e-6;      ///< Gauss-Markov bias, steady-state std B [rad/s] (2 deg/h)
  double bias_instability_time_s = 100.0;            ///< its correlation time tau [s]

  /// White noise standard deviation of one sample: N / sqrt(dt) with dt = 1 / rate_hz.
  double accelNoiseStddevPerSample() const;
  double gyroNoiseStddevPerSample() const;
  /// "" if usable, else the reason.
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
  /// Advances the bias processes by dt_s (the time since the previous sample); the white noise
  /// has the per-sample deviation of the configured rate.
  ImuSample measure(double stamp_s, const RigidBodyState& truth, const Eigen::Vector3d& acceleration_mps2,
                    double dt_s);

  /// The total bias in the last sample: turn-on + random walk + Gauss-Markov.
  Eigen::Vector3d accelBias() const { return accel_bias_mps2_ + accel_gm_mps2_; }
  Eigen::Vector3d gyroBias() const { return gyro_bias_radps_ + gyro_gm_radps_; }
  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
  Random rng_;
  Eigen::Vector3d accel_bias_mps2_, gyro_bias_radps_;  ///< turn-on plus random walk
  Eigen::Vector3d accel_gm_mps2_, gyro_gm_radps_;      ///< bias instability
};

/// The noiseless specific force of a body with world acceleration a and attitude q: R^T (a - g).
Eigen::Vector3d specificForce(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& acceleration_mps2);

}  // namespace agri_fly
