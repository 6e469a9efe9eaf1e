#include "section_geometry.h"

#include <cmath>

namespace agri_fly {
namespace section_geometry {

namespace {

double evalPoly(const double* c, int degree, double t) {
  double r = c[degree];
  for (int k = degree - 1; k >= 0; --k) r = r * t + c[k];
  return r;
}

// Roots of c (ascending, degree <= 4) in (lo, hi) where c changes sign, ascending. The roots of
// the derivative split the interval into monotone pieces; each piece holds at most one root,
// found by bisection to `tol`. Touching (even-multiplicity) roots are skipped: they change no
// direction. The planner only uses these roots to choose section ends, and every section is then
// checked in full, so their precision affects tightness, never safety.
int signChangeRoots(const double* c, int degree, double lo, double hi, double tol, double* out) {
  double scale = 0;
  for (int k = 0; k <= degree; ++k) scale = std::max(scale, std::abs(c[k]));
  if (scale == 0) return 0;
  while (degree > 0 && std::abs(c[degree]) <= 1e-13 * scale) --degree;
  if (degree == 0) return 0;
  if (degree == 1) {
    const double r = -c[0] / c[1];
    if (r > lo && r < hi) {
      out[0] = r;
      return 1;
    }
    return 0;
  }
  if (degree == 2) {
    const double disc = c[1] * c[1] - 4 * c[2] * c[0];
    if (!(disc > 0)) return 0;
    // Numerically stable pair of roots.
    const double q = -0.5 * (c[1] + std::copysign(std::sqrt(disc), c[1]));
    double r1 = q / c[2], r2 = q != 0 ? c[0] / q : r1;
    if (r1 > r2) std::swap(r1, r2);
    int n = 0;
    if (r1 > lo && r1 < hi) out[n++] = r1;
    if (r2 > lo && r2 < hi) out[n++] = r2;
    return n;
  }
  double d[4];
  for (int k = 1; k <= degree; ++k) d[k - 1] = k * c[k];
  double breaks[6];
  int nb = 0;
  breaks[nb++] = lo;
  nb += signChangeRoots(d, degree - 1, lo, hi, tol, breaks + 1);
  breaks[nb++] = hi;
  int n = 0;
  for (int i = 0; i + 1 < nb; ++i) {
    double a = breaks[i], b = breaks[i + 1];
    double fa = evalPoly(c, degree, a), fb = evalPoly(c, degree, b);
    if (!(fa * fb < 0)) continue;
    // Regula falsi (Illinois) with a bisection fallback: converges in a handful of steps.
    int side = 0;
    for (int it = 0; it < 40 && b - a > tol; ++it) {
      double m = (a * fb - b * fa) / (fb - fa);
      if (!(m > a && m < b)) m = 0.5 * (a + b);
      const double fm = evalPoly(c, degree, m);
      if ((fm < 0) == (fa < 0)) {
        a = m;
        fa = fm;
        if (side == -1) fb *= 0.5;
        side = -1;
      } else {
        b = m;
        fb = fm;
        if (side == 1) fa *= 0.5;
        side = 1;
      }
      if (fm == 0) {
        a = b = m;
        break;
      }
    }
    out[n++] = 0.5 * (a + b);
  }
  return n;
}

}  // namespace

bool hullInside(const SectionHull& h, const PyramidPlanes& P, int depth) {
  const double* x = h.b[0];
  const double* y = h.b[1];
  const double* z = h.b[2];
  double worst = P.base - z[1];
  for (int k = 2; k < 5; ++k) worst = std::min(worst, P.base - z[k]);
  for (int i = 0; i < 2; ++i)
    for (int k = 1; k < 5; ++k) {
      worst = std::min(worst, P.lr_x[i] * x[k] + P.lr_z[i] * z[k] - P.offset);
      worst = std::min(worst, P.tb_y[i] * y[k] + P.tb_z[i] * z[k] - P.offset);
    }
  if (worst >= 0) return true;
  if (depth == 0) return false;
  SectionHull left, right;
  for (int axis = 0; axis < 3; ++axis) {
    double w[6];
    std::copy(h.b[axis], h.b[axis] + 6, w);
    for (int r = 0; r < 6; ++r) {
      left.b[axis][r] = w[0];
      right.b[axis][5 - r] = w[5 - r];
      for (int k = 0; k < 5 - r; ++k) w[k] = 0.5 * (w[k] + w[k + 1]);
    }
  }
  // The midpoint is a curve point: it decides "outside" before any deeper subdivision.
  return endPointsInside(right, P) && hullInside(left, P, depth - 1) && hullInside(right, P, depth - 1);
}

int depthTurningPoints(const double* c, double T, double* out) {
  const double d[5] = {c[1], 2 * c[2], 3 * c[3], 4 * c[4], 5 * c[5]};
  double scale = 0, Tk = 1;
  for (int k = 0; k < 5; ++k, Tk *= T) scale = std::max(scale, std::abs(d[k]) * Tk);
  if (scale == 0) return 0;
  // dz/dt = (t - T)^2 (q0 + q1 t + q2 t^2) + rem2 (t - T) + rem1 (two synthetic divisions).
  const double c3 = d[4], c2 = d[3] + T * c3, c1 = d[2] + T * c2, c0 = d[1] + T * c1, rem1 = d[0] + T * c0;
  const double q2 = c3, q1 = c2 + T * q2, q0 = c1 + T * q1, rem2 = c0 + T * q0;
  if (std::abs(rem1) <= 1e-9 * scale && std::abs(rem2) * T <= 1e-9 * scale) {
    // (t - T)^2 >= 0 changes no sign: only the quadratic's simple roots do.
    const double qscale = std::max({std::abs(q0), std::abs(q1) * T, std::abs(q2) * T * T});
    if (qscale == 0) return 0;
    int n = 0;
    if (std::abs(q2) * T * T <= 1e-12 * qscale) {
      if (std::abs(q1) * T <= 1e-12 * qscale) return 0;
      const double r = -q0 / q1;
      if (r > 0 && r < T) out[n++] = r;
      return n;
    }
    const double disc = q1 * q1 - 4 * q2 * q0;
    if (!(disc > 0)) return 0;
    const double s = -0.5 * (q1 + std::copysign(std::sqrt(disc), q1));  // numerically stable pair
    double r1 = s / q2, r2 = s != 0 ? q0 / s : r1;
    if (r1 > r2) std::swap(r1, r2);
    if (r1 > 0 && r1 < T) out[n++] = r1;
    if (r2 > 0 && r2 < T && r2 > r1) out[n++] = r2;
    return n;
  }
  // General primitive: when the Bernstein hull of dz/dt keeps one sign the depth is monotone.
  const double dz5[6] = {d[0], d[1], d[2], d[3], d[4], 0.0};
  double bz[6];
  quinticToBernstein(dz5, 0.0, T, bz);
  const double bz_min = *std::min_element(bz, bz + 6), bz_max = *std::max_element(bz, bz + 6);
  if (!(bz_min < 0 && bz_max > 0)) return 0;
  return signChangeRoots(d, 4, 0.0, T, 1e-4 * T, out);
}

double nearSideCrossing(const double* c, double t1, double t2, double z1, double z2, double level, double tol_z) {
  const double target = level - 0.5 * tol_z;
  double tn = z1 < z2 ? t1 : t2, tf = z1 < z2 ? t2 : t1;  // bracket: h(tn) < 0 < h(tf)
  double hn = std::min(z1, z2) - target, hf = std::max(z1, z2) - target;
  if (hn >= 0) return tn;  // the shallow end itself is within tol_z of the level
  const double tol_t = 1e-3 * std::abs(t2 - t1);
  double t = tn - hn * (tf - tn) / (hf - hn);
  for (int it = 0; it < 30; ++it) {
    const double t2 = t * t;
    const double h = evalQuintic(c, t) - target;
    const double dh = (c[1] + 2 * c[2] * t) + t2 * ((3 * c[3] + 4 * c[4] * t) + t2 * (5 * c[5]));
    if (std::abs(h) <= 0.5 * tol_z) return t;
    if (h < 0) {
      tn = t;
      hn = h;
    } else {
      tf = t;
      hf = h;
    }
    if (std::abs(tf - tn) <= tol_t) break;
    double next = t - h / dh;
    if (!(next > std::min(tn, tf) && next < std::max(tn, tf))) next = tn - hn * (tf - tn) / (hf - hn);
    if (!(next > std::min(tn, tf) && next < std::max(tn, tf))) next = 0.5 * (tn + tf);
    t = next;
  }
  return tn;
}

}  // namespace section_geometry
}  // namespace agri_fly
