#pragma once
// Control allocation for N rotors: collective thrust and body torques -> per-rotor thrusts and
// speeds, with a saturation policy that gives up yaw first, then roll/pitch, then thrust.
#include <Eigen/Core>
#include <string>

#include "agri_fly/dynamics/airframe.h"

namespace agri_fly {

/// The result of one allocation.
struct MixerOutput {
  Eigen::VectorXd rotor_thrusts_N;     ///< per rotor, within each rotor's [k_f w_min^2, k_f w_max^2]
  Eigen::VectorXd rotor_speeds_radps;  ///< per rotor, sqrt(thrust / k_f) clamped to [min, max]
  double thrust_N = 0.0;               ///< collective thrust the rotor thrusts produce
  Eigen::Vector3d torque_body_Nm = Eigen::Vector3d::Zero();  ///< body torque they produce
  double yaw_scale = 1.0;         ///< fraction of the commanded yaw torque kept, in [0, 1]
  double roll_pitch_scale = 1.0;  ///< fraction of the commanded roll/pitch torque kept, in [0, 1]
  bool thrust_clamped = false;    ///< the commanded thrust alone was out of the rotors' reach
};

/// Allocation matrix A with [T, tau_x, tau_y, tau_z]^T = A f for per-rotor thrusts f, built from
/// the airframe in the dynamics' conventions: thrust along +z_body at the hub, reaction torque
/// -spin_direction * (k_q / k_f) * f about z_body. Unsaturated commands use the pseudo-inverse
/// (the minimum-norm thrusts for more than four rotors).
class Mixer {
 public:
  /// Throws std::invalid_argument with check()'s reason when the airframe cannot be mixed for.
  explicit Mixer(const AirframeParams& airframe);

  /// "" if a mixer can be built for the airframe, else the reason (no rotors, a non-positive
  /// thrust coefficient, rotors placed so that some wrench axis cannot be controlled).
  static std::string check(const AirframeParams& airframe);

  /// Rotor thrusts and speeds for a collective thrust [N] and body torque [N m]. When the exact
  /// allocation exceeds a rotor's range, yaw torque is scaled down first, then roll/pitch torque
  /// (keeping its direction), and only if the thrust alone is out of reach is the thrust clamped.
  MixerOutput mix(double thrust_N, const Eigen::Vector3d& torque_body_Nm) const;

  /// [T, tau_x, tau_y, tau_z] produced by per-rotor thrusts [N].
  Eigen::Vector4d wrenchFromThrusts(const Eigen::VectorXd& rotor_thrusts_N) const;
  /// Per-rotor thrusts [N] from speeds [rad/s]: k_f w^2.
  Eigen::VectorXd thrustsFromSpeeds(const Eigen::VectorXd& rotor_speeds_radps) const;

  int rotorCount() const { return static_cast<int>(allocation_.cols()); }
  /// 4 x N allocation matrix (rows: thrust, tau_x, tau_y, tau_z).
  const Eigen::Matrix<double, 4, Eigen::Dynamic>& allocation() const { return allocation_; }
  /// N x 4 right inverse of allocation().
  const Eigen::Matrix<double, Eigen::Dynamic, 4>& inverseAllocation() const { return inverse_; }
  const Eigen::VectorXd& minThrusts_N() const { return min_thrust_N_; }
  const Eigen::VectorXd& maxThrusts_N() const { return max_thrust_N_; }

 private:
  Eigen::Matrix<double, 4, Eigen::Dynamic> allocation_;
  Eigen::Matrix<double, Eigen::Dynamic, 4> inverse_;
  Eigen::VectorXd thrust_coefficients_;
  Eigen::VectorXd min_speed_radps_, max_speed_radps_;
  Eigen::VectorXd min_thrust_N_, max_thrust_N_;
};

}  // namespace agri_fly
