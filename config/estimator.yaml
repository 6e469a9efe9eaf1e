# IMU/GPS error-state Kalman filter (node `state_estimator`, core agri_fly::ImuGpsEstimatorParams;
# docs/estimator.md). Only `origin` is required; every other key falls back to the value shown.
# The IMU model follows the simulator's sensors file (imu.match_sensors) and the GPS noise defaults
# to its figures, so the filter is matched to the simulated IMU and GPS.

origin:                       # world (0,0,0): MUST equal the simulator's gps.origin
  latitude_deg: 37.7596
  longitude_deg: -121.9477
  altitude_m: 100.0

imu:
  # true: the filter's IMU model is the simulated IMU's, read from the node's ~sensors_config (the
  # simulator's sensors file, passed by vehicle.launch; default config/sensors.yaml) for whichever
  # preset it selects: per-sample white noise density * sqrt(rate), bias instability folded into the
  # bias random walk (docs/estimator.md). The figures below are then refused; set false to give them:
  match_sensors: true
  # rate_hz: 500.0                          # the rate the per-sample noise figures refer to
  # accel_noise_stddev_mps2: 0.038371       # white noise per sample (BMI088 at 500 Hz)
  # gyro_noise_stddev_radps: 0.0054627      # white noise per sample
  # accel_bias_random_walk_mps2_sqrts: 1.0e-4
  # gyro_bias_random_walk_radps_sqrts: 1.00937e-5
  # accel_bias_initial_stddev_mps2: 0.05    # prior on the turn-on bias
  # gyro_bias_initial_stddev_radps: 0.01745

initialisation:
  # Align from a still IMU window (roll/pitch from gravity, gyro bias from the mean rate) and the
  # fixes inside it (mean position); yaw comes from here because it is unobservable at rest.
  static_duration_s: 0.8                  # the demos take off at 1 s
  fix_count: 5
  static_accel_rms_mps2: 0.5              # "still": accel RMS deviation over the window below this
  static_gyro_rms_radps: 0.3              # ... and gyro RMS deviation below this
  static_speed_mps: 0.8                   # ... and the fixes' fitted speed below this (a cruising
                                          # multirotor's accelerometer reads as if at rest)
  static_timeout_s: 5.0                   # no still window by then: align from the latest fix anyway
  initial_position_m: [0.0, 0.0, 0.0]     # reported before the first fix
  initial_yaw_deg: 0.0
  initial_yaw_stddev_deg: 10.0
  initial_position_stddev_m: 3.0          # Agri-fly: initial std 3 m, 3 m/s, 10 deg (docs/references.md)
  initial_velocity_stddev_mps: 3.0
  initial_attitude_stddev_deg: 10.0
  static_velocity_stddev_mps: 0.02        # zero-velocity pseudo-measurement at alignment

gps:
  horizontal_stddev_m: 0.25               # used when a fix carries no covariance
  vertical_stddev_m: 0.25
  use_fix_stddev: true                    # trust NavSatFix position_covariance when it is known
  excess_correlation_time_s: 10.0         # variance above the open-sky figures is multipath, correlated over
                                          # this long: fused inflated so that it is not averaged away (0 = white)
  use_velocity: true                      # apply gps/velocity (TwistWithCovarianceStamped, ENU): halves
                                          # the position error (docs/estimator.md); the paper used position only
  velocity_stddev_mps: 0.1
  gate_sigma: 6.0                         # Mahalanobis gate (Agri-fly: 6-sigma)
  max_consecutive_rejections: 10          # then reset the position to the fix
  timeout_s: 0.5                          # no accepted fix for this long: degraded, coasting on the IMU
  late_tolerance_s: 0.1                   # fixes later than this behind the filter are dropped

health:
  diverged_position_stddev_m: 10.0        # position 1-sigma above this: diverged
  recovery_fix_count: 10                  # accepted fixes after a reset before ok again
  nan_degraded_s: 0.5                     # degraded for this long after a non-finite IMU sample

node:
  world_frame: world
  body_frame: base_link
  publish_tf: true
  status_rate_hz: 10.0                    # estimator/status on this grid of stamps and on every health change;
                                          # a multiple of timing.yaml mission_rate_hz (the mission waits for it)
  # quadcopter_sim publishes gps/fix (NO_FIX in outages) on every GPS tick: hold each IMU message
  # until the fix of the GPS tick before it is in, so arrival order across topics cannot matter.
  gps_every_tick: true
  gps_rate_hz: 10.0                       # GPS ticks at multiples of 1 / rate (sensors.yaml gps.rate_hz)
  hold_timeout_wall_s: 0.25               # wall-clock cap on that hold (a GPS that went silent)
