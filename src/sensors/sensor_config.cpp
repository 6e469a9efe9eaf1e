#include "agri_fly/sensors/sensor_config.h"

#include "agri_fly/common/config_schema.h"

namespace agri_fly {

namespace {
ConfigSchema imuSchema() {
  ConfigSchema s;
  s.number("rate_hz", ConfigRange::positive()).number("accel_noise_stddev_mps2", ConfigRange::nonNegative())
      .number("gyro_noise_stddev_radps", ConfigRange::nonNegative())
      .number("accel_bias_initial_stddev_mps2", ConfigRange::nonNegative())
      .number("gyro_bias_initial_stddev_radps", ConfigRange::nonNegative())
      .number("accel_bias_random_walk_mps2_sqrts", ConfigRange::nonNegative())
      .number("gyro_bias_random_walk_radps_sqrts", ConfigRange::nonNegative());
  return s;
}

ConfigSchema gpsSchema() {
  ConfigSchema origin, dropout, jump, s;
  origin.number("latitude_deg", ConfigRange::closed(-89, 89)).required()
      .number("longitude_deg", ConfigRange::closed(-180, 180)).required().number("altitude_m").required();
  dropout.number("start_s").required().number("end_s").required();
  jump.number("start_s").required().number("end_s").required().numbers("offset_m", 3).required();
  s.number("rate_hz", ConfigRange::positive()).map("origin", origin)
      .number("horizontal_noise_stddev_m", ConfigRange::nonNegative())
      .number("vertical_noise_stddev_m", ConfigRange::nonNegative())
      .number("velocity_noise_stddev_mps", ConfigRange::nonNegative())
      .number("dropout_probability_per_s", ConfigRange::nonNegative())
      .number("dropout_mean_duration_s", ConfigRange::positive()).mapList("dropouts", dropout).mapList("jumps", jump);
  return s;
}
}  // namespace

SensorConfig loadSensorConfig(const YamlReader& r) {
  ConfigSchema s;
  s.map("imu", imuSchema()).required().map("gps", gpsSchema()).required();
  s.check(r);
  return SensorConfig{loadImuParams(r.child("imu")), loadGpsParams(r.child("gps"))};
}

ImuParams loadImuParams(const YamlReader& r) {
  imuSchema().check(r);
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
  gpsSchema().check(r);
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
