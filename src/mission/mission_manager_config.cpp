#include "agri_fly/mission/mission_manager_config.h"

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"

#include <cmath>

namespace agri_fly {

void checkMissionManagerConfig(const YamlReader& reader) {
  ConfigSchema s;
  s.number("tick_rate_hz", ConfigRange::positive())
      .number("estimator_settle_s", ConfigRange::nonNegative())
      .number("spool_up_s", ConfigRange::nonNegative())
      .number("takeoff_speed_mps", ConfigRange::positive())
      .number("hover_s", ConfigRange::nonNegative())
      .number("plan_latency_s", ConfigRange::nonNegative())
      .number("ground_height_m")
      .number("landed_speed_mps", ConfigRange::positive())
      .integer("max_consecutive_fallbacks", ConfigRange::atLeast(1))
      .number("landing_timeout_s", ConfigRange::positive())
      .number("planner_rate_hz", ConfigRange::nonNegative())
      .number("frame_tick_s", ConfigRange::positive())
      .number("min_waypoint_clearance_m", ConfigRange::nonNegative())
      .number("max_height_above_scene_m", ConfigRange::positive())
      .number("yaw_tolerance_deg", ConfigRange::positive())
      .boolean("route")
      .number("route_cell_m", ConfigRange::positive())
      .number("route_clearance_m", ConfigRange::positive())
      .number("route_preferred_clearance_m", ConfigRange::positive())
      .number("route_acceptance_m", ConfigRange::positive());
  s.check(reader);
}

MissionManagerConfig loadMissionManagerConfig(const YamlReader& r, const TimingContract& timing) {
  checkMissionManagerConfig(r);
  MissionManagerConfig c;
  MissionManagerParams& p = c.manager;
  p.tick_rate_hz = timing.agreed("mission_rate_hz", r, "tick_rate_hz");
  p.estimator_settle_s = r.getDouble("estimator_settle_s", p.estimator_settle_s);
  p.spool_up_s = r.getDouble("spool_up_s", p.spool_up_s);
  p.takeoff_speed_mps = r.getDouble("takeoff_speed_mps", p.takeoff_speed_mps);
  p.hover_s = r.getDouble("hover_s", p.hover_s);
  p.plan_latency_s = timing.agreed("plan_latency_s", r, "plan_latency_s");
  p.ground_height_m = r.getDouble("ground_height_m", p.ground_height_m);
  p.landed_speed_mps = r.getDouble("landed_speed_mps", p.landed_speed_mps);
  p.max_consecutive_fallbacks = r.getInt("max_consecutive_fallbacks", p.max_consecutive_fallbacks);
  p.landing_timeout_s = r.getDouble("landing_timeout_s", p.landing_timeout_s);
  p.yaw_tolerance_rad = r.getDouble("yaw_tolerance_deg", p.yaw_tolerance_rad * 180.0 / M_PI) * M_PI / 180.0;
  const bool no_planner = r.has("planner_rate_hz") && r.getDouble("planner_rate_hz") == 0.0;
  c.planner_rate_hz = no_planner ? 0.0 : timing.agreed("depth_rate_hz", r, "planner_rate_hz");
  c.frame_tick_s = timing.agreed("tick_s", r, "frame_tick_s");
  c.goal_latency_s = timing.goal_latency_s;
  c.scene_check.min_waypoint_clearance_m = r.getDouble("min_waypoint_clearance_m", c.scene_check.min_waypoint_clearance_m);
  if (!(c.scene_check.min_waypoint_clearance_m >= 0.0)) r.fail("min_waypoint_clearance_m", "must be >= 0");
  c.scene_check.max_height_above_scene_m = r.getDouble("max_height_above_scene_m", c.scene_check.max_height_above_scene_m);
  c.route = r.getBool("route", c.route);
  RoutePlannerParams& rp = c.route_params;
  rp.cell_m = r.getDouble("route_cell_m", rp.cell_m);
  rp.clearance_m = r.getDouble("route_clearance_m", rp.clearance_m);
  rp.preferred_clearance_m = r.getDouble("route_preferred_clearance_m", rp.preferred_clearance_m);
  rp.intermediate_acceptance_m = r.getDouble("route_acceptance_m", rp.intermediate_acceptance_m);
  const std::string route_reason = rp.validate();
  if (!route_reason.empty()) r.fail(route_reason.substr(0, route_reason.find(':')), route_reason.substr(route_reason.find(':') + 2));
  if (!(c.frame_tick_s > 0.0)) r.fail("frame_tick_s", "must be positive");
  const std::string reason = p.validate();
  if (!reason.empty()) {
    const auto colon = reason.find(": ");
    r.fail(reason.substr(0, colon), colon == std::string::npos ? reason : reason.substr(colon + 2));
  }
  if (!(c.planner_rate_hz >= 0.0)) r.fail("planner_rate_hz", "must be >= 0");
  return c;
}

}  // namespace agri_fly
