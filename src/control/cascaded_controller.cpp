#include "agri_fly/control/cascaded_controller.h"

#include "agri_fly/common/config_schema.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agri_fly/common/yaml_reader.h"

namespace agri_fly {
namespace {

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Heading of the body x axis projected on the ground plane [rad].
double headingOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

std::string positive(const char* key, double v) {
  return (std::isfinite(v) && v > 0.0) ? "" : std::string(key) + " must be positive and finite";
}
std::string nonNegative(const char* key, double v) {
  return (std::isfinite(v) && v >= 0.0) ? "" : std::string(key) + " must be non-negative and finite";
}

}  // namespace

std::string ControllerParams::validate() const {
  for (const std::string& r :
       {positive("position.natural_frequency_radps", position_natural_frequency_radps),
        positive("position.damping_ratio", position_damping_ratio),
        positive("position.max_proper_acceleration_mps2", max_proper_acceleration_mps2),
        positive("position.min_vertical_acceleration_g", min_vertical_acceleration_g),
        positive("attitude.time_constant_xy_s", attitude_time_constant_xy_s),
        positive("attitude.time_constant_z_s", attitude_time_constant_z_s),
        positive("attitude.max_body_rate_radps", max_body_rate_radps),
        positive("rate.time_constant_xy_s", rate_time_constant_xy_s),
        positive("rate.time_constant_z_s", rate_time_constant_z_s), positive("gravity_mps2", gravity_mps2),
        nonNegative("landing.height_tolerance_m", landed_height_tolerance_m),
        nonNegative("landing.speed_tolerance_mps", landed_speed_tolerance_mps),
        nonNegative("landing.hold_s", landed_hold_s)}) {
    if (!r.empty()) return r;
  }
  if (!std::isfinite(ground_height_m)) return "landing.ground_height_m must be finite";
  if (min_vertical_acceleration_g * gravity_mps2 >= max_proper_acceleration_mps2)
    return "position.min_vertical_acceleration_g: the minimum vertical acceleration must be below "
           "position.max_proper_acceleration_mps2";
  // The inner loops must be faster than the ones they serve, or the cascade oscillates.
  if (rate_time_constant_xy_s >= attitude_time_constant_xy_s)
    return "rate.time_constant_xy_s must be shorter than attitude.time_constant_xy_s";
  if (rate_time_constant_z_s >= attitude_time_constant_z_s)
    return "rate.time_constant_z_s must be shorter than attitude.time_constant_z_s";
  return "";
}

namespace {
// Ranges are the params' validate(); the schema fixes names and types.
ConfigSchema controllerSchema() {
  ConfigSchema position, attitude, rate, landing;
  position.number("natural_frequency_radps").required().number("damping_ratio").required()
      .number("max_proper_acceleration_mps2").required().number("min_vertical_acceleration_g").required()
      .boolean("drag_compensation");
  attitude.number("time_constant_xy_s").required().number("time_constant_z_s").required()
      .boolean("rate_feedforward").number("max_body_rate_radps");
  rate.number("time_constant_xy_s").required().number("time_constant_z_s").required();
  landing.boolean("disarm_after_landing").number("ground_height_m").number("height_tolerance_m")
      .number("speed_tolerance_mps").number("hold_s");
  ConfigSchema s;
  s.map("position", position).required().map("attitude", attitude).required().map("rate", rate).required()
      .number("gravity_mps2").map("landing", landing);
  return s;
}
}  // namespace

ControllerParams loadControllerParams(const YamlReader& reader) {
  controllerSchema().check(reader);
  ControllerParams p;
  p.position_natural_frequency_radps = reader.getDouble("position.natural_frequency_radps");
  p.position_damping_ratio = reader.getDouble("position.damping_ratio");
  p.max_proper_acceleration_mps2 = reader.getDouble("position.max_proper_acceleration_mps2");
  p.min_vertical_acceleration_g = reader.getDouble("position.min_vertical_acceleration_g");
  p.drag_compensation = reader.getBool("position.drag_compensation", p.drag_compensation);
  p.attitude_time_constant_xy_s = reader.getDouble("attitude.time_constant_xy_s");
  p.attitude_time_constant_z_s = reader.getDouble("attitude.time_constant_z_s");
  p.rate_feedforward = reader.getBool("attitude.rate_feedforward", p.rate_feedforward);
  p.max_body_rate_radps = reader.getDouble("attitude.max_body_rate_radps", p.max_body_rate_radps);
  p.rate_time_constant_xy_s = reader.getDouble("rate.time_constant_xy_s");
  p.rate_time_constant_z_s = reader.getDouble("rate.time_constant_z_s");
  p.gravity_mps2 = reader.getDouble("gravity_mps2", p.gravity_mps2);
  p.disarm_after_landing = reader.getBool("landing.disarm_after_landing", p.disarm_after_landing);
  p.ground_height_m = reader.getDouble("landing.ground_height_m", p.ground_height_m);
  p.landed_height_tolerance_m = reader.getDouble("landing.height_tolerance_m", p.landed_height_tolerance_m);
  p.landed_speed_tolerance_mps = reader.getDouble("landing.speed_tolerance_mps", p.landed_speed_tolerance_mps);
  p.landed_hold_s = reader.getDouble("landing.hold_s", p.landed_hold_s);
  throwIfInvalid(p.validate(), reader.file());
  return p;
}

bool trajectoryHasYawAt(const PolynomialTrajectory& trajectory, double t_s) {
  const auto& segments = trajectory.segments();
  if (segments.empty()) return false;
  // Same segment choice as PolynomialTrajectory::evaluate.
  double tau = t_s - trajectory.startTime();
  std::size_t index = 0;
  while (tau > 0.0 && index + 1 < segments.size() && tau > segments[index].duration_s) {
    tau -= segments[index].duration_s;
    ++index;
  }
  return !segments[index].yaw_coefficients.empty();
}

CascadedController::CascadedController(const ControllerParams& params, const AirframeParams& airframe)
    : params_(params), airframe_(airframe), mixer_(airframe) {
  const std::string reason = params.validate();
  if (!reason.empty()) throw std::invalid_argument("ControllerParams: " + reason);
  const std::string airframe_reason = airframe.validate();
  if (!airframe_reason.empty()) throw std::invalid_argument("AirframeParams: " + airframe_reason);
}

CascadedController::~CascadedController() = default;

std::string CascadedController::setTrajectory(const PolynomialTrajectory& trajectory) {
  const std::string reason = trajectory.validate();
  if (!reason.empty()) return reason;
  // A newer plan supersedes every queued plan that would only have started after it.
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const PolynomialTrajectory& p) { return p.startTime() >= trajectory.startTime(); }),
                 pending_.end());
  pending_.push_back(trajectory);
  return "";
}

