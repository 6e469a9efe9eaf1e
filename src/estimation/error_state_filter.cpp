#include "agri_fly/estimation/error_state_filter.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/common/rotation.h"

namespace agri_fly {

namespace {
bool nonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }
}  // namespace

std::string ErrorStateFilterParams::validate() const {
  if (!(std::isfinite(imu_rate_hz) && imu_rate_hz > 0.0)) return "imu_rate_hz must be finite and > 0";
  if (!nonNegativeFinite(accel_noise_stddev_mps2)) return "accel_noise_stddev_mps2 must be finite and >= 0";
  if (!nonNegativeFinite(gyro_noise_stddev_radps)) return "gyro_noise_stddev_radps must be finite and >= 0";
  if (!nonNegativeFinite(accel_bias_random_walk_mps2_sqrts))
    return "accel_bias_random_walk_mps2_sqrts must be finite and >= 0";
  if (!nonNegativeFinite(gyro_bias_random_walk_radps_sqrts))
    return "gyro_bias_random_walk_radps_sqrts must be finite and >= 0";
  return "";
}

Eigen::Quaterniond quaternionExp(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  const Eigen::Vector3d axis = v / angle;
  const double s = std::sin(0.5 * angle);
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * axis.x(), s * axis.y(), s * axis.z());
}

Eigen::Vector3d attitudeError(const Eigen::Quaterniond& estimate, const Eigen::Quaterniond& truth) {
  Eigen::Quaterniond d = estimate.conjugate() * truth;
  if (d.w() < 0.0) d.coeffs() = -d.coeffs();  // shortest rotation
  const Eigen::Vector3d xyz = d.vec();
  const double s = xyz.norm();
  if (s < 1e-12) return 2.0 * xyz;
  return 2.0 * std::atan2(s, d.w()) * xyz / s;
}

ErrorStateFilter::ErrorStateFilter(const ErrorStateFilterParams& params) : params_(params) {}

void ErrorStateFilter::reset(const NavState& state, const ErrorStateCovariance& covariance) {
  state_ = state;
  state_.attitude.normalize();
  covariance_ = 0.5 * (covariance + covariance.transpose());
}

