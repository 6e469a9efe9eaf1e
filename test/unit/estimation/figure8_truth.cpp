#include "figure8_truth.h"

#include <cmath>
#include <optional>

#include "agri_fly/estimation/error_state_filter.h"

namespace agri_fly {
namespace test {

namespace {
TrajectoryPoint lissajous(const Figure8Params& p, double tau) {
  const double w = 2.0 * M_PI / p.period_s;
  TrajectoryPoint out;
  const double s1 = std::sin(w * tau), c1 = std::cos(w * tau), s2 = std::sin(2 * w * tau), c2 = std::cos(2 * w * tau);
  out.position_m = p.centre_m + Eigen::Vector3d(p.half_length_m * s1, p.half_width_m * s2, p.height_swing_m * s1);
  out.velocity_mps = Eigen::Vector3d(p.half_length_m * w * c1, 2 * w * p.half_width_m * c2, p.height_swing_m * w * c1);
  out.acceleration_mps2 =
      Eigen::Vector3d(-p.half_length_m * w * w * s1, -4 * w * w * p.half_width_m * s2, -p.height_swing_m * w * w * s1);
  return out;
}
}  // namespace

Figure8Truth::Figure8Truth(const Figure8Params& params) : params_(params) {
  std::vector<PolynomialSegment> segments;
  TrajectoryPoint rest;
  rest.position_m = params.centre_m + Eigen::Vector3d(-1.0, -1.0, -0.5);
  segments.push_back(PolynomialTrajectory::quinticHermite(rest, lissajous(params, 0.0), params.entry_duration_s));
  // Hermite quintics through exact samples of the Lissajous curve: C2, and within micrometres of it.
  const double knot_s = 0.25;
  const int knots = static_cast<int>(std::round(params.laps * params.period_s / knot_s));
  for (int i = 0; i < knots; ++i)
    segments.push_back(PolynomialTrajectory::quinticHermite(lissajous(params, i * knot_s),
                                                            lissajous(params, (i + 1) * knot_s), knot_s));
  trajectory_ = PolynomialTrajectory(params.start_s, segments);
}

double Figure8Truth::yawAt(double t) const {
  const double tau = std::max(0.0, t - params_.start_s);
  return params_.yaw0_rad + params_.yaw_swing_rad * (1.0 - std::cos(2.0 * M_PI * tau / params_.yaw_period_s));
}

Eigen::Quaterniond Figure8Truth::attitudeAt(double t) const {
  const TrajectoryPoint point = trajectory_.evaluate(t);
  const Eigen::Vector3d thrust = point.acceleration_mps2 + Eigen::Vector3d(0.0, 0.0, kGravity);
  const Eigen::Vector3d z_b = thrust.normalized();
  const double yaw = yawAt(t);
  const Eigen::Vector3d x_c(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d y_b = z_b.cross(x_c).normalized();
  const Eigen::Vector3d x_b = y_b.cross(z_b);
  Eigen::Matrix3d r;
  r << x_b, y_b, z_b;
  return Eigen::Quaterniond(r).normalized();
}

RigidBodyState Figure8Truth::at(double t) const {
  const TrajectoryPoint point = trajectory_.evaluate(t);
  RigidBodyState s;
  s.position_m = point.position_m;
  s.velocity_mps = point.velocity_mps;
  s.acceleration_mps2 = point.acceleration_mps2;
  s.attitude = attitudeAt(t);
  const double h = 1e-5;
  s.angular_velocity_radps = attitudeError(attitudeAt(t - h), attitudeAt(t + h)) / (2.0 * h);
  return s;
}

void simulate(const SimulationSetup& setup, ImuGpsEstimator& estimator,
              const std::function<void(const TickView&)>& on_tick,
              const std::function<void(double, ImuSample&, std::optional<GpsFix>&)>& before_tick) {
  const Figure8Truth truth(setup.trajectory);
  ImuModel imu(setup.imu, Random::deriveSeed(setup.seed, 1));
  GpsModel gps(setup.gps, Random::deriveSeed(setup.seed, 2));
  if (setup.sky) gps.setSkyOcclusion(setup.sky);
  const double dt = 1.0 / setup.imu.rate_hz;
  const int gps_every = static_cast<int>(std::lround(setup.imu.rate_hz / setup.gps.rate_hz));
  const long ticks = std::lround(setup.duration_s / dt);
  for (long k = 0; k <= ticks; ++k) {
    const double t = k * dt;
    const RigidBodyState state = truth.at(t);
    ImuSample sample = imu.measure(t, state, state.acceleration_mps2, k == 0 ? 0.0 : dt);
    std::optional<GpsFix> fix;
    if (k % gps_every == 0) fix = gps.measure(t, state.position_m, state.velocity_mps);
    if (before_tick) before_tick(t, sample, fix);
    const StateEstimate estimate = estimator.addImu(sample);
    if (fix) {
      estimator.addGpsFix(*fix);
      estimator.addGpsVelocity(fix->stamp_s, fix->velocity_enu_mps, setup.gps.velocity_noise_stddev_mps);
    }
    if (on_tick) on_tick(TickView{t, state, estimate, imu});
  }
}

double chiSquareQuantile(double p, double dof) {
  // Inverse standard normal by Acklam-free bisection on erfc: accurate and dependency-free.
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) lo = mid; else hi = mid;
  }
  const double z = 0.5 * (lo + hi);
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

}  // namespace test
}  // namespace agri_fly
