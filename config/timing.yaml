# The lockstep timing contract (docs/configuration.md): the one place these figures are written.
# quadcopter_sim, renderer, depth_planner, mission_manager and the example straight_line_planner
# read it (the namespace parameter `timing_config`, default this file); the other configs leave
# these keys out, and where they still give one (cameras.yaml tick_s and the depth camera's
# rate_hz, a planner's node.plan_latency_s) it must agree, or the node stops at start-up naming
# both files.
tick_s: 0.002            # the control tick (sim.yaml control_rate_hz = 1 / tick_s)
depth_rate_hz: 30.0      # the navigation depth camera's frames, and so the planner's answers
depth_camera: front      # that camera's name in cameras.yaml
render_latency_s: 0.002  # the simulator waits for a frame stamped t before stepping past t + this
plan_latency_s: 0.02     # a plan for the frame at t starts at t + this (also take-off and landing)
mission_rate_hz: 10.0    # mission-manager decisions: goals and their acknowledgements
goal_latency_s: 0.05     # a goal stamped t applies to depth frames stamped >= t + this
