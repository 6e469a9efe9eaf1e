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
/// Reads a sensors file: its `imu` and `gps` maps (both required), and nothing else. Validates.
SensorConfig loadSensorConfig(const YamlReader& file);
/// Reads the `imu` map (every key optional; defaults are ImuParams'). Validates.
ImuParams loadImuParams(const YamlReader& imu);
/// Reads the `gps` map (origin, noise, dropouts [{start_s, end_s}], jumps [{start_s, end_s, offset_m}]). Validates.
GpsParams loadGpsParams(const YamlReader& gps);

}  // namespace agri_fly
