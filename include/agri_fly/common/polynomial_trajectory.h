#pragma once
// Piecewise polynomial trajectories in world frame: the planner's output and the controller's
// input (and the payload of agri_fly/PolynomialTrajectory). Each segment holds per-axis
// coefficients in ascending powers of the time since the segment began.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace agri_fly {

/// Position and derivatives of a trajectory at one instant (world frame, SI units).
struct TrajectoryPoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk_mps3 = Eigen::Vector3d::Zero();
  Eigen::Vector3d snap_mps4 = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
};

/// One segment: p(tau) = sum_k c[k] tau^k for tau in [0, duration_s].
struct PolynomialSegment {
  double duration_s = 0.0;
  std::array<std::vector<double>, 3> position_coefficients;  ///< x, y, z; ascending powers [m, m/s, ...]
  std::vector<double> yaw_coefficients;                      ///< ascending powers [rad, rad/s, ...]; may be empty
};

/// Evaluates the d-th derivative of sum_k c[k] t^k at t.
double evaluatePolynomial(const std::vector<double>& coefficients, double t, int derivative);

class PolynomialTrajectory {
 public:
  PolynomialTrajectory() = default;
  /// start_time_s is absolute (simulated) time of the first segment's tau = 0.
  PolynomialTrajectory(double start_time_s, std::vector<PolynomialSegment> segments);

  double startTime() const { return start_time_s_; }
  double duration() const { return duration_s_; }
  double endTime() const { return start_time_s_ + duration_s_; }
  bool empty() const { return segments_.empty(); }
  const std::vector<PolynomialSegment>& segments() const { return segments_; }

  /// State at absolute time t_s. Before the start it returns the start point at rest; after the
  /// end it holds the final position and yaw with zero derivatives ("hold at the end").
  TrajectoryPoint evaluate(double t_s) const;

  /// Returns an empty string if usable, else the reason (no segments, non-positive or NaN
  /// duration, non-finite coefficient, segments that do not join in position).
  std::string validate(double join_tolerance_m = 1e-6) const;

  /// The rest-to-rest quintic from a to b (zero velocity and acceleration at
  /// both ends) lasting duration_s, with yaw interpolated the same way.
  static PolynomialSegment quinticRestToRest(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double yaw_a,
                                             double yaw_b, double duration_s);
  /// The quintic matching position, velocity and acceleration at both ends (Hermite).
  static PolynomialSegment quinticHermite(const TrajectoryPoint& a, const TrajectoryPoint& b, double duration_s);

 private:
  double start_time_s_ = 0.0;
  double duration_s_ = 0.0;
  std::vector<PolynomialSegment> segments_;
};

/// Coefficients (ascending) of the quintic with p, v, a given at tau=0 and tau=T.
std::vector<double> quinticCoefficients(double p0, double v0, double a0, double p1, double v1, double a1, double T);

}  // namespace agri_fly
