#include "agri_fly/estimation/estimator_config.h"

#include "agri_fly/common/config_schema.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iterator>

namespace agri_fly {

namespace {
constexpr double kDegToRad = M_PI / 180.0;

// Names and types; the ranges are checked where the values are read and in validate().
ConfigSchema estimatorSchema() {
  ConfigSchema origin, imu, init, gps, health, node;
  origin.number("latitude_deg").required().number("longitude_deg").required().number("altitude_m").required();
  imu.boolean("match_sensors").number("rate_hz").number("accel_noise_stddev_mps2").number("gyro_noise_stddev_radps")
      .number("accel_bias_random_walk_mps2_sqrts").number("gyro_bias_random_walk_radps_sqrts")
      .number("accel_bias_initial_stddev_mps2").number("gyro_bias_initial_stddev_radps");
  init.number("static_duration_s").integer("fix_count").number("static_accel_rms_mps2").number("static_gyro_rms_radps")
      .number("static_speed_mps").number("static_timeout_s").numbers("initial_position_m", 3).number("initial_yaw_deg")
      .number("initial_yaw_stddev_deg").number("initial_position_stddev_m").number("initial_velocity_stddev_mps")
      .number("initial_attitude_stddev_deg").number("static_velocity_stddev_mps");
  gps.number("horizontal_stddev_m").number("vertical_stddev_m").boolean("use_fix_stddev").boolean("use_velocity")
      .number("velocity_stddev_mps").number("gate_sigma").integer("max_consecutive_rejections").number("timeout_s")
      .number("late_tolerance_s").number("excess_correlation_time_s", ConfigRange::atLeast(0.0));
  health.number("diverged_position_stddev_m").integer("recovery_fix_count").number("nan_degraded_s");
  // Read by the state_estimator node (EstimatorNodeConfig); named here so the file is checked once.
  node.string("world_frame").string("body_frame").boolean("publish_tf")
      .number("status_rate_hz", ConfigRange::positive()).boolean("gps_every_tick")
      .number("gps_rate_hz", ConfigRange::positive()).number("hold_timeout_wall_s", ConfigRange::positive());
  ConfigSchema s;
  s.map("origin", origin).map("imu", imu).map("initialisation", init).map("gps", gps)
      .map("health", health).map("node", node);
  return s;
}

const char* const kImuFigureKeys[] = {"rate_hz",
                                     "accel_noise_stddev_mps2",
                                     "gyro_noise_stddev_radps",
                                     "accel_bias_random_walk_mps2_sqrts",
                                     "gyro_bias_random_walk_radps_sqrts",
                                     "accel_bias_initial_stddev_mps2",
                                     "gyro_bias_initial_stddev_radps"};

/// An optional number that must be > 0 (or >= 0 when zero_ok).
double positive(const YamlReader& r, const std::string& key, double fallback, bool zero_ok = false) {
  const double v = r.getDouble(key, fallback);
  if (zero_ok ? !(v >= 0.0) : !(v > 0.0)) r.fail(key, zero_ok ? "must be >= 0" : "must be > 0");
  return v;
}
int atLeast(const YamlReader& r, const std::string& key, int fallback, int minimum) {
  const int v = r.getInt(key, fallback);
  if (v < minimum) r.fail(key, "must be >= " + std::to_string(minimum));
  return v;
}
}  // namespace

ImuGpsEstimatorParams loadEstimatorParams(const YamlReader& r) {
  ImuGpsEstimatorParams p;
  estimatorSchema().check(r);

  p.origin.latitude_deg = r.getDouble("origin.latitude_deg");
  p.origin.longitude_deg = r.getDouble("origin.longitude_deg");
  p.origin.altitude_m = r.getDouble("origin.altitude_m");
  if (std::abs(p.origin.latitude_deg) > 89.0) r.fail("origin.latitude_deg", "must be within +-89 deg");
  if (std::abs(p.origin.longitude_deg) > 180.0) r.fail("origin.longitude_deg", "must be within +-180 deg");

  if (matchesSensors(r))
    for (const char* key : kImuFigureKeys)
      if (r.has(std::string("imu.") + key))
        r.fail(std::string("imu.") + key,
               "given while imu.match_sensors is true (the figures then come from the sensors file); "
               "remove it or set match_sensors: false");
  auto& f = p.filter;
  f.imu_rate_hz = positive(r, "imu.rate_hz", f.imu_rate_hz);
  f.accel_noise_stddev_mps2 = positive(r, "imu.accel_noise_stddev_mps2", f.accel_noise_stddev_mps2, true);
  f.gyro_noise_stddev_radps = positive(r, "imu.gyro_noise_stddev_radps", f.gyro_noise_stddev_radps, true);
  f.accel_bias_random_walk_mps2_sqrts =
      positive(r, "imu.accel_bias_random_walk_mps2_sqrts", f.accel_bias_random_walk_mps2_sqrts, true);
  f.gyro_bias_random_walk_radps_sqrts =
      positive(r, "imu.gyro_bias_random_walk_radps_sqrts", f.gyro_bias_random_walk_radps_sqrts, true);
  p.accel_bias_initial_stddev_mps2 = positive(r, "imu.accel_bias_initial_stddev_mps2", p.accel_bias_initial_stddev_mps2);
  p.gyro_bias_initial_stddev_radps = positive(r, "imu.gyro_bias_initial_stddev_radps", p.gyro_bias_initial_stddev_radps);

  p.static_duration_s = positive(r, "initialisation.static_duration_s", p.static_duration_s);
  p.init_fix_count = atLeast(r, "initialisation.fix_count", p.init_fix_count, 1);
  p.static_accel_rms_mps2 = positive(r, "initialisation.static_accel_rms_mps2", p.static_accel_rms_mps2);
  p.static_gyro_rms_radps = positive(r, "initialisation.static_gyro_rms_radps", p.static_gyro_rms_radps);
  p.static_speed_mps = positive(r, "initialisation.static_speed_mps", p.static_speed_mps);
  p.static_timeout_s = positive(r, "initialisation.static_timeout_s", p.static_timeout_s);
  if (p.static_timeout_s < p.static_duration_s)
    r.fail("initialisation.static_timeout_s", "must be >= initialisation.static_duration_s");
  p.initial_position_m = r.getVector3("initialisation.initial_position_m", p.initial_position_m);
  p.initial_yaw_rad = r.getDouble("initialisation.initial_yaw_deg", p.initial_yaw_rad / kDegToRad) * kDegToRad;
  p.initial_yaw_stddev_rad =
      positive(r, "initialisation.initial_yaw_stddev_deg", p.initial_yaw_stddev_rad / kDegToRad) * kDegToRad;
  p.initial_position_stddev_m = positive(r, "initialisation.initial_position_stddev_m", p.initial_position_stddev_m);
  p.initial_velocity_stddev_mps =
      positive(r, "initialisation.initial_velocity_stddev_mps", p.initial_velocity_stddev_mps);
  p.initial_attitude_stddev_rad =
      positive(r, "initialisation.initial_attitude_stddev_deg", p.initial_attitude_stddev_rad / kDegToRad) * kDegToRad;
  p.static_velocity_stddev_mps = positive(r, "initialisation.static_velocity_stddev_mps", p.static_velocity_stddev_mps);

  p.gps_horizontal_stddev_m = positive(r, "gps.horizontal_stddev_m", p.gps_horizontal_stddev_m);
  p.gps_vertical_stddev_m = positive(r, "gps.vertical_stddev_m", p.gps_vertical_stddev_m);
  p.use_fix_stddev = r.getBool("gps.use_fix_stddev", p.use_fix_stddev);
  p.gps_excess_correlation_time_s =
      positive(r, "gps.excess_correlation_time_s", p.gps_excess_correlation_time_s, true);
  p.use_gps_velocity = r.getBool("gps.use_velocity", p.use_gps_velocity);
  p.gps_velocity_stddev_mps = positive(r, "gps.velocity_stddev_mps", p.gps_velocity_stddev_mps);
  p.gate_sigma = positive(r, "gps.gate_sigma", p.gate_sigma);
  p.max_consecutive_rejections = atLeast(r, "gps.max_consecutive_rejections", p.max_consecutive_rejections, 1);
  p.gps_timeout_s = positive(r, "gps.timeout_s", p.gps_timeout_s);
  p.late_measurement_tolerance_s = positive(r, "gps.late_tolerance_s", p.late_measurement_tolerance_s, true);

  p.diverged_position_stddev_m = positive(r, "health.diverged_position_stddev_m", p.diverged_position_stddev_m);
  p.recovery_fix_count = atLeast(r, "health.recovery_fix_count", p.recovery_fix_count, 0);
  p.nan_degraded_s = positive(r, "health.nan_degraded_s", p.nan_degraded_s, true);

  throwIfInvalid(p.validate(), r.file(), r.prefix());
  return p;
}

bool matchesSensors(const YamlReader& root) { return root.getBool("imu.match_sensors", false); }

void matchImuNoise(const ImuParams& imu, ImuGpsEstimatorParams& p) {
  auto& f = p.filter;
  f.imu_rate_hz = imu.rate_hz;
  f.accel_noise_stddev_mps2 = imu.accelNoiseStddevPerSample();
  f.gyro_noise_stddev_radps = imu.gyroNoiseStddevPerSample();
  const double tau = imu.bias_instability_time_s;
  f.accel_bias_random_walk_mps2_sqrts = std::sqrt(std::pow(imu.accel_bias_random_walk_mps2_sqrts, 2) +
                                                  2.0 * std::pow(imu.accel_bias_instability_mps2, 2) / tau);
  f.gyro_bias_random_walk_radps_sqrts = std::sqrt(std::pow(imu.gyro_bias_random_walk_radps_sqrts, 2) +
                                                  2.0 * std::pow(imu.gyro_bias_instability_radps, 2) / tau);
  p.accel_bias_initial_stddev_mps2 =
      std::hypot(imu.accel_bias_initial_stddev_mps2, imu.accel_bias_instability_mps2);
  p.gyro_bias_initial_stddev_radps = std::hypot(imu.gyro_bias_initial_stddev_radps, imu.gyro_bias_instability_radps);
}

ImuGpsEstimatorParams loadEstimatorParamsFile(const std::string& path) {
  return loadEstimatorParams(YamlReader::fromFile(path));
}

}  // namespace agri_fly
