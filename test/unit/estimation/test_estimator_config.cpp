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
  EXPECT_EQ(p.max_consecutive_rejections, 10);
  EXPECT_EQ(p.init_fix_count, d.init_fix_count);
  EXPECT_DOUBLE_EQ(p.static_duration_s, d.static_duration_s);
  EXPECT_TRUE(p.use_gps_velocity);  // shipped on: quadcopter_sim publishes gps/velocity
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
