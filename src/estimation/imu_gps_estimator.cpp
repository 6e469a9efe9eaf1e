#include "agri_fly/estimation/imu_gps_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/common/rotation.h"

namespace agri_fly {

namespace {
bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }
bool nonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }

/// Attitude whose body z axis is along the measured gravity reaction `up_body` (specific force at
/// rest, body frame) and whose heading is yaw_rad: the classic accelerometer levelling.
Eigen::Quaterniond levelledAttitude(const Eigen::Vector3d& up_body, double yaw_rad) {
  const Eigen::Vector3d u = up_body.normalized();
  const double roll = std::atan2(u.y(), u.z());
  const double pitch = std::atan2(-u.x(), std::hypot(u.y(), u.z()));
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}
}  // namespace

std::string ImuGpsEstimatorParams::validate() const {
  const std::string filter_reason = filter.validate();
  if (!filter_reason.empty()) return "filter: " + filter_reason;
  if (!(std::isfinite(origin.latitude_deg) && std::abs(origin.latitude_deg) <= 89.0))
    return "origin.latitude_deg must be finite and within +-89 deg";
  if (!(std::isfinite(origin.longitude_deg) && std::abs(origin.longitude_deg) <= 180.0))
    return "origin.longitude_deg must be finite and within +-180 deg";
  if (!std::isfinite(origin.altitude_m)) return "origin.altitude_m must be finite";
  if (!positiveFinite(static_duration_s)) return "static_duration_s must be finite and > 0";
  if (init_fix_count < 1) return "init_fix_count must be >= 1";
  if (!positiveFinite(static_accel_rms_mps2)) return "static_accel_rms_mps2 must be finite and > 0";
  if (!positiveFinite(static_gyro_rms_radps)) return "static_gyro_rms_radps must be finite and > 0";
  if (!positiveFinite(static_speed_mps)) return "static_speed_mps must be finite and > 0";
  if (!(std::isfinite(static_timeout_s) && static_timeout_s >= static_duration_s))
    return "static_timeout_s must be finite and >= static_duration_s";
  if (!initial_position_m.allFinite()) return "initial_position_m must be finite";
  if (!std::isfinite(initial_yaw_rad)) return "initial_yaw_rad must be finite";
  const std::pair<const char*, double> positives[] = {
      {"initial_yaw_stddev_rad", initial_yaw_stddev_rad},
      {"initial_position_stddev_m", initial_position_stddev_m},
      {"initial_velocity_stddev_mps", initial_velocity_stddev_mps},
      {"initial_attitude_stddev_rad", initial_attitude_stddev_rad},
      {"accel_bias_initial_stddev_mps2", accel_bias_initial_stddev_mps2},
      {"gyro_bias_initial_stddev_radps", gyro_bias_initial_stddev_radps},
      {"static_velocity_stddev_mps", static_velocity_stddev_mps},
      {"gps_horizontal_stddev_m", gps_horizontal_stddev_m},
      {"gps_vertical_stddev_m", gps_vertical_stddev_m},
      {"gps_velocity_stddev_mps", gps_velocity_stddev_mps},
      {"gate_sigma", gate_sigma},
      {"gps_timeout_s", gps_timeout_s},
      {"diverged_position_stddev_m", diverged_position_stddev_m}};
  for (const auto& [name, value] : positives)
    if (!positiveFinite(value)) return std::string(name) + " must be finite and > 0";
  if (!nonNegativeFinite(late_measurement_tolerance_s)) return "late_measurement_tolerance_s must be finite and >= 0";
  if (!nonNegativeFinite(gps_excess_correlation_time_s)) return "gps_excess_correlation_time_s must be finite and >= 0";
  if (!nonNegativeFinite(nan_degraded_s)) return "nan_degraded_s must be finite and >= 0";
  if (max_consecutive_rejections < 1) return "max_consecutive_rejections must be >= 1";
  if (recovery_fix_count < 0) return "recovery_fix_count must be >= 0";
  return "";
}

ImuGpsEstimator::ImuGpsEstimator(const ImuGpsEstimatorParams& params)
    : params_(params), plane_(params.origin), filter_(params.filter) {}

