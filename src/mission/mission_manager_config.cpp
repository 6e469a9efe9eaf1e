#include "agri_fly/mission/mission_manager_config.h"

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"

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
      .number("planner_rate_hz", ConfigRange::nonNegative())
      .number("frame_tick_s", ConfigRange::positive())
      .number("min_waypoint_clearance_m", ConfigRange::nonNegative())
      .number("yaw_tolerance_deg", ConfigRange::positive())
      .boolean("route")
      .number("route_cell_m", ConfigRange::positive())
      .number("route_clearance_m", ConfigRange::positive())
      .number("route_preferred_clearance_m", ConfigRange::positive())
      .number("route_acceptance_m", ConfigRange::positive());
  s.check(reader);
}

}  // namespace agri_fly
