#pragma once
// Loading DepthPyramidPlannerParams from YAML (config/planner.yaml, key `planner`).
#include <string>

#include "agri_fly/planning/depth_pyramid_planner.h"
#include "agri_fly/planning/replanner.h"

namespace agri_fly {

class YamlReader;

/// Reads the planner's params from `reader` (rooted at the `planner` map). Absent keys keep the
/// documented defaults; malformed or out-of-range ones throw ConfigError naming file and key.
DepthPyramidPlannerParams loadDepthPyramidPlannerParams(const YamlReader& reader);

/// Reads the receding-horizon layer's params from `reader` (rooted at the `node` map of
/// config/planner.yaml: latencies, yaw policy, recovery). Same error rules.
ReplannerParams loadReplannerParams(const YamlReader& reader);

/// Checks a whole planner file: its `planner` map and the depth_planner node's `node` map.
/// Throws ConfigError "file: key: reason" for an unknown, malformed or out-of-range key.
void checkPlannerConfigFile(const YamlReader& file);

}  // namespace agri_fly
