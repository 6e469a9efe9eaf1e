#include "agri_fly/sensors/gps_model.h"

#include <algorithm>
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
  const GpsCanopyParams& c = canopy;
  if (!(c.elevation_mask_deg >= 0.0 && c.elevation_mask_deg < 90.0)) return "canopy.elevation_mask_deg: must be in [0, 90)";
  if (c.rings < 1 || c.satellites_per_ring < 1) return "canopy.rings: rings and satellites_per_ring must be >= 1";
  if (c.min_satellites < 1 || c.min_satellites > c.satellites())
    return "canopy.min_satellites: must be in [1, rings * satellites_per_ring]";
  if (!(c.antenna_height_m >= 0.0) || !(c.max_ray_m > 0.0) || !(c.multipath_stddev_m >= 0.0) ||
      !(c.multipath_time_s > 0.0))
    return "canopy: needs antenna_height_m >= 0, max_ray_m > 0, multipath_stddev_m >= 0, multipath_time_s > 0";
  return "";
}

Eigen::Vector3d GpsCanopyParams::direction(int i) const {
  constexpr double kDegToRad = M_PI / 180.0;
  const int ring = i / satellites_per_ring, k = i % satellites_per_ring;
  const double elevation = (elevation_mask_deg + (90.0 - elevation_mask_deg) * (ring + 0.5) / rings) * kDegToRad;
  const double azimuth = 2.0 * M_PI * (k + 0.5 * (ring % 2)) / satellites_per_ring;  // from north, clockwise
  return Eigen::Vector3d(std::cos(elevation) * std::sin(azimuth), std::cos(elevation) * std::cos(azimuth),
                         std::sin(elevation));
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
  const Eigen::Vector3d multipath_draw = rng_.gaussian3(1.0);

  const bool first = last_stamp_s_ < 0.0;
  const double dt = first ? 1.0 / params_.rate_hz : stamp_s - last_stamp_s_;
  last_stamp_s_ = stamp_s;
  // Multipath: a unit-variance first-order Gauss-Markov vector (exact for any step), started in
  // its stationary distribution and scaled below by how much of the sky is hidden.
  const GpsCanopyParams& canopy = params_.canopy;
  const double phi = first ? 0.0 : std::exp(-std::max(dt, 0.0) / canopy.multipath_time_s);
  multipath_unit_ = phi * multipath_unit_ + std::sqrt(1.0 - phi * phi) * multipath_draw;
  double dop = 1.0, multipath_m = 0.0;
  satellites_visible_ = 0;
  occluded_fraction_ = 0.0;
  if (canopy.enabled) {
    const Eigen::Vector3d antenna = position_enu_m + Eigen::Vector3d(0.0, 0.0, canopy.antenna_height_m);
    const int total = canopy.satellites();
    for (int i = 0; i < total; ++i) satellites_visible_ += !(sky_ && sky_(antenna, canopy.direction(i)));
    occluded_fraction_ = 1.0 - static_cast<double>(satellites_visible_) / total;
    // The position error of a least-squares fix scales like 1 / sqrt(satellites) for a well-spread
    // geometry: a DOP-like growth relative to the open sky.
    dop = satellites_visible_ > 0 ? std::sqrt(static_cast<double>(total) / satellites_visible_) : 0.0;
    multipath_m = canopy.multipath_stddev_m * occluded_fraction_;
  }
  if (stamp_s >= random_outage_end_s_ && params_.dropout_probability_per_s > 0.0 &&
      outage_draw < 1.0 - std::exp(-params_.dropout_probability_per_s * dt)) {
    // Exponentially distributed outage length with the configured mean.
    random_outage_end_s_ = stamp_s - params_.dropout_mean_duration_s * std::log(1.0 - outage_length_draw);
  }
  if (stamp_s < random_outage_end_s_) return std::nullopt;
  if (canopy.enabled && satellites_visible_ < canopy.min_satellites) return std::nullopt;
  for (const auto& window : params_.dropouts)
    if (stamp_s >= window.start_s && stamp_s < window.end_s) return std::nullopt;

  Eigen::Vector3d reported = position_enu_m + dop * noise + multipath_m * multipath_unit_;
  for (const auto& jump : params_.jumps)
    if (stamp_s >= jump.start_s && stamp_s < jump.end_s) reported += jump.offset_m;

  GpsFix fix;
  fix.stamp_s = stamp_s;
  fix.position = plane_.toGeodetic(reported);
  fix.velocity_enu_mps = velocity_enu_mps + velocity_noise;
  // The receiver's honest accuracy: its noise and the multipath it cannot remove.
  fix.horizontal_stddev_m = std::hypot(dop * params_.horizontal_noise_stddev_m, multipath_m);
  fix.vertical_stddev_m = std::hypot(dop * params_.vertical_noise_stddev_m, multipath_m);
  fix.satellites_visible = satellites_visible_;
  return fix;
}

}  // namespace agri_fly
