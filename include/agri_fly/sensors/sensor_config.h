#pragma once
// Loading the sensor models' parameters from config/sensors.yaml.
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/sensors/gps_model.h"
#include "agri_fly/sensors/imu_model.h"

namespace agri_fly {

/// The whole of config/sensors.yaml.
struct SensorConfig {
  ImuParams imu;
  GpsParams gps;
};
/// Reads a sensors file: its `imu` and `gps` maps (both required), the optional `imu_presets`,
/// and nothing else. Validates.
SensorConfig loadSensorConfig(const YamlReader& file);
/// A sensors file's IMU: the section of `imu_presets` that `imu.preset` names (if it names one;
/// unknown: ConfigError "imu.preset: unknown preset ..."), then the other keys of `imu` over it.
ImuParams loadSensorImu(const YamlReader& file);
/// Reads one map of IMU figures (every key optional) over `base`. Validates.
ImuParams loadImuParams(const YamlReader& imu, const ImuParams& base = ImuParams());
/// Reads the `gps` map (origin, noise, dropouts [{start_s, end_s}], jumps [{start_s, end_s, offset_m}]). Validates.
GpsParams loadGpsParams(const YamlReader& gps);

}  // namespace agri_fly
