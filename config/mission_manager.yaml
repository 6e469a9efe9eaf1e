# mission_manager (core agri_fly::MissionManagerParams; docs/mission.md). Every key is optional.
# The timing keys (tick_rate_hz, plan_latency_s, planner_rate_hz, frame_tick_s) come from the
# timing contract, config/timing.yaml; given here they must agree with it (planner_rate_hz: 0
# means no planner: the ticks do not wait for planner diagnostics).
estimator_settle_s: 1.0      # the estimate must be usable this long before take-off
spool_up_s: 0.5              # the original Agri-fly's stages (docs/mission.md)
takeoff_speed_mps: 1.0       # peak climb speed of the take-off
hover_s: 3.0                 # hover 3 s before the waypoints, as the original Agri-fly
ground_height_m: 0.0
landed_speed_mps: 0.15
max_consecutive_fallbacks: 60      # planner frames in a row without a collision-free plan before aborting
estimator_ok_position_stddev_m: 1.5   # the estimate counts as usable below this position sigma
estimator_diverged_position_stddev_m: 10.0
