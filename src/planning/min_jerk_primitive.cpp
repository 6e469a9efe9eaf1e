#include "agri_fly/planning/min_jerk_primitive.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace agri_fly {

const char* toString(InputFeasibility result) {
  switch (result) {
    case InputFeasibility::Feasible: return "Feasible";
    case InputFeasibility::Indeterminable: return "Indeterminable";
    case InputFeasibility::ThrustHigh: return "ThrustHigh";
    case InputFeasibility::ThrustLow: return "ThrustLow";
    case InputFeasibility::Rates: return "Rates";
  }
  return "?";
}

std::string InputLimits::validate() const {
  std::ostringstream why;
  if (!(min_thrust_mps2 >= 0.0)) why << "min_thrust_mps2 must be >= 0 (got " << min_thrust_mps2 << ")";
  else if (!(max_thrust_mps2 > min_thrust_mps2) || !std::isfinite(max_thrust_mps2))
    why << "max_thrust_mps2 must be finite and > min_thrust_mps2 (got " << max_thrust_mps2 << ")";
  else if (!(max_body_rate_radps > 0.0) || !std::isfinite(max_body_rate_radps))
    why << "max_body_rate_radps must be finite and > 0 (got " << max_body_rate_radps << ")";
  else if (!(min_section_s > 0.0) || !std::isfinite(min_section_s))
    why << "min_section_s must be finite and > 0 (got " << min_section_s << ")";
  return why.str();
}

void MinJerkPrimitive::reset(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& g) {
  for (int i = 0; i < 3; ++i) {
    p0_[i] = p[i];
    v0_[i] = v[i];
    a0_[i] = a[i];
    pos_fixed_[i] = vel_fixed_[i] = acc_fixed_[i] = false;
    alpha_[i] = beta_[i] = gamma_[i] = 0.0;
  }
  gravity_ = g;
  duration_s_ = 0.0;
}

void MinJerkPrimitive::setGoalPosition(const Eigen::Vector3d& p) {
  for (int i = 0; i < 3; ++i) setGoalPositionAxis(i, p[i]);
}
void MinJerkPrimitive::setGoalVelocity(const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) setGoalVelocityAxis(i, v[i]);
}
void MinJerkPrimitive::setGoalAcceleration(const Eigen::Vector3d& a) {
  for (int i = 0; i < 3; ++i) setGoalAccelerationAxis(i, a[i]);
}
void MinJerkPrimitive::setGoalPositionAxis(int axis, double value, bool fixed) {
  pf_[axis] = value;
  pos_fixed_[axis] = fixed;
}
void MinJerkPrimitive::setGoalVelocityAxis(int axis, double value, bool fixed) {
  vf_[axis] = value;
  vel_fixed_[axis] = fixed;
}
void MinJerkPrimitive::setGoalAccelerationAxis(int axis, double value, bool fixed) {
  af_[axis] = value;
  acc_fixed_[axis] = fixed;
}