void ImuGpsEstimator::initialize(double stamp_s, const NavState& state, const ErrorStateCovariance& covariance) {
  filter_.reset(state, covariance);
  time_s_ = stamp_s;
  initialised_ = true;
  window_.clear();
  init_fixes_.clear();
  diagnostics_.last_accepted_fix_s = stamp_s;
  diagnostics_.consecutive_rejections = 0;
  diagnostics_.consecutive_velocity_rejections = 0;
  recovery_remaining_ = 0;
  updateHealth();
}

StateEstimate ImuGpsEstimator::addImu(const ImuSample& raw) {
  ++diagnostics_.imu_count;
  ImuSample sample = raw;
  if (!std::isfinite(sample.stamp_s)) {
    // Without a usable stamp the sample cannot be ordered: count it and answer with the state.
    ++diagnostics_.imu_nan_count;
    return currentEstimate(time_s_);
  }
  const bool sample_finite = sample.specific_force_mps2.allFinite() && sample.angular_velocity_radps.allFinite();
  if (!sample_finite) {
    ++diagnostics_.imu_nan_count;
    last_nan_s_ = sample.stamp_s;
    if (!have_sample_) {
      time_s_ = std::max(time_s_, sample.stamp_s);
      updateHealth();
      return currentEstimate(sample.stamp_s);
    }
    // Hold the last good sample over the gap: the covariance still grows with the elapsed time.
    sample.specific_force_mps2 = last_sample_.specific_force_mps2;
    sample.angular_velocity_radps = last_sample_.angular_velocity_radps;
  }
  if (have_sample_ && sample.stamp_s <= time_s_) {
    ++diagnostics_.imu_out_of_order_count;
    return currentEstimate(sample.stamp_s);
  }
  if (first_imu_s_ < 0.0) first_imu_s_ = sample.stamp_s;

  // Everything stamped before this sample goes first, in stamp order; a measurement between two
  // IMU stamps is applied at its own stamp, holding the previous IMU sample up to it.
  while (!queue_.empty() && queue_.front().stamp_s < sample.stamp_s) {
    const Pending m = queue_.front();
    queue_.erase(queue_.begin());
    if (initialised_ && have_sample_ && m.stamp_s > time_s_)
      propagateTo(m.stamp_s, last_sample_.specific_force_mps2, last_sample_.angular_velocity_radps);
    apply(m);
  }
  if (initialised_ && have_sample_)
    propagateTo(sample.stamp_s, sample.specific_force_mps2, sample.angular_velocity_radps);
  time_s_ = sample.stamp_s;
  last_sample_ = sample;
  have_sample_ = true;

  if (!initialised_) {
    if (sample_finite) window_.push_back(sample);
    while (!window_.empty() && window_.front().stamp_s < sample.stamp_s - params_.static_duration_s - 1e-9)
      window_.pop_front();
    tryAlign();
  }
  updateHealth();
  return currentEstimate(sample.stamp_s);
}

void ImuGpsEstimator::propagateTo(double stamp_s, const Eigen::Vector3d& f, const Eigen::Vector3d& w) {
  const double dt = stamp_s - time_s_;
  if (dt <= 0.0) return;
  filter_.predict(last_sample_.specific_force_mps2, last_sample_.angular_velocity_radps, f, w, dt);
  time_s_ = stamp_s;
}

void ImuGpsEstimator::addGpsFix(const GpsFix& fix) {
  const GeodeticPoint& g = fix.position;
  if (!std::isfinite(fix.stamp_s) || !std::isfinite(g.latitude_deg) || !std::isfinite(g.longitude_deg) ||
      !std::isfinite(g.altitude_m)) {
    ++diagnostics_.gps_nan_count;
    return;
  }
  ++diagnostics_.gps_count;
  const bool fix_h_ok = params_.use_fix_stddev && positiveFinite(fix.horizontal_stddev_m);
  const bool fix_v_ok = params_.use_fix_stddev && positiveFinite(fix.vertical_stddev_m);
  const double h = fix_h_ok ? fix.horizontal_stddev_m : params_.gps_horizontal_stddev_m;
  const double v = fix_v_ok ? fix.vertical_stddev_m : params_.gps_vertical_stddev_m;
  // The correlated part of the error (docs/estimator.md): what exceeds the open-sky figures.
  const double tau = params_.gps_excess_correlation_time_s;
  double inflation = 1.0;
  if (tau > 0.0) {
    const double dt = last_fix_stamp_s_ >= 0.0 && fix.stamp_s > last_fix_stamp_s_ ? fix.stamp_s - last_fix_stamp_s_ : tau;
    const double phi = std::exp(-std::min(dt, tau) / tau);
    inflation = (1.0 + phi) / (1.0 - phi);
  }
  last_fix_stamp_s_ = fix.stamp_s;
  auto fused = [inflation](double stddev, double open_sky) {
    const double excess = std::max(0.0, stddev * stddev - open_sky * open_sky);
    return stddev * stddev + (inflation - 1.0) * excess;
  };
  const double h2 = fused(h, params_.gps_horizontal_stddev_m), v2 = fused(v, params_.gps_vertical_stddev_m);
  Pending m;
  m.stamp_s = fix.stamp_s;
  m.value = plane_.toEnu(g);
  m.covariance = Eigen::Vector3d(h2, h2, v2).asDiagonal();
  enqueue(m);
}

