#include "agri_fly/planning/planner_config.h"

#include <cmath>

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"

namespace agri_fly {

namespace {
// Names and types; the ranges are validate()'s.
ConfigSchema plannerSchema() {
  ConfigSchema s;
  for (const char* key : {"min_thrust_mps2", "max_thrust_mps2", "max_body_rate_radps", "feasibility_min_section_s",
                          "vehicle_radius_m", "max_speed_per_axis_mps", "min_end_depth_m", "max_end_depth_m",
                          "min_duration_s", "max_duration_s", "central_fraction", "no_return_depth_m", "stereo_baseline_m",
                          "near_field_margin_m", "min_valid_pixel_fraction", "goal_reach_distance_m",
                          "goal_sample_fraction", "goal_sample_stddev_m", "brake_deceleration_mps2",
                          "min_brake_duration_s", "max_speed_mps", "min_speed_fraction", "max_speed_fraction",
                          "min_end_range_m", "near_field_max_depth_m", "unknown_depth_radii"})
    s.number(key);
  for (const char* key : {"max_candidates", "max_pyramids", "fov_margin_px", "pyramid_grid_stride_px",
                          "stop_check_interval", "recorded_candidates", "stereo_hole_fill_max_px"})
    s.integer(key);
  s.boolean("prune_by_cost").boolean("adaptive_sampling").boolean("local_near_field").boolean("unknown_depth_is_free").boolean("near_field_sphere_in_fov");
  return s;
}

// The depth_planner node's own section (read in the node).
ConfigSchema plannerNodeSchema() {
  ConfigSchema s;
  s.integer("seed", ConfigRange::nonNegative()).number("plan_latency_s", ConfigRange::nonNegative())
      .number("goal_latency_s", ConfigRange::nonNegative()).number("divergence_threshold_m", ConfigRange::positive())
      .number("wall_clock_cap_s", ConfigRange::nonNegative()).string("world_frame").string("base_frame")
      .string("camera_frame").numbers("camera_extrinsic", 7).number("tf_timeout_s", ConfigRange::positive())
      .integer("marker_trajectory_samples", ConfigRange::atLeast(2)).string("yaw_mode", {"goal", "keep"})
      .number("max_yaw_rate_radps", ConfigRange::positive()).number("yaw_goal_min_distance_m", ConfigRange::nonNegative())
      .string("planner_class").number("min_turn_duration_s", ConfigRange::positive())
      .number("turn_in_place_deg", ConfigRange::positive()).number("turn_in_place_max_speed_mps", ConfigRange::positive())
      .integer("recovery_brake_frames", ConfigRange::atLeast(1)).integer("recovery_scan_frames", ConfigRange::nonNegative())
      .number("recovery_scan_angle_deg", ConfigRange::nonNegative()).number("recovery_back_off_m", ConfigRange::nonNegative())
      .number("recovery_back_off_speed_mps", ConfigRange::positive())
      .integer("recovery_max_attempts", ConfigRange::atLeast(1));
  return s;
}
}  // namespace

void checkPlannerConfigFile(const YamlReader& file) {
  ConfigSchema s;
  s.map("planner", plannerSchema()).required().map("node", plannerNodeSchema());
  s.check(file);
}

DepthPyramidPlannerParams loadDepthPyramidPlannerParams(const YamlReader& r) {
  plannerSchema().check(r);
  DepthPyramidPlannerParams p;
  InputLimits& l = p.limits;
  l.min_thrust_mps2 = r.getDouble("min_thrust_mps2", l.min_thrust_mps2);
  l.max_thrust_mps2 = r.getDouble("max_thrust_mps2", l.max_thrust_mps2);
  l.max_body_rate_radps = r.getDouble("max_body_rate_radps", l.max_body_rate_radps);
  l.min_section_s = r.getDouble("feasibility_min_section_s", l.min_section_s);
  p.vehicle_radius_m = r.getDouble("vehicle_radius_m", p.vehicle_radius_m);
  p.max_speed_per_axis_mps = r.getDouble("max_speed_per_axis_mps", p.max_speed_per_axis_mps);
  p.max_speed_mps = r.getDouble("max_speed_mps", p.max_speed_mps);
  p.adaptive_sampling = r.getBool("adaptive_sampling", p.adaptive_sampling);
  p.min_speed_fraction = r.getDouble("min_speed_fraction", p.min_speed_fraction);
  p.max_speed_fraction = r.getDouble("max_speed_fraction", p.max_speed_fraction);
  p.min_end_range_m = r.getDouble("min_end_range_m", p.min_end_range_m);
  p.min_end_depth_m = r.getDouble("min_end_depth_m", p.min_end_depth_m);
  p.max_end_depth_m = r.getDouble("max_end_depth_m", p.max_end_depth_m);
  p.min_duration_s = r.getDouble("min_duration_s", p.min_duration_s);
  p.max_duration_s = r.getDouble("max_duration_s", p.max_duration_s);
  p.central_fraction = r.getDouble("central_fraction", p.central_fraction);
  p.max_candidates = r.getInt("max_candidates", p.max_candidates);
  p.max_pyramids = r.getInt("max_pyramids", p.max_pyramids);
  p.no_return_depth_m = r.getDouble("no_return_depth_m", p.no_return_depth_m);
  p.fov_margin_px = r.getInt("fov_margin_px", p.fov_margin_px);
  p.pyramid_grid_stride_px = r.getInt("pyramid_grid_stride_px", p.pyramid_grid_stride_px);
  p.near_field_margin_m = r.getDouble("near_field_margin_m", p.near_field_margin_m);
  p.near_field_max_depth_m = r.getDouble("near_field_max_depth_m", p.near_field_max_depth_m);
  p.local_near_field = r.getBool("local_near_field", p.local_near_field);
  p.unknown_depth_is_free = r.getBool("unknown_depth_is_free", p.unknown_depth_is_free);
  p.unknown_depth_radii = r.getDouble("unknown_depth_radii", p.unknown_depth_radii);
  p.stereo_hole_fill_max_px = r.getInt("stereo_hole_fill_max_px", p.stereo_hole_fill_max_px);
  p.stereo_baseline_m = r.getDouble("stereo_baseline_m", p.stereo_baseline_m);
  p.near_field_sphere_in_fov = r.getBool("near_field_sphere_in_fov", p.near_field_sphere_in_fov);
  p.min_valid_pixel_fraction = r.getDouble("min_valid_pixel_fraction", p.min_valid_pixel_fraction);
  p.goal_reach_distance_m = r.getDouble("goal_reach_distance_m", p.goal_reach_distance_m);
  p.goal_sample_fraction = r.getDouble("goal_sample_fraction", p.goal_sample_fraction);
  p.goal_sample_stddev_m = r.getDouble("goal_sample_stddev_m", p.goal_sample_stddev_m);
  p.brake_deceleration_mps2 = r.getDouble("brake_deceleration_mps2", p.brake_deceleration_mps2);
  p.min_brake_duration_s = r.getDouble("min_brake_duration_s", p.min_brake_duration_s);
  p.stop_check_interval = r.getInt("stop_check_interval", p.stop_check_interval);
  p.recorded_candidates = r.getInt("recorded_candidates", p.recorded_candidates);
  p.prune_by_cost = r.getBool("prune_by_cost", p.prune_by_cost);
  const std::string why = p.validate();
  if (!why.empty()) {
    // Name the offending key: validate() starts its reason with the field name.
    std::string field = why.substr(0, why.find(' '));
    if (field.rfind("limits.", 0) == 0) {
      field = field.substr(7);
      if (field == "min_section_s") field = "feasibility_min_section_s";
    }
    r.fail(field, why);
  }
  return p;
}

ReplannerParams loadReplannerParams(const YamlReader& r) {
  plannerNodeSchema().check(r);
  ReplannerParams p;
  p.plan_latency_s = r.getDouble("plan_latency_s", p.plan_latency_s);
  p.goal_latency_s = r.getDouble("goal_latency_s", p.goal_latency_s);
  p.divergence_threshold_m = r.getDouble("divergence_threshold_m", p.divergence_threshold_m);
  const std::string yaw_mode = r.getString("yaw_mode", "goal");
  if (yaw_mode != "goal" && yaw_mode != "keep") r.fail("yaw_mode", "expected 'goal' or 'keep', got '" + yaw_mode + "'");
  YawPolicyParams& y = p.yaw;
  y.enabled = yaw_mode == "goal";
  y.max_yaw_rate_radps = r.getDouble("max_yaw_rate_radps", y.max_yaw_rate_radps);
  y.min_turn_duration_s = r.getDouble("min_turn_duration_s", y.min_turn_duration_s);
  y.goal_min_distance_m = r.getDouble("yaw_goal_min_distance_m", y.goal_min_distance_m);
  y.turn_in_place_rad = r.getDouble("turn_in_place_deg", y.turn_in_place_rad * 180.0 / M_PI) * M_PI / 180.0;
  y.turn_in_place_max_speed_mps = r.getDouble("turn_in_place_max_speed_mps", y.turn_in_place_max_speed_mps);
  RecoveryParams& c = p.recovery;
  c.brake_frames = r.getInt("recovery_brake_frames", c.brake_frames);
  c.scan_frames = r.getInt("recovery_scan_frames", c.scan_frames);
  c.scan_angle_rad = r.getDouble("recovery_scan_angle_deg", c.scan_angle_rad * 180.0 / M_PI) * M_PI / 180.0;
  c.back_off_distance_m = r.getDouble("recovery_back_off_m", c.back_off_distance_m);
  c.back_off_speed_mps = r.getDouble("recovery_back_off_speed_mps", c.back_off_speed_mps);
  c.max_attempts = r.getInt("recovery_max_attempts", c.max_attempts);
  const std::string why = p.validate();
  if (!why.empty()) r.fail(why.substr(0, why.find(':')), why.substr(why.find(':') + 2));
  return p;
}

}  // namespace agri_fly