void MinJerkPrimitive::generate(double T) {
  duration_s_ = T;
  // Inverse powers once: divisions dominate otherwise (this runs millions of times per second).
  const double i1 = 1.0 / T, i2 = i1 * i1, i3 = i2 * i1, i4 = i3 * i1, i5 = i4 * i1;
  const double T2 = T * T;
  for (int i = 0; i < 3; ++i) {
    // Residuals of the end conditions after the free motion from the initial state. The jerk
    // polynomial's three coefficients follow from the fixed end values plus, for every free one,
    // the transversality condition (free a_f: jerk(T)=0; free v_f: snap(T)=0; free p_f: crackle=0).
    const double dp = pf_[i] - p0_[i] - v0_[i] * T - 0.5 * a0_[i] * T2;
    const double dv = vf_[i] - v0_[i] - a0_[i] * T;
    const double da = af_[i] - a0_[i];
    const int mask = (pos_fixed_[i] ? 4 : 0) | (vel_fixed_[i] ? 2 : 0) | (acc_fixed_[i] ? 1 : 0);
    double al = 0, be = 0, ga = 0;
    switch (mask) {
      case 7:  // p, v, a fixed
        al = 60.0 * (T2 * da - 6.0 * T * dv + 12.0 * dp) * i5;
        be = -24.0 * (T2 * da - 7.0 * T * dv + 15.0 * dp) * i4;
        ga = 3.0 * (T2 * da - 8.0 * T * dv + 20.0 * dp) * i3;
        break;
      case 6:  // p, v fixed
        al = -40.0 * (3.0 * T * dv - 8.0 * dp) * i5;
        be = 8.0 * (9.0 * T * dv - 25.0 * dp) * i4;
        ga = -4.0 * (3.0 * T * dv - 10.0 * dp) * i3;
        break;
      case 5:  // p, a fixed
        al = -7.5 * (T2 * da - 6.0 * dp) * i5;
        be = 7.5 * (T2 * da - 6.0 * dp) * i4;
        ga = -1.5 * (T2 * da - 10.0 * dp) * i3;
        break;
      case 4:  // p fixed
        al = 20.0 * dp * i5;
        be = -20.0 * dp * i4;
        ga = 10.0 * dp * i3;
        break;
      case 3:  // v, a fixed
        be = 6.0 * (T * da - 2.0 * dv) * i3;
        ga = -2.0 * (T * da - 3.0 * dv) * i2;
        break;
      case 2:  // v fixed
        be = -3.0 * dv * i3;
        ga = 3.0 * dv * i2;
        break;
      case 1:  // a fixed
        ga = da * i1;
        break;
      default:  // nothing fixed: keep the initial acceleration
        break;
    }
    alpha_[i] = al;
    beta_[i] = be;
    gamma_[i] = ga;
  }
}

double MinJerkPrimitive::axisCost(int i) const {
  const double T = duration_s_, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double a = alpha_[i], b = beta_[i], g = gamma_[i];
  return g * g * T + b * g * T2 + (b * b + a * g) * T3 / 3.0 + a * b * T4 / 4.0 + a * a * T5 / 20.0;
}

double MinJerkPrimitive::cost() const {
  const double T = duration_s_, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double a = alpha_[i], b = beta_[i], g = gamma_[i];
    sum += g * g * T + b * g * T2 + (b * b + a * g) * T3 * (1.0 / 3.0) + a * b * T4 * 0.25 + a * a * T5 * 0.05;
  }
  return sum;
}

Eigen::Vector3d MinJerkPrimitive::position(double t) const {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i)
    out[i] = p0_[i] + t * (v0_[i] + t * (a0_[i] / 2 + t * (gamma_[i] / 6 + t * (beta_[i] / 24 + t * alpha_[i] / 120))));
  return out;
}
Eigen::Vector3d MinJerkPrimitive::velocity(double t) const {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i)
    out[i] = v0_[i] + t * (a0_[i] + t * (gamma_[i] / 2 + t * (beta_[i] / 6 + t * alpha_[i] / 24)));
  return out;
}
Eigen::Vector3d MinJerkPrimitive::acceleration(double t) const {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = a0_[i] + t * (gamma_[i] + t * (beta_[i] / 2 + t * alpha_[i] / 6));
  return out;
}
Eigen::Vector3d MinJerkPrimitive::jerk(double t) const {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = gamma_[i] + t * (beta_[i] + t * alpha_[i] / 2);
  return out;
}
Eigen::Vector3d MinJerkPrimitive::snap(double t) const {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = beta_[i] + t * alpha_[i];
  return out;
}
double MinJerkPrimitive::thrust(double t) const { return (acceleration(t) - gravity_).norm(); }
double MinJerkPrimitive::bodyRate(double t) const {
  const Eigen::Vector3d f = acceleration(t) - gravity_;
  const double fn = f.norm();
  if (fn <= 0.0) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d j = jerk(t);
  // |f x j| / |f|^2 = |n x j| / |f|, n the thrust direction.
  const Eigen::Vector3d c(f.y() * j.z() - f.z() * j.y(), f.z() * j.x() - f.x() * j.z(), f.x() * j.y() - f.y() * j.x());
  return c.norm() / (fn * fn);
}

