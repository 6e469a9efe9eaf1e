#pragma once
// Per-axis minimum-jerk motion primitives of fixed duration (Mueller, Hehn & D'Andrea, T-RO 2015),
// written from the paper's closed-form solution, with the recursive input-feasibility test and a
// position half-space test. All quantities are in one inertial-enough frame chosen by the caller
// (the planner uses the camera optical frame); gravity is given in that frame.
//
// The hot loop of the depth planner builds millions of these: the class holds no heap memory,
// reset()/generate()/cost() are a few dozen flops and never allocate.
#include <Eigen/Core>
#include <string>

#include "agri_fly/common/physical_constants.h"

namespace agri_fly {

/// Outcome of the input-feasibility test, ordered as in Mueller et al.
enum class InputFeasibility {
  Feasible,        ///< proven: thrust within bounds and body rates below the bound everywhere
  Indeterminable,  ///< could not decide before sections got shorter than the minimum
  ThrustHigh,      ///< proven: thrust above the maximum somewhere
  ThrustLow,       ///< proven: thrust below the minimum somewhere
  Rates            ///< proven: body rate (roll/pitch part) above the bound somewhere
};
const char* toString(InputFeasibility result);

/// Bounds of the input-feasibility test.
struct InputLimits {
  double min_thrust_mps2 = 5.0;       ///< mass-normalised collective thrust lower bound [m/s^2]
  double max_thrust_mps2 = 30.0;      ///< upper bound [m/s^2]
  double max_body_rate_radps = 20.0;  ///< bound on |omega| (roll/pitch part) [rad/s]
  double min_section_s = 0.02;        ///< stop bisecting below this section length [s]
  /// "" when usable, else the reason.
  std::string validate() const;
};

class MinJerkPrimitive {
 public:
  MinJerkPrimitive() = default;

  /// Starts a new primitive from position [m], velocity [m/s] and acceleration [m/s^2];
  /// gravity [m/s^2] (e.g. (0,0,-9.81) in ENU) only matters for the feasibility test. Clears all
  /// end constraints (everything free) until set again.
  void reset(const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_mps,
             const Eigen::Vector3d& acceleration_mps2, const Eigen::Vector3d& gravity_mps2);

  /// Fixes the end position [m] (all three axes).
  void setGoalPosition(const Eigen::Vector3d& position_m);
  /// Fixes the end velocity [m/s].
  void setGoalVelocity(const Eigen::Vector3d& velocity_mps);
  /// Fixes the end acceleration [m/s^2].
  void setGoalAcceleration(const Eigen::Vector3d& acceleration_mps2);
  /// Per-axis variants: fixes (or, with fixed = false, frees) one axis' end value.
  void setGoalPositionAxis(int axis, double value_m, bool fixed = true);
  void setGoalVelocityAxis(int axis, double value_mps, bool fixed = true);
  void setGoalAccelerationAxis(int axis, double value_mps2, bool fixed = true);

  /// Solves the per-axis minimum-jerk problems for duration_s > 0 in closed form. Free end
  /// values come out at their optimal (natural) value.
  void generate(double duration_s);

  double duration() const { return duration_s_; }
  /// Integral of |jerk|^2 over [0, duration] [m^2/s^5], closed form.
  double cost() const;
  /// Cost of one axis [m^2/s^5].
  double axisCost(int axis) const;

  /// State at time t_s in [0, duration] (extrapolates the polynomial outside).
  Eigen::Vector3d position(double t_s) const;
  Eigen::Vector3d velocity(double t_s) const;
  Eigen::Vector3d acceleration(double t_s) const;
  Eigen::Vector3d jerk(double t_s) const;
  /// Snap [m/s^4] and crackle (constant) [m/s^5].
  Eigen::Vector3d snap(double t_s) const;
  /// Mass-normalised thrust |a - g| [m/s^2] at t_s.
  double thrust(double t_s) const;
  /// Roll/pitch body rate |n x j| / |a - g| [rad/s] needed at t_s (the yaw rate is free).
  double bodyRate(double t_s) const;
  const Eigen::Vector3d& gravity() const { return gravity_; }

