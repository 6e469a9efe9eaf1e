#pragma once
// Loading the estimator's parameters from config/estimator.yaml (documented there).
#include <string>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/estimation/imu_gps_estimator.h"

namespace agri_fly {

/// Reads an estimator config rooted at `root`: `origin` is required (it must match the simulator's
/// gps.origin), the `imu`, `initialisation`, `gps` and `health` maps are optional key by key.
/// Unknown keys in those maps are errors (a typo would otherwise silently keep a default).
/// Throws ConfigError naming the file and key on a missing, malformed or unusable value.
ImuGpsEstimatorParams loadEstimatorParams(const YamlReader& root);
/// Same, from a file.
ImuGpsEstimatorParams loadEstimatorParamsFile(const std::string& path);

}  // namespace agri_fly