void ImuGpsEstimator::addGpsVelocity(double stamp_s, const Eigen::Vector3d& velocity, double stddev_mps) {
  if (!std::isfinite(stamp_s) || !velocity.allFinite() || std::isnan(stddev_mps)) {
    ++diagnostics_.velocity_nan_count;
    return;
  }
  if (!params_.use_gps_velocity) return;
  const double s = positiveFinite(stddev_mps) ? stddev_mps : params_.gps_velocity_stddev_mps;
  Pending m;
  m.stamp_s = stamp_s;
  m.is_velocity = true;
  m.value = velocity;
  m.covariance = Eigen::Matrix3d::Identity() * s * s;
  enqueue(m);
}

void ImuGpsEstimator::enqueue(const Pending& m) {
  if (have_sample_ && m.stamp_s < time_s_) {
    // The filter is already past this stamp: rewinding is not worth its cost for a 10 Hz fix,
    // so a slightly late one is applied now and an old one dropped; both are counted because
    // they make the result depend on arrival order.
    ++diagnostics_.gps_late_count;
    if (time_s_ - m.stamp_s <= params_.late_measurement_tolerance_s) apply(m);
    updateHealth();
    return;
  }
  // Stamp order; at equal stamps positions before velocities, whatever order they arrived in.
  const auto pos = std::upper_bound(queue_.begin(), queue_.end(), m, [](const Pending& a, const Pending& b) {
    return a.stamp_s < b.stamp_s || (a.stamp_s == b.stamp_s && !a.is_velocity && b.is_velocity);
  });
  queue_.insert(pos, m);
}

void ImuGpsEstimator::apply(const Pending& m) {
  if (!initialised_) {
    if (!m.is_velocity) {
      init_fixes_.push_back({m.stamp_s, m.value, m.covariance});
      while (!init_fixes_.empty() && init_fixes_.front().stamp_s < m.stamp_s - params_.static_duration_s - 1e-9)
        init_fixes_.pop_front();
    }
    return;
  }
  if (m.is_velocity)
    applyVelocity(m);
  else
    applyPosition(m);
}

void ImuGpsEstimator::applyPosition(const Pending& m) {
  const InnovationCheck check = filter_.checkPosition(m.value, m.covariance);
  diagnostics_.last_position_innovation_m = check.innovation;
  diagnostics_.last_position_nis = check.nis;
  if (!check.finite) return;  // a non-finite filter is caught by updateHealth
  if (check.nis > params_.gate_sigma * params_.gate_sigma) {
    ++diagnostics_.gps_rejected_count;
    ++diagnostics_.consecutive_rejections;
    if (diagnostics_.consecutive_rejections >= params_.max_consecutive_rejections) {
      // The GPS has disagreed for long enough that the estimate, not the GPS, is more likely wrong.
      filter_.resetPosition(m.value, m.covariance);
      filter_.resetVelocityCovariance(params_.initial_velocity_stddev_mps);
      ++diagnostics_.reset_count;
      diagnostics_.consecutive_rejections = 0;
      diagnostics_.last_accepted_fix_s = m.stamp_s;
      recovery_remaining_ = params_.recovery_fix_count;
    }
    return;
  }
  filter_.updatePosition(m.value, m.covariance);
  ++diagnostics_.gps_accepted_count;
  diagnostics_.consecutive_rejections = 0;
  diagnostics_.last_accepted_fix_s = m.stamp_s;
  if (recovery_remaining_ > 0) --recovery_remaining_;
}

