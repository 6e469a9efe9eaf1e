// Loading config/estimator.yaml, and clear errors for bad configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "agri_fly/estimation/estimator_config.h"

namespace agri_fly {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    loadEstimatorParams(YamlReader::fromString(yaml, "est.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kOrigin = "origin: {latitude_deg: 37.7596, longitude_deg: -121.9477, altitude_m: 100.0}\n";

TEST(EstimatorConfig, ShippedFileLoadsAndMatchesTheDefaults) {
  const ImuGpsEstimatorParams p = loadEstimatorParamsFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/estimator.yaml");
  const ImuGpsEstimatorParams d;
  EXPECT_EQ(p.validate(), "");
  EXPECT_DOUBLE_EQ(p.origin.latitude_deg, d.origin.latitude_deg);
  EXPECT_DOUBLE_EQ(p.origin.longitude_deg, d.origin.longitude_deg);
  EXPECT_DOUBLE_EQ(p.origin.altitude_m, d.origin.altitude_m);
  EXPECT_DOUBLE_EQ(p.filter.accel_noise_stddev_mps2, d.filter.accel_noise_stddev_mps2);
  EXPECT_DOUBLE_EQ(p.filter.gyro_noise_stddev_radps, d.filter.gyro_noise_stddev_radps);
  EXPECT_NEAR(p.initial_yaw_stddev_rad, d.initial_yaw_stddev_rad, 1e-15);
  EXPECT_NEAR(p.initial_attitude_stddev_rad, d.initial_attitude_stddev_rad, 1e-15);
  EXPECT_DOUBLE_EQ(p.gate_sigma, 6.0);
  EXPECT_DOUBLE_EQ(p.gps_excess_correlation_time_s, 10.0);  // the GPS model's multipath time (sensors.yaml)
  EXPECT_EQ(p.max_consecutive_rejections, 10);
  EXPECT_EQ(p.init_fix_count, d.init_fix_count);
  EXPECT_DOUBLE_EQ(p.static_duration_s, d.static_duration_s);
  EXPECT_TRUE(p.use_gps_velocity);  // shipped on: quadcopter_sim publishes gps/velocity
}

TEST(EstimatorConfig, DefaultsAreMatchedToTheDefaultImuAndTheShippedFileFollowsTheSensors) {
  // The filter's defaults are the datasheet IMU's figures (ImuParams()) through matchImuNoise.
  ImuGpsEstimatorParams matched;
  matched.filter.imu_rate_hz = 1.0;  // overwritten
  matchImuNoise(ImuParams(), matched);
  const ImuGpsEstimatorParams d;
  EXPECT_DOUBLE_EQ(matched.filter.imu_rate_hz, d.filter.imu_rate_hz);
  EXPECT_NEAR(matched.filter.accel_noise_stddev_mps2, d.filter.accel_noise_stddev_mps2, 1e-4 * d.filter.accel_noise_stddev_mps2);
  EXPECT_NEAR(matched.filter.gyro_noise_stddev_radps, d.filter.gyro_noise_stddev_radps, 1e-4 * d.filter.gyro_noise_stddev_radps);
  EXPECT_NEAR(matched.filter.accel_bias_random_walk_mps2_sqrts, d.filter.accel_bias_random_walk_mps2_sqrts, 1e-9);
  EXPECT_NEAR(matched.filter.gyro_bias_random_walk_radps_sqrts, d.filter.gyro_bias_random_walk_radps_sqrts, 1e-10);
  EXPECT_NEAR(matched.accel_bias_initial_stddev_mps2, d.accel_bias_initial_stddev_mps2, 1e-6);
  EXPECT_NEAR(matched.gyro_bias_initial_stddev_radps, d.gyro_bias_initial_stddev_radps, 1e-6);

  // Per-sample white noise follows the rate; the bias instability adds 2 B^2 / tau of diffusion.
  ImuParams imu;
  imu.rate_hz = 200.0;
  imu.gyro_noise_density_radps_sqrthz = 0.001;
  imu.gyro_bias_random_walk_radps_sqrts = 3e-5;
  imu.gyro_bias_instability_radps = 4e-4;
  imu.bias_instability_time_s = 50.0;
  matchImuNoise(imu, matched);
  EXPECT_NEAR(matched.filter.gyro_noise_stddev_radps, 0.001 * std::sqrt(200.0), 1e-12);
  EXPECT_NEAR(matched.filter.gyro_bias_random_walk_radps_sqrts, std::sqrt(9e-10 + 2 * 1.6e-7 / 50.0), 1e-12);

  const YamlReader shipped = YamlReader::fromFile(std::string(AGRI_FLY_SOURCE_DIR) + "/config/estimator.yaml");
  EXPECT_TRUE(matchesSensors(shipped));
  EXPECT_NE(errorOf(kOrigin + "imu: {match_sensors: true, gyro_noise_stddev_radps: 0.1}\n")
                .find("est.yaml: imu.gyro_noise_stddev_radps: given while imu.match_sensors is true"),
            std::string::npos);
  EXPECT_EQ(errorOf(kOrigin + "imu: {match_sensors: false, gyro_noise_stddev_radps: 0.1}\n"), "");
}

TEST(EstimatorConfig, OriginOnlyIsEnoughAndDegreesAreConverted) {
  const auto p = loadEstimatorParams(YamlReader::fromString(kOrigin + "initialisation: {initial_yaw_deg: 90}\n"));
  EXPECT_NEAR(p.initial_yaw_rad, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(p.gps_horizontal_stddev_m, 0.25);
}

TEST(EstimatorConfig, BadInputNamesFileAndKey) {
  EXPECT_NE(errorOf("gps: {gate_sigma: 6}\n").find("est.yaml: origin.latitude_deg: missing"), std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "gps: {gate_sigma: -1}\n").find("est.yaml: gps.gate_sigma: must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "gps: {gate_sigma: .nan}\n").find("gps.gate_sigma"), std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "gps: {gate_sigma: six}\n").find("gps.gate_sigma"), std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "gps: {gate_sigmaa: 6}\n").find("gps.gate_sigmaa: unknown key"), std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "gps: {excess_correlation_time_s: -1}\n").find("gps.excess_correlation_time_s"),
            std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "gsp: {}\n").find("gsp: unknown key"), std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "gps: {max_consecutive_rejections: 0}\n").find("gps.max_consecutive_rejections"),
            std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "initialisation: {static_duration_s: 2, static_timeout_s: 1}\n")
                .find("initialisation.static_timeout_s"),
            std::string::npos);
  EXPECT_NE(errorOf(kOrigin + "initialisation: {initial_position_m: [1, 2]}\n").find("initialisation.initial_position_m"),
            std::string::npos);
  EXPECT_NE(errorOf("origin: {latitude_deg: 95, longitude_deg: 0, altitude_m: 0}\n").find("origin.latitude_deg"),
            std::string::npos);
  EXPECT_NE(errorOf("origin: [1, 2\n").find("est.yaml"), std::string::npos);  // malformed YAML
}

TEST(EstimatorConfig, MissingFileIsAnError) {
  try {
    loadEstimatorParamsFile("/nonexistent/estimator.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/estimator.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace agri_fly
