#pragma once
// Loading the estimator's parameters from config/estimator.yaml (documented there).
#include <string>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/estimation/imu_gps_estimator.h"
#include "agri_fly/sensors/imu_model.h"

namespace agri_fly {

/// Reads an estimator config rooted at `root`: `origin` is required (it must match the simulator's
/// gps.origin), the `imu`, `initialisation`, `gps` and `health` maps are optional key by key.
/// Unknown keys in those maps are errors (a typo would otherwise silently keep a default).
/// Throws ConfigError naming the file and key on a missing, malformed or unusable value.
ImuGpsEstimatorParams loadEstimatorParams(const YamlReader& root);
/// The filter's IMU model matched to a simulated IMU: per-sample white noise at its rate
/// (density * sqrt(rate)), the bias instability folded into the bias random walk
/// (K^2 + 2 B^2 / tau: a Gauss-Markov bias's variance grows at 2 B^2 / tau from a known value),
/// and the turn-on prior sqrt(initial^2 + B^2). Leaves everything else as it is.
void matchImuNoise(const ImuParams& imu, ImuGpsEstimatorParams& params);
/// estimator.yaml's `imu.match_sensors` (default false): the node then takes the IMU model from the
/// simulator's sensors file (matchImuNoise) instead of the file's own figures.
bool matchesSensors(const YamlReader& root);
/// Same, from a file.
ImuGpsEstimatorParams loadEstimatorParamsFile(const std::string& path);

}  // namespace agri_fly