void CascadedController::promoteTrajectory(double t_s, const RigidBodyState& state) {
  while (!pending_.empty() && pending_.front().startTime() <= t_s) {
    // Hold the heading being flown (the reference's, or the vehicle's before any plan) wherever
    // the new plan leaves yaw free.
    const double start = pending_.front().startTime();
    if (active_.empty()) {
      held_yaw_rad_ = headingOf(state.attitude);
    } else if (trajectoryHasYawAt(active_, start)) {
      held_yaw_rad_ = active_.evaluate(start).yaw_rad;
    }
    active_ = std::move(pending_.front());
    pending_.erase(pending_.begin());
    landed_ = false;
    landed_since_s_ = -1.0;
  }
}

bool CascadedController::updateLanded(double t_s, const TrajectoryPoint& reference, const RigidBodyState& state) {
  if (!params_.disarm_after_landing) return false;
  const double rest_z = params_.ground_height_m + airframe_.landing_gear_height_m + params_.landed_height_tolerance_m;
  const bool resting = t_s > active_.endTime() && reference.position_m.z() <= rest_z && state.position_m.z() <= rest_z &&
                       state.velocity_mps.norm() <= params_.landed_speed_tolerance_mps;
  if (!resting) {
    landed_since_s_ = -1.0;
    return false;
  }
  if (landed_since_s_ < 0.0) landed_since_s_ = t_s;
  if (t_s - landed_since_s_ >= params_.landed_hold_s) landed_ = true;
  return landed_;
}

Eigen::VectorXd CascadedController::idleRotorSpeeds() const {
  Eigen::VectorXd w(airframe_.rotors.size());
  for (std::size_t i = 0; i < airframe_.rotors.size(); ++i) w[i] = airframe_.rotors[i].min_speed_radps;
  return w;
}

