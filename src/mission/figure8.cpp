#include "agri_fly/mission/figure8.h"

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"

#include <cmath>
#include <stdexcept>

namespace agri_fly {

std::string Figure8Params::validate() const {
  if (!start_m.allFinite()) return "start must be finite";
  if (!(altitude_m > 0.0)) return "altitude must be positive";
  if (!(x_amplitude_m > 0.0) || !(y_amplitude_m >= 0.0)) return "amplitudes must be positive";
  if (!(peak_speed_mps > 0.0) || peak_speed_mps > 10.0) return "peak speed must be in (0, 10] m/s";
  if (loops < 1) return "loops must be >= 1";
  if (!(ramp_duration_s > 0.0) || !(takeoff_duration_s > 0.0) || !(hover_duration_s >= 0.0))
    return "durations must be positive";
  if (!(landing_speed_mps > 0.0)) return "landing speed must be positive";
  if (!(landing_overshoot_m >= 0.0)) return "landing overshoot must be >= 0";
  if (!(knot_interval_s > 0.0) || knot_interval_s > 1.0) return "knot interval must be in (0, 1] s";
  if (!std::isfinite(start_time_s) || start_time_s < 0.0) return "start time must be >= 0";
  return "";
}

namespace {

double angularRate(const Figure8Params& p) {
  // |d(x, y)/d(theta)| peaks at theta = 0 with sqrt(A^2 + B^2).
  return p.peak_speed_mps / std::hypot(p.x_amplitude_m, p.y_amplitude_m);
}

// Progress s(t) along the curve in "cruise seconds": s' ramps 0 -> 1 -> 0 with the C2 smoothstep
// r(u) = 10u^3 - 15u^4 + 6u^5, so acceleration and jerk start and end at zero.
struct Progress {
  double s, ds, dds, ddds;
};

Progress progressAt(double t, double ramp, double total) {
  auto rise = [ramp](double tt) {
    const double u = tt / ramp;
    Progress p;
    p.s = ramp * (2.5 * std::pow(u, 4) - 3.0 * std::pow(u, 5) + std::pow(u, 6));
    p.ds = 10 * u * u * u - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    p.dds = (30 * u * u - 60 * u * u * u + 30 * std::pow(u, 4)) / ramp;
    p.ddds = (60 * u - 180 * u * u + 120 * u * u * u) / (ramp * ramp);
    return p;
  };
  const double s_total = total - ramp;
  if (t <= 0.0) return {0, 0, 0, 0};
  if (t >= total) return {s_total, 0, 0, 0};
  if (t < ramp) return rise(t);
  if (t > total - ramp) {
    const Progress r = rise(total - t);
    return {s_total - r.s, r.ds, -r.dds, r.ddds};
  }
  return {t - ramp / 2.0, 1.0, 0.0, 0.0};
}

}  // namespace

double figure8Duration_s(const Figure8Params& p) {
  const double cruise = 2.0 * M_PI * p.loops / angularRate(p);
  return cruise + p.ramp_duration_s;
}

TrajectoryPoint figure8Reference(const Figure8Params& p, double t) {
  const double w = angularRate(p);
  const Progress g = progressAt(t, p.ramp_duration_s, figure8Duration_s(p));
  const double th = w * g.s, dth = w * g.ds, ddth = w * g.dds, dddth = w * g.ddds;
  const double A = p.x_amplitude_m, B = p.y_amplitude_m;
  // f(th) = (A sin th, B/2 sin 2th) and its theta-derivatives.
  const Eigen::Vector3d f1(A * std::cos(th), B * std::cos(2 * th), 0);
  const Eigen::Vector3d f2(-A * std::sin(th), -2 * B * std::sin(2 * th), 0);
  const Eigen::Vector3d f3(-A * std::cos(th), -4 * B * std::cos(2 * th), 0);
  TrajectoryPoint out;
  out.position_m = p.start_m + Eigen::Vector3d(A * std::sin(th), 0.5 * B * std::sin(2 * th), p.altitude_m);
  out.velocity_mps = f1 * dth;
  out.acceleration_mps2 = f2 * dth * dth + f1 * ddth;
  out.jerk_mps3 = f3 * dth * dth * dth + 3.0 * f2 * dth * ddth + f1 * dddth;
  return out;
}

PolynomialTrajectory makeFigure8Trajectory(const Figure8Params& p) {
  const std::string reason = p.validate();
  if (!reason.empty()) throw std::invalid_argument("figure-8: " + reason);
  std::vector<PolynomialSegment> segments;
  const Eigen::Vector3d top = p.start_m + Eigen::Vector3d(0, 0, p.altitude_m);
  segments.push_back(PolynomialTrajectory::quinticRestToRest(p.start_m, top, 0, 0, p.takeoff_duration_s));
  if (p.hover_duration_s > 0)
    segments.push_back(PolynomialTrajectory::quinticRestToRest(top, top, 0, 0, p.hover_duration_s));
  const double duration = figure8Duration_s(p);
  const int knots = static_cast<int>(std::ceil(duration / p.knot_interval_s));
  const double dt = duration / knots;
  TrajectoryPoint previous = figure8Reference(p, 0.0);
  for (int k = 1; k <= knots; ++k) {
    TrajectoryPoint next = figure8Reference(p, k * dt);
    if (k == knots) next.position_m = top;  // close the loop exactly (sin(2 pi n) rounding)
    PolynomialSegment s = PolynomialTrajectory::quinticHermite(previous, next, dt);
    // Exact C0 joins: the next segment starts from this one's evaluated end.
    for (int axis = 0; axis < 3; ++axis) s.position_coefficients[axis][0] = previous.position_m[axis];
    segments.push_back(s);
    previous = next;
  }
  if (p.hover_duration_s > 0)
    segments.push_back(PolynomialTrajectory::quinticRestToRest(top, top, 0, 0, p.hover_duration_s));
  const Eigen::Vector3d bottom = p.start_m - Eigen::Vector3d(0, 0, p.landing_overshoot_m);
  // A rest-to-rest quintic peaks at 15/8 of its mean speed.
  const double landing_duration = 1.875 * (top - bottom).norm() / p.landing_speed_mps;
  segments.push_back(PolynomialTrajectory::quinticRestToRest(top, bottom, 0, 0, landing_duration));
  return PolynomialTrajectory(p.start_time_s, std::move(segments));
}

Figure8Config loadFigure8Config(const YamlReader& r) {
  // validate()'s reasons name no key: the ranges here let the common mistakes name theirs.
  ConfigSchema schema;
  schema.number("start_time_s", ConfigRange::nonNegative()).required()
      .number("altitude_m", ConfigRange::positive()).required()
      .number("x_amplitude_m", ConfigRange::positive()).required()
      .number("y_amplitude_m", ConfigRange::nonNegative()).required()
      .number("peak_speed_mps", {0.0, 10.0, true, false}).required()
      .number("ramp_duration_s", ConfigRange::positive()).required()
      .number("takeoff_duration_s", ConfigRange::positive()).required()
      .number("hover_duration_s", ConfigRange::nonNegative()).required()
      .number("landing_speed_mps", ConfigRange::positive()).required()
      .number("landing_overshoot_m", ConfigRange::nonNegative()).required()
      .number("knot_interval_s", ConfigRange::positive()).required();
  schema.integer("loops", ConfigRange::atLeast(1)).required().number("time_limit_s", ConfigRange::positive()).required();
  schema.check(r);
  Figure8Config c;
  Figure8Params& p = c.flight;
  p.start_time_s = r.getDouble("start_time_s");
  p.altitude_m = r.getDouble("altitude_m");
  p.x_amplitude_m = r.getDouble("x_amplitude_m");
  p.y_amplitude_m = r.getDouble("y_amplitude_m");
  p.peak_speed_mps = r.getDouble("peak_speed_mps");
  p.loops = r.getInt("loops");
  p.ramp_duration_s = r.getDouble("ramp_duration_s");
  p.takeoff_duration_s = r.getDouble("takeoff_duration_s");
  p.hover_duration_s = r.getDouble("hover_duration_s");
  p.landing_speed_mps = r.getDouble("landing_speed_mps");
  p.landing_overshoot_m = r.getDouble("landing_overshoot_m");
  p.knot_interval_s = r.getDouble("knot_interval_s");
  c.time_limit_s = r.getDouble("time_limit_s");
  r.throwIfInvalid(p.validate());
  return c;
}

}  // namespace agri_fly
