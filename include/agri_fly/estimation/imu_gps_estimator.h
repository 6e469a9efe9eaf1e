#pragma once
// The IMU/GPS state estimator: the error-state filter plus everything a vehicle needs around it —
// alignment from a static IMU period and the first fixes, stamp-ordered processing of IMU and GPS,
// a Mahalanobis gate with a reset after repeated rejections, NaN rejection, dropout coasting and
// health reporting. ROS-free: time is the measurements' stamps.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "agri_fly/common/estimator_health.h"
#include "agri_fly/common/geodetic.h"
#include "agri_fly/estimation/error_state_filter.h"
#include "agri_fly/sensors/gps_model.h"
#include "agri_fly/sensors/imu_model.h"

namespace agri_fly {

struct ImuGpsEstimatorParams {
  ErrorStateFilterParams filter;
  /// Geodetic point of world (0,0,0); must equal the simulator's gps.origin.
  GeodeticPoint origin{37.7596, -121.9477, 100.0};

  // --- initialisation ---
  double static_duration_s = 0.8;        ///< length of the still IMU window used for alignment (take-off is at 1 s)
  int init_fix_count = 5;                ///< fixes (within that window) averaged for the start position
  double static_accel_rms_mps2 = 0.5;    ///< window counts as still if the accel RMS deviation is below this
  double static_gyro_rms_radps = 0.3;    ///< ... and the gyro RMS deviation is below this
  /// ... and the least-squares velocity through the window's fixes is below this. A multirotor's
  /// accelerometer reads almost the same while it cruises as at rest (its thrust tilts with it),
  /// so only the GPS can tell a steady flight from standing still.
  double static_speed_mps = 0.8;
  /// With fixes but no still window for this long after the first IMU sample, align anyway from
  /// the latest fix and the mean accelerometer direction, with the initial_* standard deviations.
  double static_timeout_s = 5.0;
  Eigen::Vector3d initial_position_m = Eigen::Vector3d::Zero();  ///< reported before the first fix
  double initial_yaw_rad = 0.0;          ///< yaw is unobservable at rest: it comes from config
  double initial_yaw_stddev_rad = 0.17453292519943295;   ///< 10 deg
  double initial_position_stddev_m = 3.0;     ///< before alignment, on a moving start and on resets
  double initial_velocity_stddev_mps = 3.0;
  double initial_attitude_stddev_rad = 0.17453292519943295;  ///< tilt prior before the gravity alignment
  double accel_bias_initial_stddev_mps2 = 0.05;     ///< prior on the turn-on bias (matched: ImuParams())
  double gyro_bias_initial_stddev_radps = 0.017450; ///< [rad/s]
  double static_velocity_stddev_mps = 0.02;  ///< zero-velocity pseudo-measurement at alignment

  // --- GPS ---
  double gps_horizontal_stddev_m = 0.25;  ///< used when a fix carries no usable standard deviation
  double gps_vertical_stddev_m = 0.25;
  bool use_fix_stddev = true;             ///< trust the receiver's reported standard deviations
  /// A fix's variance above the open-sky figures (gps_horizontal/vertical_stddev_m) is taken for
  /// multipath, an error correlated over this time (first-order Gauss-Markov) [s]: that part is
  /// fused inflated by (1 + phi) / (1 - phi), phi = exp(-dt / tau) with dt the time since the
  /// previous fix, the ratio of the variance of a long mean of such errors to that of white ones.
  /// Fused as white, the filter averages a bias that does not average out and grows overconfident
  /// (position NEES 129 down a walnut row under the canopy). 0 = every fix white.
  double gps_excess_correlation_time_s = 10.0;
  bool use_gps_velocity = false;          ///< apply GPS velocity (the paper did not; config/estimator.yaml does)
  double gps_velocity_stddev_mps = 0.1;   ///< used when a velocity carries no usable stddev
  double gate_sigma = 6.0;                ///< reject when the Mahalanobis distance exceeds this
  int max_consecutive_rejections = 10;    ///< then trust the GPS again: reset position to the fix (velocity: its covariance)
  double gps_timeout_s = 0.5;             ///< no accepted fix for this long: degraded (coasting)
  double late_measurement_tolerance_s = 0.1;  ///< later than this behind the filter: dropped

  // --- health ---
  double diverged_position_stddev_m = 10.0;  ///< larger position uncertainty is reported as diverged
  int recovery_fix_count = 10;               ///< accepted fixes after a reset before "ok" again
  double nan_degraded_s = 0.5;               ///< degraded for this long after a NaN sample

