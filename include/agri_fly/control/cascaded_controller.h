#pragma once
// Cascaded multirotor controller: position/velocity PD with trajectory feedforward -> collective
// thrust and attitude; attitude (tilt before yaw) -> body rates with jerk feedforward; rate loop
// -> torques; mixer -> rotor speeds. Gains follow the Agri-fly / Mueller lab cascade (docs/references.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/control/mixer.h"
#include "agri_fly/dynamics/airframe.h"

namespace agri_fly {

class YamlReader;

struct ControllerParams {
  // Position loop: a_cmd = a_ref + 2 zeta wn (v_ref - v) + wn^2 (p_ref - p).
  double position_natural_frequency_radps = 2.0;
  double position_damping_ratio = 0.7;
  /// Upper bound on |a_cmd - g| [m/s^2]; horizontal acceleration is given up first.
  double max_proper_acceleration_mps2 = 20.0;
  /// Lower bound on the vertical proper acceleration, as a fraction of gravity: never command
  /// less upward push than this, so the thrust direction stays well above the horizon.
  double min_vertical_acceleration_g = 0.5;
  /// Add the airframe's linear drag (c v / m) to the command, since the PD has no integrator.
  bool drag_compensation = true;

  // Attitude loop: desired rate = attitude error / time constant (+ feedforward).
  double attitude_time_constant_xy_s = 0.08;
  double attitude_time_constant_z_s = 0.40;
  /// Turn the trajectory's jerk and yaw rate into body-rate feedforward (differential flatness).
  bool rate_feedforward = true;
  /// Bound on the norm of the desired body rates [rad/s].
  double max_body_rate_radps = 20.0;

  // Rate loop: torque = J (w_des - w) / tau + w x J w.
  double rate_time_constant_xy_s = 0.04;
  double rate_time_constant_z_s = 0.20;

  double gravity_mps2 = kGravity;

  // Disarm after landing: once the trajectory has ended at ground level and the vehicle has sat
  // there still for landed_hold_s, the motors idle until a newer trajectory starts.
  bool disarm_after_landing = true;
  double ground_height_m = 0.0;             ///< world z of the ground; base_link rests landing_gear_height above it
  double landed_height_tolerance_m = 0.05;  ///< how far above the resting height still counts as landed
  double landed_speed_tolerance_mps = 0.1;
  double landed_hold_s = 0.5;

  /// "" if usable, else the reason, naming the YAML key at fault.
  std::string validate() const;
};

/// Reads ControllerParams from a controller.yaml. The gains (position.*, attitude.*, rate.*) are
/// required; the rest fall back to the defaults above. Throws ConfigError naming the file and key
/// for a missing or non-numeric gain and for values validate() rejects.
ControllerParams loadControllerParams(const YamlReader& reader);

/// Everything one control tick computed (for logs, diagnostics and tests).
struct ControlOutput {
  bool armed = false;                  ///< false: motors idle at their minimum speed
  TrajectoryPoint reference;           ///< the trajectory at this tick (yaw resolved)
  Eigen::Vector3d commanded_acceleration_mps2 = Eigen::Vector3d::Zero();  ///< world, after clamping
  Eigen::Vector3d proper_acceleration_mps2 = Eigen::Vector3d::Zero();     ///< a_cmd - g (world)
  bool acceleration_clamped = false;
  double collective_thrust_N = 0.0;    ///< requested from the mixer
  Eigen::Quaterniond desired_attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d desired_body_rates_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_body_Nm = Eigen::Vector3d::Zero();  ///< requested from the mixer
  MixerOutput mixer;                   ///< rotor speeds to command (minimum speeds when idle)
};

/// Output of the position loop.
struct ThrustCommand {
  Eigen::Vector3d commanded_acceleration_mps2 = Eigen::Vector3d::Zero();  ///< world
  Eigen::Vector3d proper_acceleration_mps2 = Eigen::Vector3d::Zero();     ///< world, a_cmd - g
  bool clamped = false;
};

class CascadedController {
 public:
  /// Throws std::invalid_argument when params or airframe are unusable.
  CascadedController(const ControllerParams& params, const AirframeParams& airframe);
  ~CascadedController();

  /// Queues a trajectory: it replaces the current one from its start time on (a queued one that
  /// would start later is dropped). Returns "" or the reason it was rejected (then nothing changes).
  std::string setTrajectory(const PolynomialTrajectory& trajectory);

  /// One control tick at simulated time t_s [s]. `state` is the estimate with its
  /// angular_velocity_radps taken from the gyro. Arms when a trajectory's start time is reached;
  /// idles (minimum rotor speeds) before that and after landing.
  ControlOutput update(double t_s, const RigidBodyState& state);

  // The stages of the cascade, exposed so that each can be checked on its own.
  /// Commanded and proper acceleration [m/s^2] for a reference and a state, clamped.
  ThrustCommand positionLoop(const TrajectoryPoint& reference, const RigidBodyState& state) const;
  /// Desired attitude for a thrust direction (world, need not be unit) and yaw [rad].
  static Eigen::Quaterniond attitudeFromThrust(const Eigen::Vector3d& thrust_direction_world, double yaw_rad);
  /// Body rates [rad/s] that take `attitude` to `desired`, tilt with the xy time constant and
  /// the remaining yaw with the z time constant, plus feedforward rates given in the desired frame.
  Eigen::Vector3d attitudeLoop(const Eigen::Quaterniond& attitude, const Eigen::Quaterniond& desired,
                               const Eigen::Vector3d& feedforward_rates_desired_radps) const;
  /// Body rates of the desired frame [rad/s, desired frame] implied by the reference jerk [m/s^3]
  /// and yaw rate [rad/s] for proper acceleration f [m/s^2] (differential flatness).
  static Eigen::Vector3d feedforwardRates(const Eigen::Quaterniond& desired, const Eigen::Vector3d& proper_acceleration_mps2,
                                          const Eigen::Vector3d& jerk_mps3, double yaw_rate_radps);
  /// Body torque [N m] for desired and measured body rates [rad/s].
  Eigen::Vector3d rateLoop(const Eigen::Vector3d& desired_rates_radps, const Eigen::Vector3d& rates_radps) const;

  /// Minimum rotor speeds [rad/s] (motors idle).
  Eigen::VectorXd idleRotorSpeeds() const;
  bool armed() const { return armed_; }
  /// True once the vehicle has landed at the end of its trajectory and the motors idle.
  bool landed() const { return landed_; }
  /// The trajectory in use at the last update (empty before one started).
  const PolynomialTrajectory& activeTrajectory() const { return active_; }
  const ControllerParams& params() const { return params_; }
  const AirframeParams& airframe() const { return airframe_; }
  const Mixer& mixer() const { return mixer_; }

 private:
  void promoteTrajectory(double t_s, const RigidBodyState& state);
  bool updateLanded(double t_s, const TrajectoryPoint& reference, const RigidBodyState& state);

  ControllerParams params_;
  AirframeParams airframe_;
  Mixer mixer_;
  PolynomialTrajectory active_;
  std::vector<PolynomialTrajectory> pending_;  ///< queued, in start-time order
  double held_yaw_rad_ = 0.0;  ///< used where the active trajectory has no yaw coefficients
  bool armed_ = false;
  bool landed_ = false;        ///< disarmed after landing, until the next trajectory starts
  double landed_since_s_ = -1.0;
};

/// Whether the segment of `trajectory` in use at t_s carries yaw coefficients.
bool trajectoryHasYawAt(const PolynomialTrajectory& trajectory, double t_s);

}  // namespace agri_fly