ControlOutput CascadedController::update(double t_s, const RigidBodyState& state) {
  promoteTrajectory(t_s, state);
  ControlOutput out;
  auto idle = [&]() {
    armed_ = false;
    out.armed = false;
    out.mixer.rotor_speeds_radps = idleRotorSpeeds();
    out.mixer.rotor_thrusts_N = mixer_.minThrusts_N();
    const Eigen::Vector4d w = mixer_.wrenchFromThrusts(out.mixer.rotor_thrusts_N);
    out.mixer.thrust_N = w[0];
    out.mixer.torque_body_Nm = w.tail<3>();
    return out;
  };
  if (active_.empty() || t_s < active_.startTime() || landed_) return idle();

  out.reference = active_.evaluate(t_s);
  if (!trajectoryHasYawAt(active_, t_s)) {
    out.reference.yaw_rad = held_yaw_rad_;
    out.reference.yaw_rate_radps = 0.0;
  }
  if (updateLanded(t_s, out.reference, state)) return idle();
  armed_ = true;
  out.armed = true;

  const ThrustCommand thrust = positionLoop(out.reference, state);
  out.commanded_acceleration_mps2 = thrust.commanded_acceleration_mps2;
  out.proper_acceleration_mps2 = thrust.proper_acceleration_mps2;
  out.acceleration_clamped = thrust.clamped;
  out.desired_attitude = attitudeFromThrust(thrust.proper_acceleration_mps2, out.reference.yaw_rad);

  Eigen::Vector3d feedforward = Eigen::Vector3d::Zero();
  // A clamped command no longer follows the reference, so its derivatives would mislead.
  if (params_.rate_feedforward && !thrust.clamped)
    feedforward = feedforwardRates(out.desired_attitude, thrust.proper_acceleration_mps2, out.reference.jerk_mps3,
                                   out.reference.yaw_rate_radps);
  out.desired_body_rates_radps = attitudeLoop(state.attitude, out.desired_attitude, feedforward);
  out.torque_body_Nm = rateLoop(out.desired_body_rates_radps, state.angular_velocity_radps);

  // Only the part of the wanted push along the current thrust axis is useful; the rest would
  // accelerate the vehicle sideways while it is still tilting.
  const Eigen::Vector3d body_z = state.attitude * Eigen::Vector3d::UnitZ();
  out.collective_thrust_N = airframe_.mass_kg * std::max(0.0, thrust.proper_acceleration_mps2.dot(body_z));
  out.mixer = mixer_.mix(out.collective_thrust_N, out.torque_body_Nm);
  return out;
}

ThrustCommand CascadedController::positionLoop(const TrajectoryPoint& reference, const RigidBodyState& state) const {
  const double wn = params_.position_natural_frequency_radps;
  const double kp = wn * wn;
  const double kd = 2.0 * params_.position_damping_ratio * wn;
  Eigen::Vector3d a = reference.acceleration_mps2 + kd * (reference.velocity_mps - state.velocity_mps) +
                      kp * (reference.position_m - state.position_m);
  if (params_.drag_compensation && airframe_.mass_kg > 0.0)
    a += (airframe_.linear_drag_N_per_mps / airframe_.mass_kg) * state.velocity_mps;

  ThrustCommand out;
  Eigen::Vector3d f = a + Eigen::Vector3d(0.0, 0.0, params_.gravity_mps2);
  const double f_min_z = params_.min_vertical_acceleration_g * params_.gravity_mps2;
  const double f_max = params_.max_proper_acceleration_mps2;
  if (!(f.z() >= f_min_z)) {  // also catches NaN
    f.z() = f_min_z;
    out.clamped = true;
  }
  if (f.norm() > f_max) {
    // Keep the vertical part (altitude is what keeps the vehicle off the ground), trim horizontal.
    f.z() = std::min(f.z(), f_max);
    const double horizontal_max = std::sqrt(std::max(0.0, f_max * f_max - f.z() * f.z()));
    const double horizontal = f.head<2>().norm();
    if (horizontal > horizontal_max) f.head<2>() *= horizontal_max / horizontal;
    out.clamped = true;
  }
  if (!f.allFinite()) f = Eigen::Vector3d(0.0, 0.0, params_.gravity_mps2);
  out.proper_acceleration_mps2 = f;
  out.commanded_acceleration_mps2 = f - Eigen::Vector3d(0.0, 0.0, params_.gravity_mps2);
  return out;
}

