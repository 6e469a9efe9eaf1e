#include "agri_fly/common/polynomial_trajectory.h"

#include <algorithm>
#include <cmath>

namespace agri_fly {

double evaluatePolynomial(const std::vector<double>& c, double t, int derivative) {
  // Horner on the differentiated coefficients: sum_{k>=d} c_k k!/(k-d)! t^(k-d).
  double result = 0.0;
  for (int k = static_cast<int>(c.size()) - 1; k >= derivative; --k) {
    double factor = 1.0;
    for (int j = 0; j < derivative; ++j) factor *= (k - j);
    result = result * t + c[k] * factor;
  }
  return result;
}

std::vector<double> quinticCoefficients(double p0, double v0, double a0, double p1, double v1, double a1, double T) {
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double c0 = p0, c1 = v0, c2 = 0.5 * a0;
  // Remaining three coefficients solve the end conditions; closed form of the 3x3 system.
  const double dp = p1 - (c0 + c1 * T + c2 * T2);
  const double dv = v1 - (c1 + 2.0 * c2 * T);
  const double da = a1 - (2.0 * c2);
  const double c3 = (10.0 * dp - 4.0 * dv * T + 0.5 * da * T2) / T3;
  const double c4 = (-15.0 * dp + 7.0 * dv * T - da * T2) / T4;
  const double c5 = (6.0 * dp - 3.0 * dv * T + 0.5 * da * T2) / T5;
  return {c0, c1, c2, c3, c4, c5};
}

PolynomialTrajectory::PolynomialTrajectory(double start_time_s, std::vector<PolynomialSegment> segments)
    : start_time_s_(start_time_s), segments_(std::move(segments)) {
  for (const auto& s : segments_) duration_s_ += s.duration_s;
}

TrajectoryPoint PolynomialTrajectory::evaluate(double t_s) const {
  TrajectoryPoint p;
  if (segments_.empty()) return p;
  double tau = t_s - start_time_s_;
  bool hold = false;
  std::size_t index = 0;
  if (tau <= 0.0) {
    tau = 0.0;
    hold = true;
  } else {
    while (index + 1 < segments_.size() && tau > segments_[index].duration_s) {
      tau -= segments_[index].duration_s;
      ++index;
    }
    if (tau >= segments_[index].duration_s) {
      tau = segments_[index].duration_s;
      hold = index + 1 == segments_.size();
    }
  }
  const PolynomialSegment& s = segments_[index];
  for (int axis = 0; axis < 3; ++axis) {
    const auto& c = s.position_coefficients[axis];
    p.position_m[axis] = evaluatePolynomial(c, tau, 0);
    if (!hold) {
      p.velocity_mps[axis] = evaluatePolynomial(c, tau, 1);
      p.acceleration_mps2[axis] = evaluatePolynomial(c, tau, 2);
      p.jerk_mps3[axis] = evaluatePolynomial(c, tau, 3);
      p.snap_mps4[axis] = evaluatePolynomial(c, tau, 4);
    }
  }
  if (!s.yaw_coefficients.empty()) {
    p.yaw_rad = evaluatePolynomial(s.yaw_coefficients, tau, 0);
    if (!hold) p.yaw_rate_radps = evaluatePolynomial(s.yaw_coefficients, tau, 1);
  }
  return p;
}

std::string PolynomialTrajectory::validate(double join_tolerance_m) const {
  if (segments_.empty()) return "trajectory has no segments";
  if (!std::isfinite(start_time_s_)) return "start time is not finite";
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const auto& s = segments_[i];
    const std::string where = "segment " + std::to_string(i) + ": ";
    if (!(s.duration_s > 0.0) || !std::isfinite(s.duration_s)) return where + "duration must be positive and finite";
    for (int axis = 0; axis < 3; ++axis) {
      if (s.position_coefficients[axis].empty()) return where + "axis " + std::to_string(axis) + " has no coefficients";
      for (double c : s.position_coefficients[axis])
        if (!std::isfinite(c)) return where + "non-finite coefficient";
    }
    for (double c : s.yaw_coefficients)
      if (!std::isfinite(c)) return where + "non-finite yaw coefficient";
    if (i > 0) {
      const auto& prev = segments_[i - 1];
      for (int axis = 0; axis < 3; ++axis) {
        const double end = evaluatePolynomial(prev.position_coefficients[axis], prev.duration_s, 0);
        const double begin = evaluatePolynomial(s.position_coefficients[axis], 0.0, 0);
        if (std::abs(end - begin) > join_tolerance_m) return where + "does not start where the previous segment ends";
      }
    }
  }
  return "";
}

PolynomialSegment PolynomialTrajectory::quinticRestToRest(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                          double yaw_a, double yaw_b, double duration_s) {
  PolynomialSegment s;
  s.duration_s = duration_s;
  for (int axis = 0; axis < 3; ++axis)
    s.position_coefficients[axis] = quinticCoefficients(a[axis], 0, 0, b[axis], 0, 0, duration_s);
  s.yaw_coefficients = quinticCoefficients(yaw_a, 0, 0, yaw_b, 0, 0, duration_s);
  return s;
}

PolynomialSegment PolynomialTrajectory::quinticHermite(const TrajectoryPoint& a, const TrajectoryPoint& b,
                                                       double duration_s) {
  PolynomialSegment s;
  s.duration_s = duration_s;
  for (int axis = 0; axis < 3; ++axis)
    s.position_coefficients[axis] =
        quinticCoefficients(a.position_m[axis], a.velocity_mps[axis], a.acceleration_mps2[axis], b.position_m[axis],
                            b.velocity_mps[axis], b.acceleration_mps2[axis], duration_s);
  s.yaw_coefficients = quinticCoefficients(a.yaw_rad, a.yaw_rate_radps, 0, b.yaw_rad, b.yaw_rate_radps, 0, duration_s);
  return s;
}

}  // namespace agri_fly
