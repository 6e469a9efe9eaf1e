#include "agri_fly/sensors/imu_model.h"

#include <cmath>

namespace agri_fly {

double ImuParams::accelNoiseStddevPerSample() const { return accel_noise_density_mps2_sqrthz * std::sqrt(rate_hz); }
double ImuParams::gyroNoiseStddevPerSample() const { return gyro_noise_density_radps_sqrthz * std::sqrt(rate_hz); }

std::string ImuParams::validate() const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return "rate_hz must be positive";
  const double values[] = {accel_noise_density_mps2_sqrthz,   gyro_noise_density_radps_sqrthz,
                           accel_bias_initial_stddev_mps2,    gyro_bias_initial_stddev_radps,
                           accel_bias_random_walk_mps2_sqrts, gyro_bias_random_walk_radps_sqrts,
                           accel_bias_instability_mps2,       gyro_bias_instability_radps};
  for (double v : values)
    if (!(v >= 0.0) || !std::isfinite(v)) return "noise and bias parameters must be finite and >= 0";
  if (!(bias_instability_time_s > 0.0) || !std::isfinite(bias_instability_time_s))
    return "bias_instability_time_s must be positive";
  return "";
}

Eigen::Vector3d specificForce(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& acceleration_mps2) {
  return attitude.conjugate() * (acceleration_mps2 + Eigen::Vector3d(0.0, 0.0, kGravity));
}

ImuModel::ImuModel(const ImuParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  accel_bias_mps2_ = rng_.gaussian3(params_.accel_bias_initial_stddev_mps2);
  gyro_bias_radps_ = rng_.gaussian3(params_.gyro_bias_initial_stddev_radps);
  // The Gauss-Markov part starts in its stationary distribution, so its statistics do not depend
  // on how long the vehicle has been powered.
  accel_gm_mps2_ = rng_.gaussian3(params_.accel_bias_instability_mps2);
  gyro_gm_radps_ = rng_.gaussian3(params_.gyro_bias_instability_radps);
}

ImuSample ImuModel::measure(double stamp_s, const RigidBodyState& truth, const Eigen::Vector3d& acceleration_mps2,
                            double dt_s) {
  const double dt = std::max(dt_s, 0.0);
  const double sqrt_dt = std::sqrt(dt);
  accel_bias_mps2_ += rng_.gaussian3(params_.accel_bias_random_walk_mps2_sqrts * sqrt_dt);
  gyro_bias_radps_ += rng_.gaussian3(params_.gyro_bias_random_walk_radps_sqrts * sqrt_dt);
  // Exact discretisation of db/dt = -b/tau + w: b' = phi b + sqrt(1 - phi^2) B n, any step length.
  const double phi = std::exp(-dt / params_.bias_instability_time_s);
  const double drive = std::sqrt(std::max(0.0, 1.0 - phi * phi));
  accel_gm_mps2_ = phi * accel_gm_mps2_ + rng_.gaussian3(params_.accel_bias_instability_mps2 * drive);
  gyro_gm_radps_ = phi * gyro_gm_radps_ + rng_.gaussian3(params_.gyro_bias_instability_radps * drive);
  ImuSample sample;
  sample.stamp_s = stamp_s;
  sample.specific_force_mps2 = specificForce(truth.attitude, acceleration_mps2) + accelBias() +
                               rng_.gaussian3(params_.accelNoiseStddevPerSample());
  sample.angular_velocity_radps =
      truth.angular_velocity_radps + gyroBias() + rng_.gaussian3(params_.gyroNoiseStddevPerSample());
  return sample;
}

}  // namespace agri_fly
