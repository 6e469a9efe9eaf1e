#pragma once
// The keys of config/mission_manager.yaml (the mission_manager node's file), checked in one pass.
namespace agri_fly {

class YamlReader;

/// Throws ConfigError "file: key: reason" for an unknown, malformed or out-of-range key of a
/// mission_manager file (every key is optional; the node reads the values).
void checkMissionManagerConfig(const YamlReader& reader);

}  // namespace agri_fly
