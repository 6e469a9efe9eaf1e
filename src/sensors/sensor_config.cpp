#include "agri_fly/sensors/sensor_config.h"

namespace agri_fly {

ImuParams loadImuParams(const YamlReader& r) {
  ImuParams p;
  p.rate_hz = r.getDouble("rate_hz", p.rate_hz);
  p.accel_noise_stddev_mps2 = r.getDouble("accel_noise_stddev_mps2", p.accel_noise_stddev_mps2);
  p.gyro_noise_stddev_radps = r.getDouble("gyro_noise_stddev_radps", p.gyro_noise_stddev_radps);
  p.accel_bias_initial_stddev_mps2 = r.getDouble("accel_bias_initial_stddev_mps2", p.accel_bias_initial_stddev_mps2);
  p.gyro_bias_initial_stddev_radps = r.getDouble("gyro_bias_initial_stddev_radps", p.gyro_bias_initial_stddev_radps);
  p.accel_bias_random_walk_mps2_sqrts =
      r.getDouble("accel_bias_random_walk_mps2_sqrts", p.accel_bias_random_walk_mps2_sqrts);
  p.gyro_bias_random_walk_radps_sqrts =
      r.getDouble("gyro_bias_random_walk_radps_sqrts", p.gyro_bias_random_walk_radps_sqrts);
  throwIfInvalid(p.validate(), r.file(), r.prefix());
  return p;
}

GpsParams loadGpsParams(const YamlReader& r) {
  GpsParams p;
  p.rate_hz = r.getDouble("rate_hz", p.rate_hz);
  if (r.has("origin")) {
    const YamlReader o = r.child("origin");
    p.origin.latitude_deg = o.getDouble("latitude_deg");
    p.origin.longitude_deg = o.getDouble("longitude_deg");
    p.origin.altitude_m = o.getDouble("altitude_m");
  }
  p.horizontal_noise_stddev_m = r.getDouble("horizontal_noise_stddev_m", p.horizontal_noise_stddev_m);
  p.vertical_noise_stddev_m = r.getDouble("vertical_noise_stddev_m", p.vertical_noise_stddev_m);
  p.velocity_noise_stddev_mps = r.getDouble("velocity_noise_stddev_mps", p.velocity_noise_stddev_mps);
  p.dropout_probability_per_s = r.getDouble("dropout_probability_per_s", p.dropout_probability_per_s);
  p.dropout_mean_duration_s = r.getDouble("dropout_mean_duration_s", p.dropout_mean_duration_s);
  if (r.has("dropouts"))
    for (const auto& d : r.sequence("dropouts")) p.dropouts.push_back({d.getDouble("start_s"), d.getDouble("end_s")});
  if (r.has("jumps"))
    for (const auto& j : r.sequence("jumps"))
      p.jumps.push_back({j.getDouble("start_s"), j.getDouble("end_s"), j.getVector3("offset_m")});
  throwIfInvalid(p.validate(), r.file(), r.prefix());
  return p;
}

}  // namespace agri_fly
