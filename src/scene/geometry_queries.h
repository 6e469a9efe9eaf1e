#pragma once
// Exact point / ray primitives for the scene queries (private to the scene module).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace agri_fly {
namespace scene_detail {

/// The point of segment a-b nearest p.
inline Eigen::Vector3f closestPointOnSegment(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                             const Eigen::Vector3f& b) {
  const Eigen::Vector3f ab = b - a;
  const float len2 = ab.squaredNorm();
  if (len2 <= 0.0f) return a;
  const float t = std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f);
  return a + t * ab;
}

/// The point of triangle abc nearest p (Voronoi-region walk, Ericson, Real-Time Collision Detection 5.1.5).
inline Eigen::Vector3f closestPointOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                              const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0f && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0f && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + (d2 / (d2 - d6)) * ac;
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const float denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0f)) return a;  // degenerate triangle
  const float v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

/// Moller-Trumbore, two-sided. `dir` unit; writes the hit distance (> 1e-6 m) to *t.
inline bool rayTriangle(const Eigen::Vector3f& o, const Eigen::Vector3f& dir, const Eigen::Vector3f& a,
                        const Eigen::Vector3f& b, const Eigen::Vector3f& c, float* t) {
  const Eigen::Vector3f e1 = b - a, e2 = c - a;
  const Eigen::Vector3f pv = dir.cross(e2);
  const float det = e1.dot(pv);
  if (std::abs(det) < 1e-12f) return false;
  const float inv = 1.0f / det;
  const Eigen::Vector3f tv = o - a;
  const float u = tv.dot(pv) * inv;
  if (u < 0.0f || u > 1.0f) return false;
  const Eigen::Vector3f qv = tv.cross(e1);
  const float v = dir.dot(qv) * inv;
  if (v < 0.0f || u + v > 1.0f) return false;
  const float th = e2.dot(qv) * inv;
  if (!(th > 1e-6f)) return false;
  *t = th;
  return true;
}

}  // namespace scene_detail
}  // namespace agri_fly