  /// Ascending power-basis coefficients of axis `axis` (6 values, [m, m/s, m/s^2 / 2, ...]).
  /// Inline with products instead of divisions: the collision checker fetches them per candidate.
  void positionCoefficients(int axis, double out[6]) const {
    out[0] = p0_[axis];
    out[1] = v0_[axis];
    out[2] = 0.5 * a0_[axis];
    out[3] = gamma_[axis] * (1.0 / 6.0);
    out[4] = beta_[axis] * (1.0 / 24.0);
    out[5] = alpha_[axis] * (1.0 / 120.0);
  }

  /// Recursive input-feasibility test over the whole duration: never Feasible when the thrust or
  /// body rate bound is violated anywhere (the test is conservative).
  InputFeasibility checkInputFeasibility(const InputLimits& limits) const;

  /// True if the whole primitive (times [t_begin_s, t_end_s], default all) stays in the closed
  /// half space normal . (p - point) >= 0 (normal need not be unit). Conservative: false when it
  /// cannot be proven (Bernstein hull test with bounded subdivision).
  bool inHalfSpace(const Eigen::Vector3d& point_m, const Eigen::Vector3d& normal) const;
  /// True if every velocity component stays within [-max_mps, max_mps] over the whole duration.
  /// Conservative like inHalfSpace (Bernstein hull of each component, bounded subdivision).
  bool velocityWithin(double max_mps) const;
  /// True if the speed |v(t)| stays <= max_mps over the whole duration [m/s]. Conservative: the
  /// velocity lies in the convex hull of its Bernstein control points and the norm is convex, so
  /// the largest control-point norm bounds it (bounded subdivision where that is undecided).
  bool speedWithin(double max_mps) const;
  bool inHalfSpace(const Eigen::Vector3d& point_m, const Eigen::Vector3d& normal, double t_begin_s,
                   double t_end_s) const;

 private:
  // Per axis: p(t) = p0 + v0 t + a0 t^2/2 + gamma t^3/6 + beta t^4/24 + alpha t^5/120.
  double p0_[3] = {0, 0, 0}, v0_[3] = {0, 0, 0}, a0_[3] = {0, 0, 0};
  double pf_[3] = {0, 0, 0}, vf_[3] = {0, 0, 0}, af_[3] = {0, 0, 0};
  bool pos_fixed_[3] = {false, false, false}, vel_fixed_[3] = {false, false, false},
       acc_fixed_[3] = {false, false, false};
  double alpha_[3] = {0, 0, 0}, beta_[3] = {0, 0, 0}, gamma_[3] = {0, 0, 0};
  double duration_s_ = 0.0;
  Eigen::Vector3d gravity_ = Eigen::Vector3d(0, 0, -kGravity);
};

/// Helpers shared with the pyramid collision checker. A quintic in power basis c[0..5] restricted
/// to [t1, t2] and re-parametrised on s in [0, 1] has Bernstein coefficients `out` (6 values);
/// their convex hull bounds the polynomial on the section. Inline: the collision checker runs it
/// a few times per candidate.
inline void quinticToBernstein(const double c[6], double t1, double t2, double out[6]) {
  // Taylor shift to t1 (repeated synthetic division; sections starting at 0 skip it), then scale
  // to s in [0, 1].
  double q[6] = {c[0], c[1], c[2], c[3], c[4], c[5]};
  if (t1 != 0.0)
    for (int i = 0; i < 5; ++i)
      for (int k = 4; k >= i; --k) q[k] += t1 * q[k + 1];
  const double h = t2 - t1;
  double hk = h;
  for (int k = 1; k < 6; ++k, hk *= h) q[k] *= hk;
  // Power -> Bernstein: b_i = sum_{j<=i} C(i,j)/C(5,j) q_j (products, not divisions: this is hot).
  out[0] = q[0];
  out[1] = q[0] + 0.2 * q[1];
  out[2] = q[0] + 0.4 * q[1] + 0.1 * q[2];
  out[3] = q[0] + 0.6 * q[1] + 0.3 * q[2] + 0.1 * q[3];
  out[4] = q[0] + 0.8 * q[1] + 0.6 * q[2] + 0.4 * q[3] + 0.2 * q[4];
  out[5] = q[0] + q[1] + q[2] + q[3] + q[4] + q[5];
}

}  // namespace agri_fly