void ErrorStateFilter::predict(const Eigen::Vector3d& f_prev, const Eigen::Vector3d& w_prev, const Eigen::Vector3d& f,
                               const Eigen::Vector3d& w, double dt) {
  const Eigen::Vector3d f_mean = 0.5 * (f_prev + f) - state_.accel_bias_mps2;
  const Eigen::Vector3d w_mean = 0.5 * (w_prev + w) - state_.gyro_bias_radps;
  const Eigen::Vector3d rotation = w_mean * dt;
  const Eigen::Quaterniond step = quaternionExp(rotation);
  // Midpoint attitude for the acceleration: the specific force is spread over the step.
  const Eigen::Matrix3d r_mid = (state_.attitude * quaternionExp(0.5 * rotation)).toRotationMatrix();
  const Eigen::Vector3d accel = r_mid * f_mean + Eigen::Vector3d(0.0, 0.0, -kGravity);

  state_.position_m += state_.velocity_mps * dt + 0.5 * accel * dt * dt;
  state_.velocity_mps += accel * dt;
  state_.attitude = (state_.attitude * step).normalized();

  // Error-state transition, exploiting its sparsity: only these blocks differ from identity/zero.
  const Eigen::Matrix3d f_vtheta = -r_mid * skew(f_mean) * dt;  // dv <- dtheta
  const Eigen::Matrix3d f_vba = -r_mid * dt;                     // dv <- dba
  const Eigen::Matrix3d f_thth = step.toRotationMatrix().transpose();  // dtheta <- dtheta: Exp(-w dt)
  // dp <- dv = I dt; dtheta <- dbg = -I dt.
  ErrorStateCovariance& p = covariance_;
  // A = F P, row-block by row-block (rows of F that are not identity).
  Eigen::Matrix<double, 3, kErrorStateDim> a_pos = p.middleRows<3>(kErrPos) + dt * p.middleRows<3>(kErrVel);
  Eigen::Matrix<double, 3, kErrorStateDim> a_vel = p.middleRows<3>(kErrVel) +
                                                      f_vtheta * p.middleRows<3>(kErrAtt) +
                                                      f_vba * p.middleRows<3>(kErrAccelBias);
  Eigen::Matrix<double, 3, kErrorStateDim> a_att = f_thth * p.middleRows<3>(kErrAtt) - dt * p.middleRows<3>(kErrGyroBias);
  p.middleRows<3>(kErrPos) = a_pos;
  p.middleRows<3>(kErrVel) = a_vel;
  p.middleRows<3>(kErrAtt) = a_att;
  // P' = A F^T: the same column operations.
  Eigen::Matrix<double, kErrorStateDim, 3> c_pos = p.middleCols<3>(kErrPos) + dt * p.middleCols<3>(kErrVel);
  Eigen::Matrix<double, kErrorStateDim, 3> c_vel = p.middleCols<3>(kErrVel) +
                                                      p.middleCols<3>(kErrAtt) * f_vtheta.transpose() +
                                                      p.middleCols<3>(kErrAccelBias) * f_vba.transpose();
  Eigen::Matrix<double, kErrorStateDim, 3> c_att =
      p.middleCols<3>(kErrAtt) * f_thth.transpose() - dt * p.middleCols<3>(kErrGyroBias);
  p.middleCols<3>(kErrPos) = c_pos;
  p.middleCols<3>(kErrVel) = c_vel;
  p.middleCols<3>(kErrAtt) = c_att;

  // Process noise: per-sample white noise sigma at rate r has density sigma/sqrt(r), so a step of
  // dt gets sigma^2 dt / r (= (sigma dt)^2 at the nominal rate). Isotropic, so R Q R^T = Q.
  const double q_vel = params_.accel_noise_stddev_mps2 * params_.accel_noise_stddev_mps2 * dt / params_.imu_rate_hz;
  const double q_att = params_.gyro_noise_stddev_radps * params_.gyro_noise_stddev_radps * dt / params_.imu_rate_hz;
  const double q_ba = params_.accel_bias_random_walk_mps2_sqrts * params_.accel_bias_random_walk_mps2_sqrts * dt;
  const double q_bg = params_.gyro_bias_random_walk_radps_sqrts * params_.gyro_bias_random_walk_radps_sqrts * dt;
  for (int i = 0; i < 3; ++i) {
    p(kErrVel + i, kErrVel + i) += q_vel;
    p(kErrAtt + i, kErrAtt + i) += q_att;
    p(kErrAccelBias + i, kErrAccelBias + i) += q_ba;
    p(kErrGyroBias + i, kErrGyroBias + i) += q_bg;
  }
}

InnovationCheck ErrorStateFilter::check(const Eigen::Vector3d& residual, const Eigen::Matrix3d& predicted,
                                        const Eigen::Matrix3d& noise) const {
  InnovationCheck out;
  out.innovation = residual;
  out.covariance = predicted + noise;
  if (!residual.allFinite() || !out.covariance.allFinite()) return out;
  Eigen::LLT<Eigen::Matrix3d> llt(out.covariance);
  if (llt.info() != Eigen::Success) return out;
  out.nis = residual.dot(llt.solve(residual));
  out.finite = std::isfinite(out.nis);
  return out;
}

InnovationCheck ErrorStateFilter::checkPosition(const Eigen::Vector3d& z, const Eigen::Matrix3d& r) const {
  return check(z - state_.position_m, covariance_.block<3, 3>(kErrPos, kErrPos), r);
}

InnovationCheck ErrorStateFilter::checkVelocity(const Eigen::Vector3d& z, const Eigen::Matrix3d& r) const {
  return check(z - state_.velocity_mps, covariance_.block<3, 3>(kErrVel, kErrVel), r);
}

