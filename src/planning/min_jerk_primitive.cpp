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


namespace {

// What the recursive feasibility test needs of one primitive, computed once rather than on
// every section: per axis the thrust component f_i(t) = a_i(t) - g_i (a cubic), the jerk (a
// quadratic), the times where f_i is stationary (roots of the jerk) and where |jerk_i| may peak
// (the vertex of the jerk parabola).
struct FeasibilityData {
  double f[3][4];  // f_i(t) = f[i][0] + t (f[i][1] + t (f[i][2] + t f[i][3]))
  double j[3][3];  // j_i(t) = j[i][0] + t (j[i][1] + t j[i][2])
  double stationary[3][2];
  int n_stationary[3];
  double vertex[3];
  bool has_vertex[3];
  double fmin_sq, fmax_sq, wmax_sq, wmax, min_section;
};

inline double thrustAxis(const FeasibilityData& d, int i, double t) {
  return d.f[i][0] + t * (d.f[i][1] + t * (d.f[i][2] + t * d.f[i][3]));
}
inline double jerkAxis(const FeasibilityData& d, int i, double t) {
  return d.j[i][0] + t * (d.j[i][1] + t * d.j[i][2]);
}

// Roll/pitch body rate |f x j| / |f|^2 at t (infinite where the thrust vanishes).
double bodyRateAt(const FeasibilityData& d, double t) {
  double f[3], j[3];
  for (int i = 0; i < 3; ++i) {
    f[i] = thrustAxis(d, i, t);
    j[i] = jerkAxis(d, i, t);
  }
  const double fn_sq = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
  if (!(fn_sq > 0.0)) return std::numeric_limits<double>::infinity();
  const double c0 = f[1] * j[2] - f[2] * j[1], c1 = f[2] * j[0] - f[0] * j[2], c2 = f[0] * j[1] - f[1] * j[0];
  return std::sqrt(c0 * c0 + c1 * c1 + c2 * c2) / fn_sq;
}

// Mueller et al.'s recursive test on [t1, t2]; f1, f2 are the thrust vectors at the ends (shared
// with the neighbouring sections, so each is evaluated once).
InputFeasibility feasibleSection(const FeasibilityData& d, double t1, double t2, const double f1[3], const double f2[3]) {
  const double f1s = f1[0] * f1[0] + f1[1] * f1[1] + f1[2] * f1[2];
  const double f2s = f2[0] * f2[0] + f2[1] * f2[1] + f2[2] * f2[2];
  // The section's end points give definite answers for the thrust.
  if (std::max(f1s, f2s) > d.fmax_sq) return InputFeasibility::ThrustHigh;
  if (std::min(f1s, f2s) < d.fmin_sq) return InputFeasibility::ThrustLow;
  double lo_sq = 0, hi_sq = 0, j_sq = 0;
  for (int i = 0; i < 3; ++i) {
    // Per-axis bounds of f_i and |j_i|: extrema are at the ends or where the derivative is 0.
    double amin = std::min(f1[i], f2[i]), amax = std::max(f1[i], f2[i]);
    for (int k = 0; k < d.n_stationary[i]; ++k) {
      const double t = d.stationary[i][k];
      if (t > t1 && t < t2) {
        const double v = thrustAxis(d, i, t);
        amin = std::min(amin, v);
        amax = std::max(amax, v);
      }
    }
    const double j1 = jerkAxis(d, i, t1), j2 = jerkAxis(d, i, t2);
    double jm = std::max(j1 * j1, j2 * j2);
    if (d.has_vertex[i] && d.vertex[i] > t1 && d.vertex[i] < t2) {
      const double jv = jerkAxis(d, i, d.vertex[i]);
      jm = std::max(jm, jv * jv);
    }
    const double s1 = amin * amin, s2 = amax * amax;
    hi_sq += std::max(s1, s2);
    if (amin * amax > 0) lo_sq += std::min(s1, s2);  // no sign change: |f_i| >= min(|amin|,|amax|)
    j_sq += jm;
  }
  if (hi_sq < d.fmin_sq) return InputFeasibility::ThrustLow;
  if (lo_sq > d.fmax_sq) return InputFeasibility::ThrustHigh;
  // |omega_xy| <= |jerk| / |f|: bounded by jmax / fmin over the section.
  if (lo_sq >= d.fmin_sq && hi_sq <= d.fmax_sq && j_sq <= d.wmax_sq * lo_sq) return InputFeasibility::Feasible;

  // Undecided. The exact rate at the ends can still prove a violation.
  if (bodyRateAt(d, t1) > d.wmax || bodyRateAt(d, t2) > d.wmax) return InputFeasibility::Rates;
  const double tm = 0.5 * (t1 + t2);
  if (tm - t1 < d.min_section) return InputFeasibility::Indeterminable;
  const double fm[3] = {thrustAxis(d, 0, tm), thrustAxis(d, 1, tm), thrustAxis(d, 2, tm)};
  const InputFeasibility first = feasibleSection(d, t1, tm, f1, fm);
  if (first != InputFeasibility::Feasible) return first;
  return feasibleSection(d, tm, t2, fm, f2);
}

}  // namespace

