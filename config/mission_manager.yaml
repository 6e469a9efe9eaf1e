# mission_manager (core agri_fly::MissionManagerParams; docs/mission.md). Every key is optional.
# The timing keys (tick_rate_hz, plan_latency_s, planner_rate_hz, frame_tick_s) come from the
# timing contract, config/timing.yaml; given here they must agree with it (planner_rate_hz: 0
# means no planner: the ticks do not wait for planner diagnostics).
estimator_settle_s: 1.0      # the estimate must be usable this long before take-off
spool_up_s: 0.5              # Agri-fly: spool-up 0.5 s (docs/references.md)
takeoff_speed_mps: 1.0       # peak climb speed of the take-off
hover_s: 3.0                 # Agri-fly: hover 3 s before the waypoints (docs/references.md)
ground_height_m: 0.0
landed_speed_mps: 0.15
landing_timeout_s: 15.0      # a landing not finished this long after its planned end aborts the mission
max_consecutive_fallbacks: 900     # planner frames in a row without a plan before aborting (30 s: a backstop;
                                   # the built-in planner recovers, then reports 'exhausted')
yaw_tolerance_deg: 15.0            # a waypoint with a yaw is reached when the heading is within this too
# The route layer: goals inserted round row ends and through gaps, from the scene's layout (plant
# positions and canopy widths, structures), never its leaves or branches (docs/mission.md).
route: true
route_clearance_m: 0.6             # route centre to a row or structure footprint (vehicle radius + margin) [m]
route_preferred_clearance_m: 1.5   # nearer than this a route costs more (keeps to the middle of an alley) [m]
route_acceptance_m: 1.0            # an inserted goal is passed within this [m]
route_cell_m: 0.2                  # grid resolution [m]
