#include "agri_fly/control/mixer.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace agri_fly {
namespace {

Eigen::Matrix<double, 4, Eigen::Dynamic> buildAllocation(const AirframeParams& airframe) {
  const int n = static_cast<int>(airframe.rotors.size());
  Eigen::Matrix<double, 4, Eigen::Dynamic> a(4, n);
  for (int i = 0; i < n; ++i) {
    const RotorParams& r = airframe.rotors[i];
    // r x (0, 0, f): (y f, -x f, 0); the hub height does not matter for a thrust along z_body.
    const double torque_per_thrust_m = r.thrust_coefficient > 0.0 ? r.torque_coefficient / r.thrust_coefficient : 0.0;
    a(0, i) = 1.0;
    a(1, i) = r.position_m.y();
    a(2, i) = -r.position_m.x();
    a(3, i) = -static_cast<double>(r.spin_direction) * torque_per_thrust_m;
  }
  return a;
}

// Largest s in [0, 1] with lo <= base + s * step <= hi, given that base itself is (nearly)
// within bounds. Each rotor bounds s on one side; the tightest bound wins.
double largestFeasibleScale(const Eigen::VectorXd& base, const Eigen::VectorXd& step, const Eigen::VectorXd& lo,
                            const Eigen::VectorXd& hi) {
  double s = 1.0;
  for (int i = 0; i < base.size(); ++i) {
    if (step[i] > 0.0) {
      s = std::min(s, (hi[i] - base[i]) / step[i]);
    } else if (step[i] < 0.0) {
      s = std::min(s, (lo[i] - base[i]) / step[i]);
    }
  }
  return std::clamp(s, 0.0, 1.0);
}

bool withinBounds(const Eigen::VectorXd& f, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, double tol) {
  for (int i = 0; i < f.size(); ++i)
    if (f[i] < lo[i] - tol || f[i] > hi[i] + tol) return false;
  return true;
}

}  // namespace

std::string Mixer::check(const AirframeParams& airframe) {
  if (airframe.rotors.empty()) return "airframe has no rotors";
  for (std::size_t i = 0; i < airframe.rotors.size(); ++i) {
    const RotorParams& r = airframe.rotors[i];
    const std::string who = "rotor " + std::to_string(i) + " (" + r.name + "): ";
    if (!(r.thrust_coefficient > 0.0) || !std::isfinite(r.thrust_coefficient))
      return who + "thrust coefficient must be positive";
    if (!(r.torque_coefficient >= 0.0) || !std::isfinite(r.torque_coefficient))
      return who + "torque coefficient must be non-negative";
    if (!(r.min_speed_radps >= 0.0) || !(r.max_speed_radps > r.min_speed_radps) || !std::isfinite(r.max_speed_radps))
      return who + "needs 0 <= min speed < max speed";
    if (!r.position_m.allFinite()) return who + "position is not finite";
    if (r.spin_direction != 1 && r.spin_direction != -1) return who + "spin direction must be +1 or -1";
  }
  const auto a = buildAllocation(airframe);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
  const auto& sv = svd.singularValues();
  if (sv.size() < 4 || sv(3) <= 1e-9 * std::max(1.0, sv(0)))
    return "rotor layout cannot produce every combination of thrust and roll, pitch and yaw torque";
  return "";
}

Mixer::Mixer(const AirframeParams& airframe) {
  const std::string reason = check(airframe);
  if (!reason.empty()) throw std::invalid_argument("Mixer: " + reason);
  allocation_ = buildAllocation(airframe);
  const Eigen::Matrix4d gram = allocation_ * allocation_.transpose();
  inverse_ = allocation_.transpose() * gram.inverse();
  const int n = rotorCount();
  thrust_coefficients_.resize(n);
  min_speed_radps_.resize(n);
  max_speed_radps_.resize(n);
  for (int i = 0; i < n; ++i) {
    thrust_coefficients_[i] = airframe.rotors[i].thrust_coefficient;
    min_speed_radps_[i] = airframe.rotors[i].min_speed_radps;
    max_speed_radps_[i] = airframe.rotors[i].max_speed_radps;
  }
  min_thrust_N_ = thrust_coefficients_.cwiseProduct(min_speed_radps_.cwiseAbs2());
  max_thrust_N_ = thrust_coefficients_.cwiseProduct(max_speed_radps_.cwiseAbs2());
}