void ErrorStateFilter::updatePosition(const Eigen::Vector3d& z, const Eigen::Matrix3d& r) {
  Eigen::Matrix<double, 3, kErrorStateDim> h = Eigen::Matrix<double, 3, kErrorStateDim>::Zero();
  h.block<3, 3>(0, kErrPos).setIdentity();
  update(z - state_.position_m, h, r);
}

void ErrorStateFilter::updateVelocity(const Eigen::Vector3d& z, const Eigen::Matrix3d& r) {
  Eigen::Matrix<double, 3, kErrorStateDim> h = Eigen::Matrix<double, 3, kErrorStateDim>::Zero();
  h.block<3, 3>(0, kErrVel).setIdentity();
  update(z - state_.velocity_mps, h, r);
}

void ErrorStateFilter::update(const Eigen::Vector3d& residual, const Eigen::Matrix<double, 3, kErrorStateDim>& h,
                              const Eigen::Matrix3d& r) {
  const Eigen::Matrix<double, kErrorStateDim, 3> pht = covariance_ * h.transpose();
  const Eigen::Matrix3d s = h * pht + r;
  const Eigen::LLT<Eigen::Matrix3d> llt(s);
  // K = P H^T S^-1, computed as (S^-1 H P)^T since S is symmetric.
  const Eigen::Matrix<double, kErrorStateDim, 3> k = llt.solve(pht.transpose()).transpose();
  // Joseph form keeps P symmetric positive semi-definite despite rounding.
  ErrorStateCovariance i_kh = ErrorStateCovariance::Identity() - k * h;
  covariance_ = i_kh * covariance_ * i_kh.transpose() + k * r * k.transpose();
  inject(k * residual);
}

void ErrorStateFilter::inject(const ErrorStateVector& dx) {
  state_.position_m += dx.segment<3>(kErrPos);
  state_.velocity_mps += dx.segment<3>(kErrVel);
  const Eigen::Vector3d dtheta = dx.segment<3>(kErrAtt);
  state_.attitude = (state_.attitude * quaternionExp(dtheta)).normalized();
  state_.accel_bias_mps2 += dx.segment<3>(kErrAccelBias);
  state_.gyro_bias_radps += dx.segment<3>(kErrGyroBias);
  // The error is now re-centred on the new nominal attitude; its covariance follows through the
  // reset Jacobian G = I - [dtheta/2]x on the attitude block.
  const Eigen::Matrix3d g = Eigen::Matrix3d::Identity() - skew(0.5 * dtheta);
  covariance_.middleRows<3>(kErrAtt) = (g * covariance_.middleRows<3>(kErrAtt)).eval();
  covariance_.middleCols<3>(kErrAtt) = (covariance_.middleCols<3>(kErrAtt) * g.transpose()).eval();
  covariance_ = (0.5 * (covariance_ + covariance_.transpose())).eval();
}

void ErrorStateFilter::resetPosition(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& covariance_m2) {
  state_.position_m = position_m;
  covariance_.middleRows<3>(kErrPos).setZero();
  covariance_.middleCols<3>(kErrPos).setZero();
  covariance_.block<3, 3>(kErrPos, kErrPos) = 0.5 * (covariance_m2 + covariance_m2.transpose());
}

void ErrorStateFilter::resetVelocityCovariance(double stddev_mps) {
  covariance_.middleRows<3>(kErrVel).setZero();
  covariance_.middleCols<3>(kErrVel).setZero();
  covariance_.block<3, 3>(kErrVel, kErrVel) = Eigen::Matrix3d::Identity() * stddev_mps * stddev_mps;
}

bool ErrorStateFilter::finite() const {
  return state_.position_m.allFinite() && state_.velocity_mps.allFinite() && state_.attitude.coeffs().allFinite() &&
         state_.accel_bias_mps2.allFinite() && state_.gyro_bias_radps.allFinite() && covariance_.allFinite();
}

}  // namespace agri_fly