void ImuGpsEstimator::applyVelocity(const Pending& m) {
  const InnovationCheck check = filter_.checkVelocity(m.value, m.covariance);
  diagnostics_.last_velocity_innovation_mps = check.innovation;
  diagnostics_.last_velocity_nis = check.nis;
  if (!check.finite) return;
  if (check.nis > params_.gate_sigma * params_.gate_sigma) {
    ++diagnostics_.velocity_rejected_count;
    ++diagnostics_.consecutive_velocity_rejections;
    if (diagnostics_.consecutive_velocity_rejections < params_.max_consecutive_rejections) return;
    // As for positions: the GPS velocity has disagreed for long enough that the estimate is more
    // likely wrong (a knock, or an IMU glitch, that the position fixes alone would take long to
    // reveal when they are weak, as under the canopy). Give up the velocity's confidence and take
    // this measurement.
    filter_.resetVelocityCovariance(params_.initial_velocity_stddev_mps);
    ++diagnostics_.velocity_reset_count;
  }
  diagnostics_.consecutive_velocity_rejections = 0;
  filter_.updateVelocity(m.value, m.covariance);
  ++diagnostics_.velocity_accepted_count;
}

void ImuGpsEstimator::tryAlign() {
  if (window_.empty()) return;
  const double span = window_.back().stamp_s - window_.front().stamp_s;
  const double min_span = params_.static_duration_s - 0.5 / params_.filter.imu_rate_hz;
  if (span >= min_span && static_cast<int>(init_fixes_.size()) >= params_.init_fix_count) {
    Eigen::Vector3d f_mean = Eigen::Vector3d::Zero(), w_mean = Eigen::Vector3d::Zero();
    for (const auto& s : window_) {
      f_mean += s.specific_force_mps2;
      w_mean += s.angular_velocity_radps;
    }
    f_mean /= window_.size();
    w_mean /= window_.size();
    double f_ss = 0.0, w_ss = 0.0;
    for (const auto& s : window_) {
      f_ss += (s.specific_force_mps2 - f_mean).squaredNorm();
      w_ss += (s.angular_velocity_radps - w_mean).squaredNorm();
    }
    const double f_rms = std::sqrt(f_ss / window_.size()), w_rms = std::sqrt(w_ss / window_.size());
    // A still vehicle also feels exactly one g (up to the bias): a constant acceleration would
    // pass the RMS test but tilt the alignment.
    const bool one_g = std::abs(f_mean.norm() - kGravity) < 5.0 * params_.accel_bias_initial_stddev_mps2 + 0.1;
    // Least-squares velocity through the window's fixes.
    double t_mean = 0.0;
    Eigen::Vector3d p_mean = Eigen::Vector3d::Zero();
    for (const auto& fix : init_fixes_) {
      t_mean += fix.stamp_s;
      p_mean += fix.position_m;
    }
    t_mean /= init_fixes_.size();
    p_mean /= static_cast<double>(init_fixes_.size());
    double stt = 0.0;
    Eigen::Vector3d spt = Eigen::Vector3d::Zero();
    for (const auto& fix : init_fixes_) {
      stt += (fix.stamp_s - t_mean) * (fix.stamp_s - t_mean);
      spt += (fix.stamp_s - t_mean) * (fix.position_m - p_mean);
    }
    const double speed = stt > 0.0 ? (spt / stt).norm() : 0.0;
    if (f_rms < params_.static_accel_rms_mps2 && w_rms < params_.static_gyro_rms_radps && one_g &&
        speed < params_.static_speed_mps) {
      alignStatic();
      return;
    }
  }
  if (!init_fixes_.empty() && time_s_ - first_imu_s_ >= params_.static_timeout_s) alignMoving();
}