MixerOutput Mixer::mix(double thrust_N, const Eigen::Vector3d& torque_body_Nm) const {
  MixerOutput out;
  const Eigen::VectorXd& lo = min_thrust_N_;
  const Eigen::VectorXd& hi = max_thrust_N_;
  // Tolerance well below a rotor's thrust resolution but above rounding in the inverse.
  const double tol = 1e-9 * std::max(1.0, hi.maxCoeff());
  if (!std::isfinite(thrust_N)) thrust_N = 0.0;
  Eigen::Vector3d torque = torque_body_Nm.allFinite() ? torque_body_Nm : Eigen::Vector3d::Zero();

  const Eigen::VectorXd per_thrust = inverse_.col(0);
  Eigen::VectorXd f_thrust = per_thrust * thrust_N;
  const Eigen::VectorXd f_roll_pitch = inverse_.col(1) * torque.x() + inverse_.col(2) * torque.y();
  const Eigen::VectorXd f_yaw = inverse_.col(3) * torque.z();

  Eigen::VectorXd f = f_thrust + f_roll_pitch + f_yaw;
  if (!withinBounds(f, lo, hi, tol)) {
    // Thrust first: the range of T for which T * per_thrust fits every rotor.
    if (!withinBounds(f_thrust, lo, hi, tol)) {
      double t_min = -std::numeric_limits<double>::infinity(), t_max = std::numeric_limits<double>::infinity();
      for (int i = 0; i < per_thrust.size(); ++i) {
        if (per_thrust[i] > 0.0) {
          t_min = std::max(t_min, lo[i] / per_thrust[i]);
          t_max = std::min(t_max, hi[i] / per_thrust[i]);
        } else if (per_thrust[i] < 0.0) {
          t_min = std::max(t_min, hi[i] / per_thrust[i]);
          t_max = std::min(t_max, lo[i] / per_thrust[i]);
        }
      }
      thrust_N = t_min <= t_max ? std::clamp(thrust_N, t_min, t_max) : 0.5 * (t_min + t_max);
      f_thrust = per_thrust * thrust_N;
      out.thrust_clamped = true;
    }
    const Eigen::VectorXd f_no_yaw = f_thrust + f_roll_pitch;
    if (withinBounds(f_no_yaw, lo, hi, tol)) {
      out.yaw_scale = largestFeasibleScale(f_no_yaw, f_yaw, lo, hi);
      f = f_no_yaw + out.yaw_scale * f_yaw;
    } else {
      out.yaw_scale = 0.0;
      out.roll_pitch_scale = largestFeasibleScale(f_thrust, f_roll_pitch, lo, hi);
      f = f_thrust + out.roll_pitch_scale * f_roll_pitch;
    }
  }
  out.rotor_thrusts_N = f.cwiseMax(lo).cwiseMin(hi);
  out.rotor_speeds_radps = out.rotor_thrusts_N.cwiseQuotient(thrust_coefficients_).cwiseSqrt();
  out.rotor_speeds_radps = out.rotor_speeds_radps.cwiseMax(min_speed_radps_).cwiseMin(max_speed_radps_);
  const Eigen::Vector4d achieved = wrenchFromThrusts(out.rotor_thrusts_N);
  out.thrust_N = achieved[0];
  out.torque_body_Nm = achieved.tail<3>();
  return out;
}

Eigen::Vector4d Mixer::wrenchFromThrusts(const Eigen::VectorXd& rotor_thrusts_N) const {
  return allocation_ * rotor_thrusts_N;
}

Eigen::VectorXd Mixer::thrustsFromSpeeds(const Eigen::VectorXd& rotor_speeds_radps) const {
  return thrust_coefficients_.cwiseProduct(rotor_speeds_radps.cwiseAbs2());
}

}  // namespace agri_fly
