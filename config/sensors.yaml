# Sensor models of the simulated vehicle (quadcopter_sim) and the estimator's GPS origin.
# Noise values are per-sample standard deviations unless the name says otherwise.
imu:
  rate_hz: 500.0
  accel_noise_stddev_mps2: 0.2          # Agri-fly: accel 0.2 m/s^2 white (docs/references.md)
  gyro_noise_stddev_radps: 0.1          # Agri-fly: gyro 0.1 rad/s white
  accel_bias_initial_stddev_mps2: 0.05
  gyro_bias_initial_stddev_radps: 0.005
  accel_bias_random_walk_mps2_sqrts: 0.002
  gyro_bias_random_walk_radps_sqrts: 0.0002
gps:
  rate_hz: 10.0
  origin: {latitude_deg: 37.7596, longitude_deg: -121.9477, altitude_m: 100.0}   # world (0, 0, 0)
  horizontal_noise_stddev_m: 0.25       # Agri-fly: GPS noise 0.25 m
  vertical_noise_stddev_m: 0.25
  velocity_noise_stddev_mps: 0.1
  dropout_probability_per_s: 0.0        # random outages start at this rate
  dropout_mean_duration_s: 2.0
  dropouts: []                          # scheduled: [{start_s: 10, end_s: 13}]
  jumps: []                             # scheduled outliers: [{start_s: 5, end_s: 5.5, offset_m: [20, 0, 0]}]