void ImuGpsEstimator::alignStatic() {
  const double n = static_cast<double>(window_.size());
  Eigen::Vector3d f_mean = Eigen::Vector3d::Zero(), w_mean = Eigen::Vector3d::Zero();
  for (const auto& s : window_) {
    f_mean += s.specific_force_mps2;
    w_mean += s.angular_velocity_radps;
  }
  f_mean /= n;
  w_mean /= n;
  const Eigen::Vector3d u = f_mean.normalized();  // world up in body
  Eigen::Vector3d p_mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r_mean = Eigen::Matrix3d::Zero();
  for (const auto& fix : init_fixes_) {
    p_mean += fix.position_m;
    r_mean += fix.covariance;
  }
  const double k = static_cast<double>(init_fixes_.size());
  p_mean /= k;
  r_mean /= k;

  NavState state;
  state.position_m = p_mean;
  state.attitude = levelledAttitude(f_mean, params_.initial_yaw_rad);

  // Prior, then the still window as pseudo-measurements: this gives the tilt / accelerometer-bias
  // correlation (a horizontal bias looks exactly like a tilt at rest) that a diagonal guess misses.
  ErrorStateCovariance p0 = ErrorStateCovariance::Zero();
  const double sp = params_.initial_position_stddev_m, sv = params_.initial_velocity_stddev_mps;
  const double st = params_.initial_attitude_stddev_rad, sy = params_.initial_yaw_stddev_rad;
  p0.block<3, 3>(kErrPos, kErrPos) = Eigen::Matrix3d::Identity() * sp * sp;
  p0.block<3, 3>(kErrVel, kErrVel) = Eigen::Matrix3d::Identity() * sv * sv;
  // Yaw is a rotation about world up, which is u in the body frame.
  p0.block<3, 3>(kErrAtt, kErrAtt) = st * st * (Eigen::Matrix3d::Identity() - u * u.transpose()) + sy * sy * u * u.transpose();
  p0.block<3, 3>(kErrAccelBias, kErrAccelBias) =
      Eigen::Matrix3d::Identity() * params_.accel_bias_initial_stddev_mps2 * params_.accel_bias_initial_stddev_mps2;
  p0.block<3, 3>(kErrGyroBias, kErrGyroBias) =
      Eigen::Matrix3d::Identity() * params_.gyro_bias_initial_stddev_radps * params_.gyro_bias_initial_stddev_radps;
  filter_.reset(state, p0);

  const double sa = params_.filter.accel_noise_stddev_mps2, sg = params_.filter.gyro_noise_stddev_radps;
  using Jacobian = Eigen::Matrix<double, 3, kErrorStateDim>;
  // Mean specific force at rest: h = R^T (g up) + b_a; d h / d dtheta = [g u]x.
  Jacobian h_gravity = Jacobian::Zero();
  h_gravity.block<3, 3>(0, kErrAtt) = skew(kGravity * u);
  h_gravity.block<3, 3>(0, kErrAccelBias).setIdentity();
  filter_.update(f_mean - kGravity * u, h_gravity, Eigen::Matrix3d::Identity() * sa * sa / n);
  // Mean gyro at rest measures its bias.
  Jacobian h_gyro = Jacobian::Zero();
  h_gyro.block<3, 3>(0, kErrGyroBias).setIdentity();
  filter_.update(w_mean - filter_.state().gyro_bias_radps, h_gyro, Eigen::Matrix3d::Identity() * sg * sg / n);
  // Averaged fixes, and zero velocity.
  Jacobian h_pos = Jacobian::Zero();
  h_pos.block<3, 3>(0, kErrPos).setIdentity();
  filter_.update(p_mean - filter_.state().position_m, h_pos, r_mean / k);
  Jacobian h_vel = Jacobian::Zero();
  h_vel.block<3, 3>(0, kErrVel).setIdentity();
  const double sz = params_.static_velocity_stddev_mps;
  filter_.update(-filter_.state().velocity_mps, h_vel, Eigen::Matrix3d::Identity() * sz * sz);

  initialised_ = true;
  diagnostics_.last_accepted_fix_s = time_s_;
  window_.clear();
  init_fixes_.clear();
}

void ImuGpsEstimator::alignMoving() {
  NavState state = guessBeforeAlignment();
  state.position_m = init_fixes_.back().position_m;
  const Eigen::Vector3d u = state.attitude.conjugate() * Eigen::Vector3d::UnitZ();
  ErrorStateCovariance p0 = ErrorStateCovariance::Zero();
  const double sv = params_.initial_velocity_stddev_mps;
  const double st = params_.initial_attitude_stddev_rad, sy = params_.initial_yaw_stddev_rad;
  p0.block<3, 3>(kErrPos, kErrPos) = init_fixes_.back().covariance;
  p0.block<3, 3>(kErrVel, kErrVel) = Eigen::Matrix3d::Identity() * sv * sv;
  p0.block<3, 3>(kErrAtt, kErrAtt) = st * st * (Eigen::Matrix3d::Identity() - u * u.transpose()) + sy * sy * u * u.transpose();
  p0.block<3, 3>(kErrAccelBias, kErrAccelBias) =
      Eigen::Matrix3d::Identity() * params_.accel_bias_initial_stddev_mps2 * params_.accel_bias_initial_stddev_mps2;
  p0.block<3, 3>(kErrGyroBias, kErrGyroBias) =
      Eigen::Matrix3d::Identity() * params_.gyro_bias_initial_stddev_radps * params_.gyro_bias_initial_stddev_radps;
  filter_.reset(state, p0);
  initialised_ = true;
  diagnostics_.last_accepted_fix_s = init_fixes_.back().stamp_s;
  window_.clear();
  init_fixes_.clear();
}

