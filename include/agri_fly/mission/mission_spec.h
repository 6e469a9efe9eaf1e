#pragma once
// Mission files: waypoints in the world frame and the rules of the flight. JSON
// (config/missions/*.json) or the original Agri-fly CSV of "x,y,z" lines.
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace agri_fly {

struct MissionWaypoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< world (ENU)
  std::optional<double> yaw_rad;  ///< none: face the direction of travel
  double speed_mps = 0.0;         ///< 0: the mission's max_speed_mps
  double hold_s = 0.0;            ///< hover this long once reached
  bool capture = false;           ///< the data cameras record while flying to and holding here
};

/// Where the vehicle stands at t = 0 (the launch's initial_position / initial_yaw override it).
struct MissionStart {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< world (ENU); z = the ground under the gear
  double yaw_rad = 0.0;                                  ///< heading of the body x axis from east [rad]
};

/// Plausibility bounds on a mission file (docs/mission.md "Limits" gives their sources).
struct MissionLimits {
  double max_altitude_m = 120.0;          ///< take-off and waypoint altitude: the open-category ceiling [m]
  double max_acceptance_radius_m = 5.0;   ///< [m]; also below every waypoint spacing
  double max_speed_mps = 10.0;            ///< mission and waypoint speeds [m/s]
  double min_landing_speed_mps = 0.1;     ///< [m/s]
  double max_landing_speed_mps = 3.0;     ///< [m/s]
  double max_time_limit_s = 86400.0;      ///< [s]; also at least the path at the speed limit
  double max_hold_s = 3600.0;             ///< per waypoint [s]
  std::size_t max_waypoints = 10000;
  std::size_t max_record_cameras = 16;
  std::size_t max_name_chars = 256;       ///< name and scene
  std::size_t max_file_bytes = 8u << 20;  ///< a mission file is read only up to this size [bytes]
};
inline constexpr MissionLimits kMissionLimits{};

struct MissionSpec {
  std::string name;
  std::string scene;                   ///< the scene it was made for ("" = any)
  double takeoff_altitude_m = 2.0;     ///< above the start position
  double acceptance_radius_m = 1.0;    ///< a waypoint is reached within this distance
  double max_speed_mps = 2.0;
  double time_limit_s = 300.0;         ///< simulated seconds from start to landed
  double landing_speed_mps = 0.5;
  std::vector<std::string> record_cameras;  ///< data cameras that save frames ("left", "right")
  std::vector<MissionWaypoint> waypoints;
  std::optional<MissionStart> start;   ///< none: the launch's initial pose

  /// "" if usable, else the reason naming the field (e.g. "waypoints[2].position_m: below the ground").
  std::string validate() const;
};

/// Loads a mission from .json or .csv (by extension). Throws ConfigError naming the file and the
/// key (JSON path or CSV line) for missing, malformed or impossible values.
MissionSpec loadMissionFile(const std::string& path);
/// Parses JSON text; `origin` names it in errors.
MissionSpec parseMissionJson(const std::string& text, const std::string& origin);
/// Parses the original Agri-fly CSV: one "x,y,z" waypoint per line (blank lines and # comments skipped).
MissionSpec parseMissionCsv(const std::string& text, const std::string& origin);

/// The pose the vehicle starts from: the overrides where given, else the mission's start, else
/// (a mission without one) on the ground under its first waypoint facing the second, else (no
/// mission) the fallback (position [m], yaw [rad]).
MissionStart resolveStartPose(const MissionSpec* mission, const std::optional<Eigen::Vector3d>& position_override_m,
                              const std::optional<double>& yaw_override_rad, const MissionStart& fallback);

}  // namespace agri_fly