InputFeasibility MinJerkPrimitive::checkInputFeasibility(const InputLimits& lim) const {
  FeasibilityData d;
  d.fmin_sq = lim.min_thrust_mps2 * lim.min_thrust_mps2;
  d.fmax_sq = lim.max_thrust_mps2 * lim.max_thrust_mps2;
  d.wmax_sq = lim.max_body_rate_radps * lim.max_body_rate_radps;
  d.wmax = lim.max_body_rate_radps;
  d.min_section = lim.min_section_s;
  for (int i = 0; i < 3; ++i) {
    const double al = alpha_[i], be = beta_[i], ga = gamma_[i];
    d.f[i][0] = a0_[i] - gravity_[i];
    d.f[i][1] = ga;
    d.f[i][2] = 0.5 * be;
    d.f[i][3] = al * (1.0 / 6.0);
    d.j[i][0] = ga;
    d.j[i][1] = be;
    d.j[i][2] = 0.5 * al;
    // Roots of the jerk (stationary points of f_i) and the vertex of the jerk parabola.
    const double qa = 0.5 * al, qb = be, qc = ga;
    d.n_stationary[i] = 0;
    d.has_vertex[i] = false;
    if (std::abs(qa) > 1e-12) {
      const double disc = qb * qb - 4 * qa * qc;
      const double inv = 0.5 / qa;
      if (disc >= 0) {
        const double sq = std::sqrt(disc);
        d.stationary[i][0] = (-qb + sq) * inv;
        d.stationary[i][1] = (-qb - sq) * inv;
        d.n_stationary[i] = 2;
      }
      d.vertex[i] = -qb * inv;
      d.has_vertex[i] = true;
    } else if (std::abs(qb) > 1e-12) {
      d.stationary[i][0] = -qc / qb;
      d.n_stationary[i] = 1;
    }
  }
  const double f1[3] = {d.f[0][0], d.f[1][0], d.f[2][0]};
  const double f2[3] = {thrustAxis(d, 0, duration_s_), thrustAxis(d, 1, duration_s_), thrustAxis(d, 2, duration_s_)};
  return feasibleSection(d, 0.0, duration_s_, f1, f2);
}

namespace {
// Splits Bernstein coefficients at s = 1/2 (de Casteljau).
void halve(const double b[6], double left[6], double right[6]) {
  double w[6] = {b[0], b[1], b[2], b[3], b[4], b[5]};
  for (int r = 0; r < 6; ++r) {
    left[r] = w[0];
    right[5 - r] = w[5 - r];
    for (int k = 0; k < 5 - r; ++k) w[k] = 0.5 * (w[k] + w[k + 1]);
  }
}

// Proves b(s) >= 0 on [0,1] by the convex hull property, subdividing up to `depth` times.
bool bernsteinNonNegative(const double b[6], int depth) {
  double lo = b[0];
  for (int i = 1; i < 6; ++i) lo = std::min(lo, b[i]);
  if (lo >= 0) return true;
  if (b[0] < 0 || b[5] < 0 || depth == 0) return false;
  double left[6], right[6];
  halve(b, left, right);
  return bernsteinNonNegative(left, depth - 1) && bernsteinNonNegative(right, depth - 1);
}

// Proves lo <= b(s) <= hi on [0,1] the same way.
bool bernsteinWithin(const double b[6], double lo, double hi, int depth) {
  double mn = b[0], mx = b[0];
  for (int i = 1; i < 6; ++i) {
    mn = std::min(mn, b[i]);
    mx = std::max(mx, b[i]);
  }
  if (mn >= lo && mx <= hi) return true;
  if (b[0] < lo || b[0] > hi || b[5] < lo || b[5] > hi || depth == 0) return false;
  double left[6], right[6];
  halve(b, left, right);
  return bernsteinWithin(left, lo, hi, depth - 1) && bernsteinWithin(right, lo, hi, depth - 1);
}
}  // namespace

bool MinJerkPrimitive::velocityWithin(double max_mps) const {
  for (int i = 0; i < 3; ++i) {
    // v_i(t) as a quintic (top coefficient 0): one Bernstein form bounds it from both sides.
    const double v[6] = {v0_[i], a0_[i], 0.5 * gamma_[i], beta_[i] * (1.0 / 6.0), alpha_[i] * (1.0 / 24.0), 0.0};
    double b[6];
    quinticToBernstein(v, 0.0, duration_s_, b);
    if (!bernsteinWithin(b, -max_mps, max_mps, 3)) return false;
  }
  return true;
}

namespace {
// Proves |(bx(s), by(s), bz(s))| <= max on [0, 1] for three Bernstein quintics.
bool bernsteinNormWithin(const double (&b)[3][6], double max_sq, int depth) {
  double worst = 0;
  for (int k = 0; k < 6; ++k) worst = std::max(worst, b[0][k] * b[0][k] + b[1][k] * b[1][k] + b[2][k] * b[2][k]);
  if (worst <= max_sq) return true;
  // The end control points lie on the curve: over the bound there is a definite no.
  for (int k : {0, 5})
    if (b[0][k] * b[0][k] + b[1][k] * b[1][k] + b[2][k] * b[2][k] > max_sq) return false;
  if (depth == 0) return false;
  double left[3][6], right[3][6];
  for (int i = 0; i < 3; ++i) halve(b[i], left[i], right[i]);
  return bernsteinNormWithin(left, max_sq, depth - 1) && bernsteinNormWithin(right, max_sq, depth - 1);
}
}  // namespace

bool MinJerkPrimitive::speedWithin(double max_mps) const {
  double b[3][6];
  for (int i = 0; i < 3; ++i) {
    const double v[6] = {v0_[i], a0_[i], 0.5 * gamma_[i], beta_[i] * (1.0 / 6.0), alpha_[i] * (1.0 / 24.0), 0.0};
    quinticToBernstein(v, 0.0, duration_s_, b[i]);
  }
  return bernsteinNormWithin(b, max_mps * max_mps, 3);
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