NavState ImuGpsEstimator::guessBeforeAlignment() const {
  NavState state;
  if (!init_fixes_.empty()) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (const auto& fix : init_fixes_) p += fix.position_m;
    state.position_m = p / static_cast<double>(init_fixes_.size());
  } else {
    state.position_m = params_.initial_position_m;
  }
  Eigen::Vector3d f_mean = Eigen::Vector3d::Zero();
  for (const auto& s : window_) f_mean += s.specific_force_mps2;
  if (f_mean.norm() > 1e-6 * std::max<std::size_t>(window_.size(), 1))
    state.attitude = levelledAttitude(f_mean, params_.initial_yaw_rad);
  else
    state.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(params_.initial_yaw_rad, Eigen::Vector3d::UnitZ()));
  return state;
}

void ImuGpsEstimator::updateHealth() {
  // Runs on every IMU sample: the reason text is only formatted when something is wrong.
  EstimatorDiagnostics& d = diagnostics_;
  const EstimatorHealth before = d.health;
  char reason[200] = "";
  EstimatorHealth health = EstimatorHealth::kOk;
  if (!initialised_) {
    health = EstimatorHealth::kInitialising;
    if (static_cast<int>(init_fixes_.size()) < params_.init_fix_count)
      std::snprintf(reason, sizeof(reason), "waiting for GPS fixes (%zu of %d)", init_fixes_.size(),
                    params_.init_fix_count);
    else
      std::snprintf(reason, sizeof(reason), "waiting for %.2f s of still IMU data and fixes", params_.static_duration_s);
  } else if (!filter_.finite()) {
    health = EstimatorHealth::kDiverged;
    std::snprintf(reason, sizeof(reason), "filter state became non-finite: restarted from the last finite state");
    warmRestart();
  } else {
    const auto& p = filter_.covariance();
    const double pos_sd = std::sqrt(p.block<3, 3>(kErrPos, kErrPos).diagonal().maxCoeff());
    const double since_fix = time_s_ - d.last_accepted_fix_s;
    if (pos_sd > params_.diverged_position_stddev_m) {
      health = EstimatorHealth::kDiverged;
      std::snprintf(reason, sizeof(reason), "position uncertainty %.2f m exceeds %.2f m", pos_sd,
                    params_.diverged_position_stddev_m);
    } else if (recovery_remaining_ > 0) {
      health = EstimatorHealth::kDiverged;
      std::snprintf(reason, sizeof(reason), "estimate restarted (GPS rejected %d times in a row, or non-finite): %d fixes to recover",
                    params_.max_consecutive_rejections, recovery_remaining_);
    } else if (since_fix > params_.gps_timeout_s) {
      health = EstimatorHealth::kDegraded;
      std::snprintf(reason, sizeof(reason), "no accepted GPS fix for %.2f s: coasting on the IMU", since_fix);
    } else if (d.consecutive_rejections > 0) {
      health = EstimatorHealth::kDegraded;
      std::snprintf(reason, sizeof(reason), "%d consecutive GPS fixes rejected by the gate", d.consecutive_rejections);
    } else if (d.consecutive_velocity_rejections > 0) {
      health = EstimatorHealth::kDegraded;
      std::snprintf(reason, sizeof(reason), "%d consecutive GPS velocities rejected by the gate",
                    d.consecutive_velocity_rejections);
    } else if (time_s_ - last_nan_s_ < params_.nan_degraded_s) {
      health = EstimatorHealth::kDegraded;
      std::snprintf(reason, sizeof(reason), "non-finite IMU samples (%llu so far)",
                    static_cast<unsigned long long>(d.imu_nan_count));
    }
  }
  if (initialised_ && filter_.finite()) last_finite_state_ = filter_.state();
  if (health == EstimatorHealth::kDiverged && before != EstimatorHealth::kDiverged) ++d.divergence_count;
  d.health = health;
  if (health != EstimatorHealth::kOk || !d.reason.empty()) d.reason = reason;
}

