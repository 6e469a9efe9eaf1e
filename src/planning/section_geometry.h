#pragma once
// The geometry of the planner's collision check, free of any frame state: a primitive's
// per-axis quintics, the Bernstein hull of a section of it, the containment of a hull in a
// pyramid, and the roots that split a primitive into depth-monotone sections and a section at
// the near-field depth. Private to the planning library (depth_pyramid_planner.cpp).
#include <Eigen/Core>
#include <algorithm>

#include "agri_fly/planning/depth_pyramid_planner.h"

namespace agri_fly {
namespace section_geometry {

using detail::PyramidPlanes;
using detail::Quintics;

constexpr int kMaxSubdivision = 5;  // Bernstein subdivisions before a containment test gives up
constexpr double kCrossingToleranceM = 0.005;  // how close to the near-field depth a split lands [m]

inline void quintics(const MinJerkPrimitive& p, Quintics& q) {
  for (int axis = 0; axis < 3; ++axis) p.positionCoefficients(axis, q.c[axis]);
  q.duration = p.duration();
}

// Estrin's scheme rather than Horner's: half the dependent multiply-add chain, which is what the
// crossing iteration waits on.
inline double evalQuintic(const double* c, double t) {
  const double t2 = t * t;
  return (c[0] + c[1] * t) + t2 * ((c[2] + c[3] * t) + t2 * (c[4] + c[5] * t));
}

// Control points (Bernstein, per axis) of the primitive on [t1, t2]; points 0 and 5 are the
// section's end points.
struct SectionHull {
  double b[3][6];
};

inline void sectionHull(const Quintics& q, double t1, double t2, SectionHull& h) {
  for (int axis = 0; axis < 3; ++axis) quinticToBernstein(q.c[axis], t1, t2, h.b[axis]);
}

inline PyramidPlanes pyramidPlanes(const Eigen::Vector3d normals[4], double offset, double base) {
  PyramidPlanes p;
  for (int i = 0; i < 2; ++i) {
    p.lr_x[i] = normals[i].x();
    p.lr_z[i] = normals[i].z();
    p.tb_y[i] = normals[2 + i].y();
    p.tb_z[i] = normals[2 + i].z();
  }
  p.offset = offset;
  p.base = base;
  return p;
}

// The point (camera frame [m]) is inside the pyramid, with `slack_m` of tolerance on every face.
inline bool pointInside(const PyramidPlanes& P, double x, double y, double z, double slack_m = 0.0) {
  if (z > P.base + slack_m) return false;
  for (int i = 0; i < 2; ++i)
    if (P.lr_x[i] * x + P.lr_z[i] * z < P.offset - slack_m || P.tb_y[i] * y + P.tb_z[i] * z < P.offset - slack_m)
      return false;
  return true;
}

// Cheapest definite rejection: a section end point outside the pyramid (end points lie on the
// curve, so this proves nothing can be gained from the hull).
inline bool endPointsInside(const SectionHull& h, const PyramidPlanes& P) {
  return pointInside(P, h.b[0][0], h.b[1][0], h.b[2][0]) && pointInside(P, h.b[0][5], h.b[1][5], h.b[2][5]);
}

// Proves, for all s in [0, 1], that the curve is inside the pyramid, by the convex hull property
// of the Bernstein control points, subdividing where the hull is undecided (up to `depth`
// times). False when it cannot be proven. The end points must already have passed
// endPointsInside (interior subdivision points are checked here).
bool hullInside(const SectionHull& h, const PyramidPlanes& P, int depth);

inline bool sectionInside(const SectionHull& h, const PyramidPlanes& P) {
  return endPointsInside(h, P) && hullInside(h, P, kMaxSubdivision);
}

// Times in (0, T) where the depth velocity dz/dt (a quartic) changes sign, ascending, at most 4.
// A primitive that ends at rest (the planner's candidates) has a double root of dz/dt at T:
// deflated exactly, what remains is a quadratic solved in closed form. Other primitives go
// through the general isolator. The roots only choose section ends and every section is then
// checked in full, so their precision affects tightness, never safety.
int depthTurningPoints(const double* c, double T, double* out);

// Where the depth-monotone z(t) on [t1, t2] crosses `level` (z1 = z(t1), z2 = z(t2) on opposite
// sides): a time where level - tol_z <= z <= level (or, failing that, on the shallow side within
// 1e-3 of the section in time). Newton aimed at level - tol_z / 2, safeguarded by the bracket:
// two or three evaluations. Any such time is a safe split (both parts are then checked in full);
// closeness only keeps the split tight.
double nearSideCrossing(const double* c, double t1, double t2, double z1, double z2, double level, double tol_z);

}  // namespace section_geometry
}  // namespace agri_fly
