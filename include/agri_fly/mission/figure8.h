#pragma once
// The figure-8 demo flight: take off, fly a figure-8 (x = A sin(th), y = B/2 sin(2 th)) with a
// smooth speed ramp in and out, hover, land. Returned as one PolynomialTrajectory that any
// controller can track, so the demo needs no planner.
#include <Eigen/Core>
#include <string>

#include "agri_fly/common/polynomial_trajectory.h"

namespace agri_fly {

struct Figure8Params {
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();  ///< where the vehicle rests before take-off
  double start_time_s = 1.0;        ///< absolute time take-off begins
  double altitude_m = 2.0;          ///< figure-8 height above the start
  double x_amplitude_m = 3.0;       ///< A
  double y_amplitude_m = 2.0;       ///< B (the lobes reach +-B/2)
  double peak_speed_mps = 2.0;      ///< speed at the crossing point, the fastest point of the curve
  int loops = 1;
  double ramp_duration_s = 2.0;     ///< speed ramp in and out of the figure-8
  double takeoff_duration_s = 3.0;
  double hover_duration_s = 1.0;    ///< before and after the figure-8
  double landing_speed_mps = 0.5;   ///< peak descent speed
  double landing_overshoot_m = 0.15;  ///< the reference ends this far below the start so the vehicle settles
  double knot_interval_s = 0.2;     ///< quintic Hermite knots along the figure-8

  std::string validate() const;
};

class YamlReader;

/// config/figure8.yaml: the flight and the run's time limit.
struct Figure8Config {
  Figure8Params flight;        ///< start_m is left at zero: the node sets it from the airframe
  double time_limit_s = 60.0;  ///< sim seconds; the run fails if it has not landed by then
};
/// Reads a figure-8 file (every Figure8Params key and time_limit_s required). Throws ConfigError.
Figure8Config loadFigure8Config(const YamlReader& reader);

/// The whole demo flight. Throws std::invalid_argument if params.validate() fails.
PolynomialTrajectory makeFigure8Trajectory(const Figure8Params& params);

/// The analytic (un-interpolated) figure-8 part at time t since the figure-8 began, for tests.
TrajectoryPoint figure8Reference(const Figure8Params& params, double t_since_start_s);
/// Duration of the figure-8 part (ramps included) [s].
double figure8Duration_s(const Figure8Params& params);

}  // namespace agri_fly
