# quadcopter_sim: the simulated world clock, the vehicle's start and the lockstep contract.
seed: 1                      # every noise source derives from it (overridden by the launch arg seed:=)
physics_step_s: 0.001        # RK4 step and base tick (<= 1 ms)
control_rate_hz: 500.0       # ground truth, /clock and rotor commands
initial_position_m: [0.0, 0.0, 0.0]   # z is raised to the landing gear height
initial_yaw_rad: 0.0
hard_landing_speed_mps: 1.0  # ground contacts faster than this are reported on `collisions`
tf_rate_hz: 100.0            # world -> base_link_gt broadcast rate
clock_rate_hz: 100.0        # /clock publications; nodes act on message stamps, /clock only sets ros::Time::now()
joint_state_rate_hz: 30.0    # rotor angles for robot_state_publisher
clearance_rate_hz: 100.0     # ground_truth/clearance (distance to the nearest trunk/branch) when a scene is loaded
duration_s: 0.0              # stop after this much simulated time (0: run until shut down)
lockstep:
  enabled: true              # false: free-run, paced to real_time_factor
  real_time_factor: 1.0      # free-run only: 1 = wall clock, 0 = as fast as possible
  timeout_s: 60.0            # wall seconds without a due input before the simulator gives up (exit 1)
  resend_after_s: 2.0        # re-publish a tick whose command is overdue (lost message at start-up)
  start_gate: [controller]   # sources that must acknowledge something before the first step
  requirements: []           # periodic inputs: [{source: renderer, rate_hz: 30, latency_s: 0.002}]