  /// "" if usable, else the reason (naming the field).
  std::string validate() const;
};

/// Counters and the latest innovations, for diagnostics and tests.
struct EstimatorDiagnostics {
  EstimatorHealth health = EstimatorHealth::kInitialising;
  std::string reason;  ///< why the health is not ok ("" when ok)
  std::uint64_t imu_count = 0;
  std::uint64_t imu_nan_count = 0;           ///< non-finite IMU samples (replaced by the previous one)
  std::uint64_t imu_out_of_order_count = 0;  ///< samples not newer than the filter (ignored)
  std::uint64_t gps_count = 0;               ///< fixes received (finite ones)
  std::uint64_t gps_nan_count = 0;           ///< non-finite fixes (dropped)
  std::uint64_t gps_accepted_count = 0;
  std::uint64_t gps_rejected_count = 0;      ///< rejected by the gate
  std::uint64_t gps_late_count = 0;          ///< arrived after the filter passed their stamp
  std::uint64_t velocity_accepted_count = 0;
  std::uint64_t velocity_rejected_count = 0;
  std::uint64_t velocity_nan_count = 0;
  std::uint64_t reset_count = 0;             ///< position resets after repeated rejections
  std::uint64_t velocity_reset_count = 0;    ///< velocity covariance resets after repeated velocity rejections
  std::uint64_t divergence_count = 0;        ///< times the filter became non-finite or too uncertain
  int consecutive_rejections = 0;
  int consecutive_velocity_rejections = 0;
  Eigen::Vector3d last_position_innovation_m = Eigen::Vector3d::Zero();
  double last_position_nis = 0.0;
  Eigen::Vector3d last_velocity_innovation_mps = Eigen::Vector3d::Zero();
  double last_velocity_nis = 0.0;
  double last_accepted_fix_s = -1.0;          ///< stamp of the last accepted fix (-1: none yet)
};

/// The estimate at one IMU stamp.
struct StateEstimate {
  double stamp_s = 0.0;
  NavState state;
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  ///< bias-corrected gyro, body
  ErrorStateCovariance covariance = ErrorStateCovariance::Identity();  ///< dp dv dtheta(body) dba dbg
  EstimatorHealth health = EstimatorHealth::kInitialising;
};

class ImuGpsEstimator {
 public:
  explicit ImuGpsEstimator(const ImuGpsEstimatorParams& params);

  /// Processes everything buffered with a stamp before the sample's, then propagates to the
  /// sample's stamp. Always returns the estimate at sample.stamp_s (while initialising: the best
  /// guess with a large covariance), so a lockstep consumer gets one answer per IMU sample.
  StateEstimate addImu(const ImuSample& sample);
  /// Buffers a fix; it is applied in stamp order, after the IMU sample of the same stamp.
  void addGpsFix(const GpsFix& fix);
  /// Buffers a world-frame velocity [m/s] (stddev <= 0: use the configured one); ignored unless
  /// params.use_gps_velocity.
  void addGpsVelocity(double stamp_s, const Eigen::Vector3d& velocity_enu_mps, double stddev_mps);

  /// Starts the filter from a given state and covariance at stamp_s, skipping alignment (tests,
  /// warm restarts). The next IMU sample must be newer than stamp_s.
  void initialize(double stamp_s, const NavState& state, const ErrorStateCovariance& covariance);

  bool initialised() const { return initialised_; }
  const EstimatorDiagnostics& diagnostics() const { return diagnostics_; }
  const ErrorStateFilter& filter() const { return filter_; }
  const LocalTangentPlane& tangentPlane() const { return plane_; }
  const ImuGpsEstimatorParams& params() const { return params_; }

  /// Pose covariance in the REP 103 order (x, y, z, rotation about world x, y, z) [m^2, rad^2].
  static Eigen::Matrix<double, 6, 6> poseCovarianceWorld(const StateEstimate& estimate);
  /// Twist covariance in the body frame (vx, vy, vz, wx, wy, wz) [m^2/s^2, rad^2/s^2]; the gyro
  /// term adds the per-sample gyro noise to the bias uncertainty.
  Eigen::Matrix<double, 6, 6> twistCovarianceBody(const StateEstimate& estimate) const;

 private:
  struct Pending {
    double stamp_s = 0.0;
    bool is_velocity = false;
    Eigen::Vector3d value = Eigen::Vector3d::Zero();  ///< ENU position [m] or velocity [m/s]
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  };

  void enqueue(const Pending& measurement);
  void apply(const Pending& measurement);
  void applyPosition(const Pending& measurement);
  void applyVelocity(const Pending& measurement);
  void propagateTo(double stamp_s, const Eigen::Vector3d& specific_force, const Eigen::Vector3d& angular_velocity);
  void tryAlign();
  void alignStatic();
  void alignMoving();
  void updateHealth();
  StateEstimate currentEstimate(double stamp_s) const;
  NavState guessBeforeAlignment() const;
  void warmRestart();

  ImuGpsEstimatorParams params_;
  LocalTangentPlane plane_;
  ErrorStateFilter filter_;
  EstimatorDiagnostics diagnostics_;
  bool initialised_ = false;
  bool have_sample_ = false;
  double time_s_ = 0.0;  ///< stamp the filter state refers to
  ImuSample last_sample_;
  std::vector<Pending> queue_;  ///< sorted by stamp, stable for equal stamps
  std::deque<ImuSample> window_;  ///< recent IMU samples, for alignment
  struct StampedPosition {
    double stamp_s;
    Eigen::Vector3d position_m;
    Eigen::Matrix3d covariance;
  };
  std::deque<StampedPosition> init_fixes_;
  double first_imu_s_ = -1.0;
  double last_fix_stamp_s_ = -1.0;  ///< stamp of the last finite fix received (-1: none yet)
  double last_nan_s_ = -1e9;
  int recovery_remaining_ = 0;
  NavState last_finite_state_;  ///< for a warm restart when the filter becomes non-finite
};

}  // namespace agri_fly