void MinJerkPrimitive::positionCoefficients(int i, double c[6]) const {
  c[0] = p0_[i];
  c[1] = v0_[i];
  c[2] = a0_[i] / 2;
  c[3] = gamma_[i] / 6;
  c[4] = beta_[i] / 24;
  c[5] = alpha_[i] / 120;
}

namespace {

// Per-axis bounds of a cubic a(t) = a0 + g t + b t^2/2 + al t^3/6 (minus gravity) on [t1, t2],
// and of |jerk| (jerk = g + b t + al t^2/2): extrema are at the ends or where the derivative is 0.
inline void axisBounds(double a0, double ga, double be, double al, double grav, double t1, double t2, double& amin,
                       double& amax, double& jmax_sq) {
  auto acc = [&](double t) { return a0 + t * (ga + t * (be / 2 + t * al / 6)) - grav; };
  auto jrk = [&](double t) { return ga + t * (be + t * al / 2); };
  double v1 = acc(t1), v2 = acc(t2);
  amin = std::min(v1, v2);
  amax = std::max(v1, v2);
  const double j1 = jrk(t1), j2 = jrk(t2);
  jmax_sq = std::max(j1 * j1, j2 * j2);
  // Roots of the jerk (stationary points of the acceleration).
  const double qa = al / 2, qb = be, qc = ga;
  double roots[2];
  int n = 0;
  if (std::abs(qa) > 1e-12) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      roots[n++] = (-qb + s) / (2 * qa);
      roots[n++] = (-qb - s) / (2 * qa);
    }
    const double tv = -qb / (2 * qa);  // vertex of the jerk parabola
    if (tv > t1 && tv < t2) {
      const double jv = jrk(tv);
      jmax_sq = std::max(jmax_sq, jv * jv);
    }
  } else if (std::abs(qb) > 1e-12) {
    roots[n++] = -qc / qb;
  }
  for (int k = 0; k < n; ++k) {
    if (roots[k] > t1 && roots[k] < t2) {
      const double v = acc(roots[k]);
      amin = std::min(amin, v);
      amax = std::max(amax, v);
    }
  }
}

}  // namespace

InputFeasibility MinJerkPrimitive::checkInputFeasibility(const InputLimits& limits) const {
  return checkSection(limits, 0.0, duration_s_);
}

InputFeasibility MinJerkPrimitive::checkSection(const InputLimits& lim, double t1, double t2) const {
  const double fmin_sq = lim.min_thrust_mps2 * lim.min_thrust_mps2;
  const double fmax_sq = lim.max_thrust_mps2 * lim.max_thrust_mps2;
  const double wmax_sq = lim.max_body_rate_radps * lim.max_body_rate_radps;
  // The section's end points give definite answers for the thrust.
  const Eigen::Vector3d f1 = acceleration(t1) - gravity_, f2 = acceleration(t2) - gravity_;
  const double f1s = f1.squaredNorm(), f2s = f2.squaredNorm();
  if (std::max(f1s, f2s) > fmax_sq) return InputFeasibility::ThrustHigh;
  if (std::min(f1s, f2s) < fmin_sq) return InputFeasibility::ThrustLow;

  double lo_sq = 0, hi_sq = 0, j_sq = 0;
  for (int i = 0; i < 3; ++i) {
    double amin, amax, jm;
    axisBounds(a0_[i], gamma_[i], beta_[i], alpha_[i], gravity_[i], t1, t2, amin, amax, jm);
    const double s1 = amin * amin, s2 = amax * amax;
    hi_sq += std::max(s1, s2);
    if (amin * amax > 0) lo_sq += std::min(s1, s2);  // no sign change: |f_i| >= min(|amin|,|amax|)
    j_sq += jm;
  }
  if (hi_sq < fmin_sq) return InputFeasibility::ThrustLow;
  if (lo_sq > fmax_sq) return InputFeasibility::ThrustHigh;
  // |omega_xy| <= |jerk| / |f|: bounded by jmax / fmin over the section.
  if (lo_sq >= fmin_sq && hi_sq <= fmax_sq && j_sq <= wmax_sq * lo_sq) return InputFeasibility::Feasible;

  // Undecided. The exact rate at the ends can still prove a violation.
  if (bodyRate(t1) > lim.max_body_rate_radps || bodyRate(t2) > lim.max_body_rate_radps) return InputFeasibility::Rates;
  const double tm = 0.5 * (t1 + t2);
  if (tm - t1 < lim.min_section_s) return InputFeasibility::Indeterminable;
  const InputFeasibility first = checkSection(lim, t1, tm);
  if (first != InputFeasibility::Feasible) return first;
  return checkSection(lim, tm, t2);
}

