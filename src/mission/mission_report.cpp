#include "agri_fly/mission/mission_report.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace agri_fly {

MissionOutcome missionOutcome(const MissionManager& manager) {
  MissionOutcome o;
  o.succeeded = manager.succeeded();
  o.end_code = manager.endCode();
  o.abort_reason = manager.abortReason();
  o.start_s = manager.startTime();
  o.waypoints_reached = manager.waypointsReached();
  o.route_goals_passed = manager.intermediateGoalsPassed();
  o.route_problem = manager.routeProblem();
  return o;
}

MissionReport composeMissionReport(const MissionSpec& spec, const MissionOutcome& outcome, const MissionRunRecord& run) {
  MissionReport r;
  const bool interrupted = !run.interrupted.empty();
  r.mission = spec.name;
  r.max_speed_mps = spec.max_speed_mps;
  r.success = outcome.succeeded && !interrupted;
  r.reason = interrupted ? run.interrupted : r.success ? "landed" : outcome.abort_reason;
  r.end_reason = interrupted ? "interrupted" : missionEndCodeName(outcome.end_code);
  if (!run.failed_nodes.empty()) {
    // Named first: what stopped the run (or left it without a part of it), not who waited for it.
    std::string nodes;
    for (const auto& [name, what] : run.failed_nodes) nodes += (nodes.empty() ? "" : ", ") + name + " " + what;
    r.reason = nodes + "; " + (outcome.succeeded && !interrupted ? "the flight landed, but the run is incomplete" : r.reason);
    r.success = false;
    r.end_reason = "node_failed";
    r.failed_nodes = run.failed_nodes;
  }
  r.planner_fallback_frames = run.planner_fallback_frames;
  r.route_goals_passed = outcome.route_goals_passed;
  r.route_problem = outcome.route_problem;
  r.planner_behaviour_frames = run.planner_behaviour_frames;
  r.collisions = run.collisions;
  r.waypoints_reached = outcome.waypoints_reached;
  r.waypoints_total = spec.waypoints.size();
  r.duration_s = outcome.start_s >= 0.0 ? run.end_s - outcome.start_s : 0.0;
  r.path_length_m = run.path_length_m;
  if (std::isfinite(run.min_clearance_m)) r.min_clearance_m = run.min_clearance_m;
  if (run.min_clearance_time_s >= 0.0) r.min_clearance_time_s = run.min_clearance_time_s;
  r.min_clearance_part_id = run.min_clearance_part_id;
  r.fruits_imaged = run.fruits_imaged;
  r.simulated_s = run.first_stamp_s >= 0.0 ? run.end_s - run.first_stamp_s : 0.0;
  r.wall_s = run.wall_s;
  r.real_time_factor = run.wall_s > 0.0 ? r.simulated_s / run.wall_s : 0.0;
  return r;
}

std::string missionReportJson(const MissionReport& r) {
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  const nlohmann::json report = {
      {"mission", r.mission},
      {"max_speed_mps", r.max_speed_mps},
      {"success", r.success},
      {"reason", r.reason},
      {"end_reason", r.end_reason},
      {"failed_nodes", r.failed_nodes},
      {"planner_fallback_frames", r.planner_fallback_frames},
      {"route_goals_passed", r.route_goals_passed},
      {"route_problem", r.route_problem},
      {"planner_behaviour_frames", r.planner_behaviour_frames},
      {"collisions", r.collisions},
      {"waypoints_reached", r.waypoints_reached},
      {"waypoints_total", r.waypoints_total},
      {"duration_s", r.duration_s},
      {"path_length_m", r.path_length_m},
      {"min_clearance_m", optional(r.min_clearance_m)},
      {"min_clearance_time_s", optional(r.min_clearance_time_s)},
      {"min_clearance_part_id", r.min_clearance_part_id},
      {"fruits_imaged", r.fruits_imaged},
      {"simulated_s", r.simulated_s},
      {"wall_s", r.wall_s},
      {"real_time_factor", r.real_time_factor},
  };
  return report.dump(2) + "\n";
}

std::string missionReportMarkdown(const MissionReport& r) {
  std::ostringstream md;
  md << "# Mission report: " << r.mission << "\n\n"
     << "| | |\n|---|---|\n"
     << "| result | " << (r.success ? "success" : "FAILED: " + r.reason) << " |\n"
     << "| waypoints | " << r.waypoints_reached << " of " << r.waypoints_total << " |\n"
     << "| collisions | " << r.collisions << " |\n"
     << "| duration | " << r.duration_s << " s |\n"
     << "| path length | " << r.path_length_m << " m |\n"
     << "| min clearance | ";
  if (r.min_clearance_m) {
    md << *r.min_clearance_m << " m at " << r.min_clearance_time_s.value_or(-1.0) << " s (part "
       << r.min_clearance_part_id << ")";
  } else {
    md << "n/a";
  }
  md << " |\n"
     << "| fruits imaged | " << r.fruits_imaged << " |\n";
  return md.str();
}

}  // namespace agri_fly
