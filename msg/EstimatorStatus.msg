# Health and diagnostics of the IMU/GPS state estimator (node state_estimator, docs/estimator.md).
# Published at node.status_rate_hz and on every change of status; header.stamp is the IMU stamp.
uint8 STATUS_INITIALISING=0   # aligning: odometry is a best guess with a large covariance
uint8 STATUS_OK=1
uint8 STATUS_DEGRADED=2       # coasting on the IMU (GPS dropout), fixes being rejected, or NaN samples
uint8 STATUS_DIVERGED=3       # too uncertain, or restarted after repeated rejections / non-finite state

Header header
uint8 status
string status_name            # initialising, ok, degraded, diverged
string reason                 # why the status is not ok ("" when ok)

geometry_msgs/Vector3 position_innovation_m    # last GPS fix minus the predicted position (world ENU)
float64 position_nis                            # its normalised innovation squared (chi-square, 3 dof)
geometry_msgs/Vector3 velocity_innovation_mps   # last GPS velocity minus the prediction (world ENU)
float64 velocity_nis
float64 gate_nis                                # measurements with NIS above this are rejected
float64 time_since_fix_s                        # since the last accepted fix

geometry_msgs/Vector3 position_stddev_m         # world axes
geometry_msgs/Vector3 velocity_stddev_mps       # world axes
geometry_msgs/Vector3 attitude_stddev_rad       # body axes (roll, pitch, yaw-ish)
geometry_msgs/Vector3 accel_bias_mps2           # estimated, body frame
geometry_msgs/Vector3 gyro_bias_radps           # estimated, body frame

uint32 consecutive_rejections
uint64 imu_count
uint64 imu_nan_count              # non-finite IMU samples (replaced by the previous sample)
uint64 imu_out_of_order_count     # IMU samples not newer than the filter (ignored)
uint64 gps_count                  # usable fixes received
uint64 gps_no_fix_count           # NavSatFix messages with status NO_FIX
uint64 gps_nan_count              # non-finite fixes (dropped)
uint64 gps_accepted_count
uint64 gps_rejected_count         # by the Mahalanobis gate
uint64 gps_late_count             # arrived after the filter had passed their stamp
uint64 imu_released_without_fix_count  # IMU processed before the due fix arrived (hold timed out)
uint64 velocity_accepted_count
uint64 velocity_rejected_count
uint64 velocity_nan_count
uint64 reset_count                # position resets after repeated rejections
uint64 divergence_count           # entries into the diverged status
