#pragma once
// config/mission_manager.yaml, the mission_manager node's file: its keys checked in one pass and
// read into the parameters of the mission core, the pre-flight scene check and the route layer.
#include "agri_fly/common/timing_contract.h"
#include "agri_fly/mission/mission_manager.h"
#include "agri_fly/mission/mission_scene_check.h"
#include "agri_fly/mission/route_planner.h"

namespace agri_fly {

class YamlReader;

/// What the mission_manager node runs with.
struct MissionManagerConfig {
  MissionManagerParams manager;
  double planner_rate_hz = 30.0;  ///< depth frames the planner answers [Hz]; 0 = no planner
  double frame_tick_s = 0.002;    ///< base tick of the depth-frame schedule (the control period) [s]
  double goal_latency_s = 0.05;   ///< a tick waits for the diagnostics of frames at least this old [s]
  MissionSceneCheckParams scene_check;
  bool route = true;  ///< insert goals round the rows from the scene's layout
  RoutePlannerParams route_params;
};

/// Throws ConfigError "file: key: reason" for an unknown, malformed or out-of-range key of a
/// mission_manager file (every key is optional).
void checkMissionManagerConfig(const YamlReader& reader);

/// Reads a mission_manager file. The timing keys (tick_rate_hz, plan_latency_s, planner_rate_hz,
/// frame_tick_s) default to the timing contract and must agree with it when given. Throws
/// ConfigError naming the file and key.
MissionManagerConfig loadMissionManagerConfig(const YamlReader& reader,
                                              const TimingContract& timing = loadTimingContractOrDefault(""));

}  // namespace agri_fly
