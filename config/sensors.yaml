# Sensor models of the simulated vehicle (quadcopter_sim) and the estimator's GPS origin.
# GPS noise values are per-fix standard deviations; IMU noise is given as densities.
imu:
  preset: bmi088                        # a section of imu_presets; keys given here override it
  rate_hz: 500.0                        # output rate: per-sample white noise = density * sqrt(rate_hz)

# IMU parts. Noise in continuous-time units (datasheet / Allan deviation): white noise density,
# turn-on bias (drawn once), bias random walk, bias instability (a first-order Gauss-Markov
# process with steady-state std B and correlation time tau). Sources: docs/vehicle.md.
imu_presets:
  bmi088:                               # Bosch BMI088 (BST-BMI088-DS001), typical values
    accel_noise_density_mps2_sqrthz: 1.716e-3    # 175 ug/sqrt(Hz)
    gyro_noise_density_radps_sqrthz: 2.443e-4    # 0.014 deg/s/sqrt(Hz)
    accel_bias_initial_stddev_mps2: 0.05         # assumed after the flight controller's level calibration
    gyro_bias_initial_stddev_radps: 0.01745      # 1 deg/s zero-rate offset
    accel_bias_random_walk_mps2_sqrts: 1.0e-4    # assumed (not on the datasheet)
    gyro_bias_random_walk_radps_sqrts: 1.0e-5    # assumed: the gyro TCO over ~1 K of warming in 10 min
    accel_bias_instability_mps2: 0.0             # not on the datasheet: left out
    gyro_bias_instability_radps: 9.70e-6         # bias stability 2 deg/h
    bias_instability_time_s: 100.0               # assumed
  icm42688p:                            # TDK InvenSense ICM-42688-P (DS-000347), low-noise mode
    accel_noise_density_mps2_sqrthz: 6.86e-4     # 70 ug/sqrt(Hz)
    gyro_noise_density_radps_sqrthz: 4.89e-5     # 2.8 mdps/sqrt(Hz)
    accel_bias_initial_stddev_mps2: 0.05         # assumed after level calibration
    gyro_bias_initial_stddev_radps: 0.00873      # 0.5 deg/s zero-rate offset
    accel_bias_random_walk_mps2_sqrts: 1.0e-4    # assumed, as bmi088
    gyro_bias_random_walk_radps_sqrts: 1.0e-5    # assumed, as bmi088
    accel_bias_instability_mps2: 0.0             # not on the datasheet
    gyro_bias_instability_radps: 0.0             # not on the datasheet
    bias_instability_time_s: 100.0
  degraded:                             # the former default (Agri-fly: accel 0.2 m/s^2, gyro 0.1 rad/s
                                        # white per 500 Hz sample; docs/references.md), as densities
    accel_noise_density_mps2_sqrthz: 8.944e-3    # 0.2 / sqrt(500)
    gyro_noise_density_radps_sqrthz: 4.472e-3    # 0.1 / sqrt(500)
    accel_bias_initial_stddev_mps2: 0.05
    gyro_bias_initial_stddev_radps: 0.005
    accel_bias_random_walk_mps2_sqrts: 0.002
    gyro_bias_random_walk_radps_sqrts: 0.0002
    accel_bias_instability_mps2: 0.0
    gyro_bias_instability_radps: 0.0
    bias_instability_time_s: 100.0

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
  canopy:                               # satellites hidden by the scene (docs/sensors.md); canopy_gps:=true
    enabled: false
    elevation_mask_deg: 15.0
    rings: 3                            # sky grid: 3 rings x 4 azimuths = 12 satellites above the mask
    satellites_per_ring: 4
    min_satellites: 4                   # fewer in view: no fix
    antenna_height_m: 0.05
    max_ray_m: 80.0
    multipath_stddev_m: 1.5             # per axis at full obstruction (assumed)
    multipath_time_s: 10.0
