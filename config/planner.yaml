# depth_planner: RAPPIDS-style pyramid planner on the depth image (docs/planner.md).
# Defaults follow Agri-fly's RAPPIDS parameters (Bucki, Lee & Mueller, RA-L 2020; docs/references.md).
planner:
  min_thrust_mps2: 5.0            # mass-normalised collective thrust bounds [m/s^2]
  max_thrust_mps2: 30.0
  max_body_rate_radps: 20.0       # roll/pitch rate bound [rad/s]
  feasibility_min_section_s: 0.02 # recursive feasibility test stops below this [s]
  vehicle_radius_m: 0.174         # planning radius (physical 0.116 m) [m]
  max_speed_per_axis_mps: 0.0     # |v| per camera-frame axis; 0 = no bound [m/s]
  max_speed_mps: 2.0              # bound on the speed |v|; the node sets it from the mission [m/s]
  adaptive_sampling: true         # end points drawn for the current state (speed x duration, free depth)
  min_speed_fraction: 0.1         # end distance = fraction x speed bound x duration ...
  max_speed_fraction: 0.7         # (0.6 holds the start speed, 0.533 peaks at the bound from rest)
  min_end_range_m: 0.3            # ... but at least this [m]
  min_end_depth_m: 1.5            # without adaptive_sampling: sampled end point depth [m]
  max_end_depth_m: 3.0
  min_duration_s: 2.0             # sampled duration [s]
  max_duration_s: 3.0
  central_fraction: 0.8           # end pixels in the central 80 % of the image
  max_candidates: 20000           # budget per depth frame [candidates]
  max_pyramids: 64
  no_return_depth_m: 6.0          # +inf pixels (REP 117: no return within range) are free up to this depth: the D455's 6 m range limit [m]
  unknown_depth_is_free: false    # NaN / -inf / <= 0 pixels are unknown: an obstacle on their ray (true: free as +inf)
  unknown_depth_radii: 2.0        # ... at this many vehicle radii deep (nearer is assumed free, as round the vehicle)
  stereo_hole_fill_max_px: 64     # NaN runs along a row up to this long, bounded by depth both sides, take the nearer side (0 = off) [px]
  stereo_baseline_m: 0.095        # the D455's; NaN runs between no-return pixels up to ceil(fx b / no_return_depth_m) + 2 px are beyond range (0 = not stereo) [m]
  fov_margin_px: 0
  pyramid_grid_stride_px: 0       # pyramids grown on stride x stride cells (block minima); 0 = auto (width / 160)
  near_field_margin_m: 0.3        # near the camera a section may leave the FOV by this much [m]
  near_field_max_depth_m: 2.0     # ... but only down to this depth [m]
  local_near_field: true          # near field proven by distance to image tiles, not the nearest pixel anywhere
  near_field_sphere_in_fov: true  # beyond the start region the whole sphere stays in the view (docs/planner.md); false: RAPPIDS rule
  min_valid_pixel_fraction: 0.0
  goal_reach_distance_m: 1.5
  goal_sample_fraction: 0.25
  goal_sample_stddev_m: 0.05
  brake_deceleration_mps2: 4.0
  min_brake_duration_s: 0.5
  stop_check_interval: 8
  recorded_candidates: 50         # sampled candidates shown in rviz
  prune_by_cost: true             # drop candidates that cannot beat the best cost before generating them

# Node-only settings.
node:
  seed: 1                         # per-frame seed = deriveSeed(seed, frame stamp in ns)
  # plan_latency_s and goal_latency_s: config/timing.yaml (given here, they must agree with it)
  divergence_threshold_m: 0.5     # restart from odometry when the reference is this far off [m]
  wall_clock_cap_s: 0.0           # > 0: also stop searching after this much wall time (non-deterministic)
  world_frame: world
  base_frame: base_link
  camera_frame: camera_depth_optical_frame
  camera_extrinsic: [0.1, 0.0, 0.0, 0.5, -0.5, 0.5, -0.5]  # fallback camera in base_link: x y z qw qx qy qz
  tf_timeout_s: 2.0
  marker_trajectory_samples: 30
  planner_class: ""               # "" = the built-in replanner; else a pluginlib class of base agri_fly::Planner
  # Yaw policy: look where you fly.
  yaw_mode: goal                  # goal: turn the camera toward the goal; keep: publish no yaw
  max_yaw_rate_radps: 1.0         # peak yaw rate of a turn [rad/s]
  min_turn_duration_s: 0.6        # shortest yaw turn (bounds the yaw acceleration) [s]
  yaw_goal_min_distance_m: 0.5    # nearer than this (horizontally): the waypoint's yaw, or keep [m]
  turn_in_place_deg: 35.0         # goal this far off the camera axis: stop and turn first [deg]
  turn_in_place_max_speed_mps: 0.3  # faster than this: brake before turning [m/s]
  # Recovery when nothing is collision-free: brake, scan, back off along the flown path, give up.
  recovery_brake_frames: 10
  recovery_scan_frames: 45
  recovery_scan_angle_deg: 35.0
  recovery_back_off_m: 1.5
  recovery_back_off_speed_mps: 0.5
  recovery_max_attempts: 3
