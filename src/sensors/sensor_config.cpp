#include "agri_fly/sensors/sensor_config.h"

#include "agri_fly/common/config_schema.h"

#include <algorithm>
#include <string>
#include <vector>

namespace agri_fly {

namespace {
// The figures of one IMU (a preset, or the overrides in `imu`).
ConfigSchema imuSchema(bool with_preset) {
  ConfigSchema s;
  s.number("rate_hz", ConfigRange::positive())
      .number("accel_noise_density_mps2_sqrthz", ConfigRange::nonNegative())
      .number("gyro_noise_density_radps_sqrthz", ConfigRange::nonNegative())
      .number("accel_bias_initial_stddev_mps2", ConfigRange::nonNegative())
      .number("gyro_bias_initial_stddev_radps", ConfigRange::nonNegative())
      .number("accel_bias_random_walk_mps2_sqrts", ConfigRange::nonNegative())
      .number("gyro_bias_random_walk_radps_sqrts", ConfigRange::nonNegative())
      .number("accel_bias_instability_mps2", ConfigRange::nonNegative())
      .number("gyro_bias_instability_radps", ConfigRange::nonNegative())
      .number("bias_instability_time_s", ConfigRange::positive());
  if (with_preset) s.string("preset");
  return s;
}

ConfigSchema gpsSchema() {
  ConfigSchema origin, dropout, jump, canopy, s;
  canopy.boolean("enabled").number("elevation_mask_deg", ConfigRange::halfOpen(0, 90))
      .integer("rings", ConfigRange::atLeast(1)).integer("satellites_per_ring", ConfigRange::atLeast(1))
      .integer("min_satellites", ConfigRange::atLeast(1)).number("antenna_height_m", ConfigRange::nonNegative())
      .number("max_ray_m", ConfigRange::positive()).number("multipath_stddev_m", ConfigRange::nonNegative())
      .number("multipath_time_s", ConfigRange::positive());
  origin.number("latitude_deg", ConfigRange::closed(-89, 89)).required()
      .number("longitude_deg", ConfigRange::closed(-180, 180)).required().number("altitude_m").required();
  dropout.number("start_s").required().number("end_s").required();
  jump.number("start_s").required().number("end_s").required().numbers("offset_m", 3).required();
  s.number("rate_hz", ConfigRange::positive()).map("origin", origin)
      .number("horizontal_noise_stddev_m", ConfigRange::nonNegative())
      .number("vertical_noise_stddev_m", ConfigRange::nonNegative())
      .number("velocity_noise_stddev_mps", ConfigRange::nonNegative())
      .number("dropout_probability_per_s", ConfigRange::nonNegative())
      .number("dropout_mean_duration_s", ConfigRange::positive()).mapList("dropouts", dropout).mapList("jumps", jump).map("canopy", canopy);
  return s;
}
void readImuFigures(const YamlReader& r, ImuParams& p) {
  p.rate_hz = r.getDouble("rate_hz", p.rate_hz);
  p.accel_noise_density_mps2_sqrthz = r.getDouble("accel_noise_density_mps2_sqrthz", p.accel_noise_density_mps2_sqrthz);
  p.gyro_noise_density_radps_sqrthz = r.getDouble("gyro_noise_density_radps_sqrthz", p.gyro_noise_density_radps_sqrthz);
  p.accel_bias_initial_stddev_mps2 = r.getDouble("accel_bias_initial_stddev_mps2", p.accel_bias_initial_stddev_mps2);
  p.gyro_bias_initial_stddev_radps = r.getDouble("gyro_bias_initial_stddev_radps", p.gyro_bias_initial_stddev_radps);
  p.accel_bias_random_walk_mps2_sqrts =
      r.getDouble("accel_bias_random_walk_mps2_sqrts", p.accel_bias_random_walk_mps2_sqrts);
  p.gyro_bias_random_walk_radps_sqrts =
      r.getDouble("gyro_bias_random_walk_radps_sqrts", p.gyro_bias_random_walk_radps_sqrts);
  p.accel_bias_instability_mps2 = r.getDouble("accel_bias_instability_mps2", p.accel_bias_instability_mps2);
  p.gyro_bias_instability_radps = r.getDouble("gyro_bias_instability_radps", p.gyro_bias_instability_radps);
  p.bias_instability_time_s = r.getDouble("bias_instability_time_s", p.bias_instability_time_s);
}
}  // namespace

SensorConfig loadSensorConfig(const YamlReader& r) {
  ConfigSchema s;
  s.map("imu", imuSchema(true)).required().map("gps", gpsSchema()).required().any("imu_presets");
  s.check(r);
  // Every preset is checked, not only the one selected: a typo in another is found now, not when
  // someone switches to it.
  if (r.has("imu_presets"))
    for (const std::string& name : r.keys("imu_presets")) loadImuParams(r.child("imu_presets").child(name));
  return SensorConfig{loadSensorImu(r), loadGpsParams(r.child("gps"))};
}

ImuParams loadSensorImu(const YamlReader& r) {
  const YamlReader imu = r.child("imu");
  imuSchema(true).check(imu);
  ImuParams base;
  if (imu.has("preset")) {
    const std::string name = imu.getString("preset");
    const std::vector<std::string> known = r.has("imu_presets") ? r.keys("imu_presets") : std::vector<std::string>();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      imu.fail("preset", "unknown preset '" + name + "' (imu_presets has: " + (list.empty() ? "none" : list) + ")");
    }
    base = loadImuParams(r.child("imu_presets").child(name));
  }
  ImuParams p = base;
  readImuFigures(imu, p);
  throwIfInvalid(p.validate(), imu.file(), imu.prefix());
  return p;
}

ImuParams loadImuParams(const YamlReader& r, const ImuParams& base) {
  imuSchema(false).check(r);
  ImuParams p = base;
  readImuFigures(r, p);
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
  if (r.has("canopy")) {
    const YamlReader c = r.child("canopy");
    GpsCanopyParams& k = p.canopy;
    k.enabled = c.getBool("enabled", k.enabled);
    k.elevation_mask_deg = c.getDouble("elevation_mask_deg", k.elevation_mask_deg);
    k.rings = c.getInt("rings", k.rings);
    k.satellites_per_ring = c.getInt("satellites_per_ring", k.satellites_per_ring);
    k.min_satellites = c.getInt("min_satellites", k.min_satellites);
    k.antenna_height_m = c.getDouble("antenna_height_m", k.antenna_height_m);
    k.max_ray_m = c.getDouble("max_ray_m", k.max_ray_m);
    k.multipath_stddev_m = c.getDouble("multipath_stddev_m", k.multipath_stddev_m);
    k.multipath_time_s = c.getDouble("multipath_time_s", k.multipath_time_s);
  }
  throwIfInvalid(p.validate(), r.file(), r.prefix());
  return p;
}

}  // namespace agri_fly
