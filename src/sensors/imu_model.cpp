#include "agri_fly/sensors/imu_model.h"

#include <cmath>

namespace agri_fly {

std::string ImuParams::validate() const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return "rate_hz must be positive";
  const double values[] = {accel_noise_stddev_mps2,        gyro_noise_stddev_radps,
                           accel_bias_initial_stddev_mps2, gyro_bias_initial_stddev_radps,
                           accel_bias_random_walk_mps2_sqrts, gyro_bias_random_walk_radps_sqrts};
  for (double v : values)
    if (!(v >= 0.0) || !std::isfinite(v)) return "noise and bias parameters must be finite and >= 0";
  return "";
}

Eigen::Vector3d specificForce(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& acceleration_mps2) {
  return attitude.conjugate() * (acceleration_mps2 + Eigen::Vector3d(0.0, 0.0, kGravity));
}

ImuModel::ImuModel(const ImuParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  accel_bias_mps2_ = rng_.gaussian3(params_.accel_bias_initial_stddev_mps2);
  gyro_bias_radps_ = rng_.gaussian3(params_.gyro_bias_initial_stddev_radps);
}

ImuSample ImuModel::measure(double stamp_s, const RigidBodyState& truth, const Eigen::Vector3d& acceleration_mps2,
                            double dt_s) {
  const double sqrt_dt = std::sqrt(std::max(dt_s, 0.0));
  accel_bias_mps2_ += rng_.gaussian3(params_.accel_bias_random_walk_mps2_sqrts * sqrt_dt);
  gyro_bias_radps_ += rng_.gaussian3(params_.gyro_bias_random_walk_radps_sqrts * sqrt_dt);
  ImuSample sample;
  sample.stamp_s = stamp_s;
  sample.specific_force_mps2 = specificForce(truth.attitude, acceleration_mps2) + accel_bias_mps2_ +
                               rng_.gaussian3(params_.accel_noise_stddev_mps2);
  sample.angular_velocity_radps =
      truth.angular_velocity_radps + gyro_bias_radps_ + rng_.gaussian3(params_.gyro_noise_stddev_radps);
  return sample;
}

}  // namespace agri_fly
