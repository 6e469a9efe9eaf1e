#include "agri_fly/sensors/gps_model.h"

#include <cmath>

namespace agri_fly {

std::string GpsParams::validate() const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return "rate_hz must be positive";
  if (!(horizontal_noise_stddev_m >= 0.0) || !(vertical_noise_stddev_m >= 0.0) || !(velocity_noise_stddev_mps >= 0.0))
    return "noise standard deviations must be >= 0";
  if (!(dropout_probability_per_s >= 0.0)) return "dropout_probability_per_s must be >= 0";
  if (!(dropout_mean_duration_s > 0.0)) return "dropout_mean_duration_s must be positive";
  if (std::abs(origin.latitude_deg) > 89.0) return "origin latitude must be within +-89 deg";
  if (std::abs(origin.longitude_deg) > 180.0) return "origin longitude must be within +-180 deg";
  for (const auto& d : dropouts)
    if (!(d.end_s > d.start_s)) return "every dropout window needs end_s > start_s";
  for (const auto& j : jumps)
    if (!(j.end_s > j.start_s) || !j.offset_m.allFinite()) return "every jump needs end_s > start_s and a finite offset";
  return "";
}

GpsModel::GpsModel(const GpsParams& params, std::uint64_t seed)
    : params_(params), plane_(params.origin), rng_(seed) {}

std::optional<GpsFix> GpsModel::measure(double stamp_s, const Eigen::Vector3d& position_enu_m,
                                        const Eigen::Vector3d& velocity_enu_mps) {
  // Draw every random number on every call, outage or not, so an outage does not shift the noise
  // sequence of the fixes after it.
  const Eigen::Vector3d noise(rng_.gaussian(params_.horizontal_noise_stddev_m),
                              rng_.gaussian(params_.horizontal_noise_stddev_m),
                              rng_.gaussian(params_.vertical_noise_stddev_m));
  const Eigen::Vector3d velocity_noise = rng_.gaussian3(params_.velocity_noise_stddev_mps);
  const double outage_draw = rng_.uniform();
  const double outage_length_draw = rng_.uniform();

  const double dt = last_stamp_s_ < 0.0 ? 1.0 / params_.rate_hz : stamp_s - last_stamp_s_;
  last_stamp_s_ = stamp_s;
  if (stamp_s >= random_outage_end_s_ && params_.dropout_probability_per_s > 0.0 &&
      outage_draw < 1.0 - std::exp(-params_.dropout_probability_per_s * dt)) {
    // Exponentially distributed outage length with the configured mean.
    random_outage_end_s_ = stamp_s - params_.dropout_mean_duration_s * std::log(1.0 - outage_length_draw);
  }
  if (stamp_s < random_outage_end_s_) return std::nullopt;
  for (const auto& window : params_.dropouts)
    if (stamp_s >= window.start_s && stamp_s < window.end_s) return std::nullopt;

  Eigen::Vector3d reported = position_enu_m + noise;
  for (const auto& jump : params_.jumps)
    if (stamp_s >= jump.start_s && stamp_s < jump.end_s) reported += jump.offset_m;

  GpsFix fix;
  fix.stamp_s = stamp_s;
  fix.position = plane_.toGeodetic(reported);
  fix.velocity_enu_mps = velocity_enu_mps + velocity_noise;
  fix.horizontal_stddev_m = params_.horizontal_noise_stddev_m;
  fix.vertical_stddev_m = params_.vertical_noise_stddev_m;
  return fix;
}

}  // namespace agri_fly