void quinticToBernstein(const double c[6], double t1, double t2, double b[6]) {
  // Taylor shift to t1 (repeated synthetic division), then scale to s in [0, 1].
  double q[6] = {c[0], c[1], c[2], c[3], c[4], c[5]};
  for (int i = 0; i < 5; ++i)
    for (int k = 4; k >= i; --k) q[k] += t1 * q[k + 1];
  const double h = t2 - t1;
  double hk = h;
  for (int k = 1; k < 6; ++k, hk *= h) q[k] *= hk;
  // Power -> Bernstein: b_i = sum_{j<=i} C(i,j)/C(5,j) q_j.
  b[0] = q[0];
  b[1] = q[0] + q[1] / 5;
  b[2] = q[0] + 2 * q[1] / 5 + q[2] / 10;
  b[3] = q[0] + 3 * q[1] / 5 + 3 * q[2] / 10 + q[3] / 10;
  b[4] = q[0] + 4 * q[1] / 5 + 6 * q[2] / 10 + 4 * q[3] / 10 + q[4] / 5;
  b[5] = q[0] + q[1] + q[2] + q[3] + q[4] + q[5];
}

namespace {
// Proves b(s) >= 0 on [0,1] by the convex hull property, subdividing up to `depth` times.
bool bernsteinNonNegative(const double b[6], int depth) {
  double lo = b[0];
  for (int i = 1; i < 6; ++i) lo = std::min(lo, b[i]);
  if (lo >= 0) return true;
  if (b[0] < 0 || b[5] < 0 || depth == 0) return false;
  double left[6], right[6], w[6] = {b[0], b[1], b[2], b[3], b[4], b[5]};
  for (int r = 0; r < 6; ++r) {  // de Casteljau at s = 1/2
    left[r] = w[0];
    right[5 - r] = w[5 - r];
    for (int k = 0; k < 5 - r; ++k) w[k] = 0.5 * (w[k] + w[k + 1]);
  }
  return bernsteinNonNegative(left, depth - 1) && bernsteinNonNegative(right, depth - 1);
}
}  // namespace

bool MinJerkPrimitive::velocityWithin(double max_mps) const {
  for (int i = 0; i < 3; ++i) {
    // v_i(t) as a quintic (top coefficient 0); check max - v >= 0 and max + v >= 0.
    const double v[6] = {v0_[i], a0_[i], gamma_[i] / 2, beta_[i] / 6, alpha_[i] / 24, 0.0};
    double upper[6], lower[6];
    for (int k = 0; k < 6; ++k) {
      upper[k] = -v[k];
      lower[k] = v[k];
    }
    upper[0] += max_mps;
    lower[0] += max_mps;
    double b[6];
    quinticToBernstein(upper, 0.0, duration_s_, b);
    if (!bernsteinNonNegative(b, 3)) return false;
    quinticToBernstein(lower, 0.0, duration_s_, b);
    if (!bernsteinNonNegative(b, 3)) return false;
  }
  return true;
}

bool MinJerkPrimitive::inHalfSpace(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const {
  return inHalfSpace(point, normal, 0.0, duration_s_);
}

bool MinJerkPrimitive::inHalfSpace(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double t1,
                                   double t2) const {
  double c[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    double ci[6];
    positionCoefficients(i, ci);
    for (int k = 0; k < 6; ++k) c[k] += normal[i] * ci[k];
  }
  c[0] -= normal.dot(point);
  double b[6];
  quinticToBernstein(c, t1, t2, b);
  return bernsteinNonNegative(b, 8);
}

}  // namespace agri_fly
