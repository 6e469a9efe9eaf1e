# Cascaded controller (node `controller`, core agri_fly::ControllerParams; docs/controller.md).
# Gains follow the Agri-fly / Mueller-lab cascade (docs/references.md, "Agri-fly"). The position, attitude and
# rate gains are required; the other keys fall back to the defaults shown here.

position:
  # a_cmd = a_ref + 2 zeta wn (v_ref - v) + wn^2 (p_ref - p)
  natural_frequency_radps: 2.0
  damping_ratio: 0.7
  max_proper_acceleration_mps2: 20.0   # bound on |a_cmd - g|; horizontal is trimmed first
  min_vertical_acceleration_g: 0.5     # never push up with less than 0.5 g
  drag_compensation: true              # add the airframe's linear drag c v / m to a_cmd

attitude:
  time_constant_xy_s: 0.08             # tilt error -> roll/pitch rate
  time_constant_z_s: 0.40              # yaw error -> yaw rate
  rate_feedforward: true               # body rates from the trajectory's jerk and yaw rate
  max_body_rate_radps: 20.0            # bound on the norm of the desired body rates

rate:
  # torque = J (w_des - w) / tau + w x J w
  time_constant_xy_s: 0.04
  time_constant_z_s: 0.20

gravity_mps2: 9.80665

landing:
  # After the trajectory has ended at ground level and the vehicle has rested there for hold_s,
  # the motors idle until a newer trajectory starts.
  disarm_after_landing: true
  ground_height_m: 0.0                 # world z of the ground (base_link rests landing_gear_height above it)
  height_tolerance_m: 0.05
  speed_tolerance_mps: 0.1
  hold_s: 0.5