void ImuGpsEstimator::warmRestart() {
  // The vehicle is most likely flying, so a still-window alignment would be wrong; the last finite
  // state keeps the heading (which no single measurement can restore) and the initial standard
  // deviations let the next fixes pull position and velocity back.
  ErrorStateCovariance p0 = ErrorStateCovariance::Zero();
  const double sp = params_.initial_position_stddev_m, sv = params_.initial_velocity_stddev_mps;
  const double st = params_.initial_attitude_stddev_rad;
  const double sba = params_.accel_bias_initial_stddev_mps2, sbg = params_.gyro_bias_initial_stddev_radps;
  const double diag[5] = {sp * sp, sv * sv, st * st, sba * sba, sbg * sbg};
  for (int b = 0; b < 5; ++b) p0.block<3, 3>(3 * b, 3 * b) = Eigen::Matrix3d::Identity() * diag[b];
  filter_.reset(last_finite_state_, p0);
  diagnostics_.consecutive_rejections = 0;
  diagnostics_.consecutive_velocity_rejections = 0;
  recovery_remaining_ = std::max(params_.recovery_fix_count, 1);
}

StateEstimate ImuGpsEstimator::currentEstimate(double stamp_s) const {
  StateEstimate out;
  out.stamp_s = stamp_s;
  out.health = diagnostics_.health;
  if (initialised_) {
    out.state = filter_.state();
    out.covariance = filter_.covariance();
    out.angular_velocity_radps = last_sample_.angular_velocity_radps - out.state.gyro_bias_radps;
    return out;
  }
  out.state = guessBeforeAlignment();
  out.angular_velocity_radps = have_sample_ ? last_sample_.angular_velocity_radps : Eigen::Vector3d::Zero();
  out.covariance.setZero();
  const double sp = params_.initial_position_stddev_m, sv = params_.initial_velocity_stddev_mps;
  const double st = params_.initial_attitude_stddev_rad;
  const double sba = params_.accel_bias_initial_stddev_mps2, sbg = params_.gyro_bias_initial_stddev_radps;
  const double diag[5] = {sp * sp, sv * sv, st * st, sba * sba, sbg * sbg};
  for (int b = 0; b < 5; ++b)
    for (int i = 0; i < 3; ++i) out.covariance(3 * b + i, 3 * b + i) = diag[b];
  return out;
}

Eigen::Matrix<double, 6, 6> ImuGpsEstimator::poseCovarianceWorld(const StateEstimate& e) {
  // World-frame rotation error = R * body-frame error.
  Eigen::Matrix<double, 6, kErrorStateDim> j = Eigen::Matrix<double, 6, kErrorStateDim>::Zero();
  j.block<3, 3>(0, kErrPos).setIdentity();
  j.block<3, 3>(3, kErrAtt) = e.state.attitude.toRotationMatrix();
  return j * e.covariance * j.transpose();
}

Eigen::Matrix<double, 6, 6> ImuGpsEstimator::twistCovarianceBody(const StateEstimate& e) const {
  // v_body = (R Exp(dtheta))^T (v + dv) ~ v_body + R^T dv + [v_body]x dtheta; w = w_m - b_g.
  const Eigen::Matrix3d r = e.state.attitude.toRotationMatrix();
  const Eigen::Vector3d v_body = r.transpose() * e.state.velocity_mps;
  Eigen::Matrix<double, 6, kErrorStateDim> j = Eigen::Matrix<double, 6, kErrorStateDim>::Zero();
  j.block<3, 3>(0, kErrVel) = r.transpose();
  j.block<3, 3>(0, kErrAtt) = skew(v_body);
  j.block<3, 3>(3, kErrGyroBias) = -Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 6, 6> c = j * e.covariance * j.transpose();
  const double sg = params_.filter.gyro_noise_stddev_radps;
  for (int i = 3; i < 6; ++i) c(i, i) += sg * sg;
  return c;
}

}  // namespace agri_fly
