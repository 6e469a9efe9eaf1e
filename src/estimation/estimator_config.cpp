#include "agri_fly/estimation/estimator_config.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iterator>

namespace agri_fly {

namespace {
constexpr double kDegToRad = M_PI / 180.0;

void rejectUnknownKeys(const YamlReader& r, const std::string& section, std::initializer_list<const char*> known) {
  if (!r.has(section)) return;
  for (const auto& key : r.keys(section)) {
    const bool ok = std::any_of(known.begin(), known.end(), [&](const char* k) { return key == k; });
    if (!ok) r.fail(section + "." + key, "unknown key");
  }
}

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
  for (const auto& key : r.keys()) {
    const char* sections[] = {"origin", "imu", "initialisation", "gps", "health", "node"};
    if (std::none_of(std::begin(sections), std::end(sections), [&](const char* k) { return key == k; }))
      r.fail(key, "unknown key (expected origin, imu, initialisation, gps, health or node)");
  }
  rejectUnknownKeys(r, "origin", {"latitude_deg", "longitude_deg", "altitude_m"});
  rejectUnknownKeys(r, "imu",
                    {"rate_hz", "accel_noise_stddev_mps2", "gyro_noise_stddev_radps",
                     "accel_bias_random_walk_mps2_sqrts", "gyro_bias_random_walk_radps_sqrts",
                     "accel_bias_initial_stddev_mps2", "gyro_bias_initial_stddev_radps"});
  rejectUnknownKeys(r, "initialisation",
                    {"static_duration_s", "fix_count", "static_accel_rms_mps2", "static_gyro_rms_radps",
                     "static_speed_mps", "static_timeout_s", "initial_position_m", "initial_yaw_deg", "initial_yaw_stddev_deg",
                     "initial_position_stddev_m", "initial_velocity_stddev_mps", "initial_attitude_stddev_deg",
                     "static_velocity_stddev_mps"});
  rejectUnknownKeys(r, "gps",
                    {"horizontal_stddev_m", "vertical_stddev_m", "use_fix_stddev", "use_velocity",
                     "velocity_stddev_mps", "gate_sigma", "max_consecutive_rejections", "timeout_s",
                     "late_tolerance_s"});
  rejectUnknownKeys(r, "health", {"diverged_position_stddev_m", "recovery_fix_count", "nan_degraded_s"});

  p.origin.latitude_deg = r.getDouble("origin.latitude_deg");
  p.origin.longitude_deg = r.getDouble("origin.longitude_deg");
  p.origin.altitude_m = r.getDouble("origin.altitude_m");
  if (std::abs(p.origin.latitude_deg) > 89.0) r.fail("origin.latitude_deg", "must be within +-89 deg");
  if (std::abs(p.origin.longitude_deg) > 180.0) r.fail("origin.longitude_deg", "must be within +-180 deg");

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

ImuGpsEstimatorParams loadEstimatorParamsFile(const std::string& path) {
  return loadEstimatorParams(YamlReader::fromFile(path));
}

}  // namespace agri_fly