Eigen::Quaterniond CascadedController::attitudeFromThrust(const Eigen::Vector3d& thrust_direction_world, double yaw_rad) {
  Eigen::Vector3d z = thrust_direction_world.normalized();
  if (!z.allFinite() || z.norm() < 0.5) z = Eigen::Vector3d::UnitZ();
  // x_body in the vertical plane of the heading (yaw as in ZYX Euler angles), so the heading of
  // the body x axis, which the attitude loop and users read as "yaw", is exactly yaw_rad.
  const Eigen::Vector3d heading_normal(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  Eigen::Vector3d x = heading_normal.cross(z);
  if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d(std::cos(yaw_rad), std::sin(yaw_rad), 0.0)).cross(z);
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return Eigen::Quaterniond(r).normalized();
}

Eigen::Vector3d CascadedController::attitudeLoop(const Eigen::Quaterniond& attitude, const Eigen::Quaterniond& desired,
                                                 const Eigen::Vector3d& feedforward_rates_desired_radps) const {
  // Error rotation in body axes, split into the tilt that brings z_body onto the desired thrust
  // axis and the yaw about z left after it, so that a slow yaw never delays the tilt.
  const Eigen::Quaterniond error = (attitude.conjugate() * desired).normalized();
  const Eigen::Vector3d z_desired = error * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis_raw = Eigen::Vector3d::UnitZ().cross(z_desired);
  const double sin_tilt = axis_raw.norm();
  const double tilt = std::atan2(sin_tilt, std::clamp(z_desired.z(), -1.0, 1.0));
  const Eigen::Vector3d axis = sin_tilt > 1e-12 ? Eigen::Vector3d(axis_raw / sin_tilt) : Eigen::Vector3d::UnitX();
  const Eigen::Quaterniond tilt_rotation(Eigen::AngleAxisd(tilt, axis));
  const Eigen::Quaterniond yaw_rotation = tilt_rotation.conjugate() * error;
  const double yaw_error = wrapAngle(2.0 * std::atan2(yaw_rotation.z(), yaw_rotation.w()));

  Eigen::Vector3d rates(tilt * axis.x() / params_.attitude_time_constant_xy_s,
                        tilt * axis.y() / params_.attitude_time_constant_xy_s,
                        yaw_error / params_.attitude_time_constant_z_s);
  rates += error * feedforward_rates_desired_radps;  // desired frame -> body frame
  const double norm = rates.norm();
  if (norm > params_.max_body_rate_radps) rates *= params_.max_body_rate_radps / norm;
  return rates;
}

Eigen::Vector3d CascadedController::feedforwardRates(const Eigen::Quaterniond& desired,
                                                     const Eigen::Vector3d& proper_acceleration_mps2,
                                                     const Eigen::Vector3d& jerk_mps3, double yaw_rate_radps) {
  const double c = proper_acceleration_mps2.norm();
  if (!(c > 1e-6)) return Eigen::Vector3d::Zero();
  const Eigen::Matrix3d r = desired.toRotationMatrix();
  const Eigen::Vector3d x = r.col(0), y = r.col(1), z = r.col(2);
  // d/dt of the unit thrust axis = (j - (z.j) z) / c = q x - p y.
  const Eigen::Vector3d h = (jerk_mps3 - z.dot(jerk_mps3) * z) / c;
  return Eigen::Vector3d(-h.dot(y), h.dot(x), yaw_rate_radps * z.z());
}

Eigen::Vector3d CascadedController::rateLoop(const Eigen::Vector3d& desired_rates_radps,
                                             const Eigen::Vector3d& rates_radps) const {
  const Eigen::Vector3d error = desired_rates_radps - rates_radps;
  const Eigen::Vector3d angular_acceleration(error.x() / params_.rate_time_constant_xy_s,
                                             error.y() / params_.rate_time_constant_xy_s,
                                             error.z() / params_.rate_time_constant_z_s);
  const Eigen::Matrix3d& j = airframe_.inertia_kgm2;
  return j * angular_acceleration + rates_radps.cross(j * rates_radps);
}

}  // namespace agri_fly
