#pragma once
// The mission report (report.json and report.md in the run folder; fields in docs/mission.md):
// the state machine's account of how the mission ended plus what the node measured over the run.
// Composed here from plain values, so the node only gathers them and writes the files.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "agri_fly/mission/mission_manager.h"

namespace agri_fly {

/// How the state machine saw the mission end (missionOutcome reads it off a MissionManager).
struct MissionOutcome {
  bool succeeded = false;         ///< landed with every waypoint reached
  MissionEndCode end_code = MissionEndCode::kNone;
  std::string abort_reason;       ///< "" unless it aborted
  double start_s = -1.0;          ///< take-off tick [s]; < 0: never took off
  int waypoints_reached = 0;
  int route_goals_passed = 0;     ///< inserted route goals passed
  std::string route_problem;      ///< why no route could be planned ("" when it was)
};
MissionOutcome missionOutcome(const MissionManager& manager);

/// What the node measured over the run.
struct MissionRunRecord {
  double end_s = 0.0;                 ///< the last mission tick [s]
  double first_stamp_s = -1.0;        ///< the first estimate [s]; < 0: none came
  double wall_s = 0.0;                ///< wall time since the first estimate [s]
  std::string interrupted;            ///< why the run stopped before the mission ended ("" when it did not)
  /// Nodes the mission depends on that died or never started: name -> what ("died", ...). Any
  /// entry fails the run (end_reason node_failed), whatever the flight did.
  std::map<std::string, std::string> failed_nodes;
  int collisions = 0;
  int planner_fallback_frames = 0;
  std::map<std::string, int> planner_behaviour_frames;  ///< frames per recovery behaviour (brake, scan, ...)
  double path_length_m = 0.0;         ///< of the ground truth [m]
  double min_clearance_m = std::numeric_limits<double>::infinity();  ///< [m]; infinite: none measured
  double min_clearance_time_s = -1.0; ///< its stamp [s]; < 0: none
  std::uint32_t min_clearance_part_id = 0;
  std::uint32_t fruits_imaged = 0;    ///< distinct fruits annotated in the dataset
};

/// The report's fields, as written to report.json.
struct MissionReport {
  std::string mission;
  double max_speed_mps = 0.0;   ///< the mission's speed limit (the plots' reference line)
  bool success = false;         ///< landed, every waypoint reached, not interrupted
  std::string reason;           ///< "landed", the abort reason, or why it was interrupted
  std::string end_reason;       ///< missionEndCodeName of the end, "interrupted", or "node_failed"
  std::map<std::string, std::string> failed_nodes;  ///< see MissionRunRecord::failed_nodes
  int planner_fallback_frames = 0;
  int route_goals_passed = 0;
  std::string route_problem;
  std::map<std::string, int> planner_behaviour_frames;
  int collisions = 0;
  int waypoints_reached = 0;
  std::size_t waypoints_total = 0;
  double duration_s = 0.0;      ///< take-off to the end [s]; 0 without a take-off
  double path_length_m = 0.0;
  std::optional<double> min_clearance_m;       ///< none: no clearance published (no scene), or nothing woody near
  std::optional<double> min_clearance_time_s;  ///< [s]
  std::uint32_t min_clearance_part_id = 0;
  std::uint32_t fruits_imaged = 0;
  double simulated_s = 0.0;     ///< first estimate to the end, simulated [s]
  double wall_s = 0.0;          ///< the same, wall clock [s]
  double real_time_factor = 0.0;  ///< simulated_s / wall_s; 0 without wall time
};

MissionReport composeMissionReport(const MissionSpec& spec, const MissionOutcome& outcome, const MissionRunRecord& run);

/// report.json: an object with one key per MissionReport field (null for an absent clearance),
/// indented by 2, ending in a newline.
std::string missionReportJson(const MissionReport& report);
/// report.md: the headline figures as a Markdown table.
std::string missionReportMarkdown(const MissionReport& report);

}  // namespace agri_fly
