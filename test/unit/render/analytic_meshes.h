#pragma once
// Meshes with closed-form geometry and a brute-force ray caster: the independent truth the
// renderer tests compare against.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>

#include "agri_fly/common/triangle_mesh.h"
#include "agri_fly/render/camera_model.h"

namespace agri_fly {
namespace test {

inline void addQuad(TriangleMesh* m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                    const Eigen::Vector3f& d, PartId part, Rgb8 color) {
  const int base = static_cast<int>(m->vertices_m.size());
  const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
  for (const auto& p : {a, b, c, d}) {
    m->vertices_m.push_back(p);
    m->normals.push_back(n);
    m->colors.push_back(color);
  }
  m->triangles.emplace_back(base, base + 1, base + 2);
  m->triangles.emplace_back(base, base + 2, base + 3);
  m->triangle_part_ids.push_back(part);
  m->triangle_part_ids.push_back(part);
}

/// Square in the plane z = height, centred at (cx, cy), side `size`, facing +z.
inline TriangleMesh horizontalPlane(float height, float size, PartId part, Rgb8 color = {100, 160, 80},
                                    float cx = 0.0f, float cy = 0.0f) {
  TriangleMesh m;
  const float h = 0.5f * size;
  addQuad(&m, {cx - h, cy - h, height}, {cx + h, cy - h, height}, {cx + h, cy + h, height}, {cx - h, cy + h, height},
          part, color);
  return m;
}

/// Axis-aligned box [lo, hi], outward faces.
inline TriangleMesh box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, PartId part, Rgb8 color = {120, 90, 60}) {
  TriangleMesh m;
  const Eigen::Vector3f p[8] = {{lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()},
                                {lo.x(), hi.y(), lo.z()}, {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()},
                                {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
  addQuad(&m, p[0], p[3], p[2], p[1], part, color);  // -z
  addQuad(&m, p[4], p[5], p[6], p[7], part, color);  // +z
  addQuad(&m, p[0], p[1], p[5], p[4], part, color);  // -y
  addQuad(&m, p[2], p[3], p[7], p[6], part, color);  // +y
  addQuad(&m, p[1], p[2], p[6], p[5], part, color);  // +x
  addQuad(&m, p[3], p[0], p[4], p[7], part, color);  // -x
  return m;
}

/// UV sphere with `segments` around and segments/2 rings; vertices on the exact sphere.
inline TriangleMesh uvSphere(const Eigen::Vector3f& center, float radius, int segments, PartId part,
                             Rgb8 color = {200, 60, 40}) {
  TriangleMesh m;
  const int rings = segments / 2;
  const double pi = 3.14159265358979323846;
  for (int r = 0; r <= rings; ++r) {
    const double theta = pi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2.0 * pi * s / segments;
      const Eigen::Vector3d n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      m.vertices_m.push_back(center + radius * n.cast<float>());
      m.normals.push_back(n.cast<float>());
      m.colors.push_back(color);
    }
  }
  const int stride = segments + 1;
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * stride + s, b = a + 1, c = a + stride, d = c + 1;
      if (r > 0) {
        m.triangles.emplace_back(a, c, b);
        m.triangle_part_ids.push_back(part);
      }
      if (r < rings - 1) {
        m.triangles.emplace_back(b, c, d);
        m.triangle_part_ids.push_back(part);
      }
    }
  }
  return m;
}

struct BruteHit {
  double distance = std::numeric_limits<double>::infinity();
  PartId part = kNoPart;
};

/// Nearest hit of the ray over every triangle (Moller-Trumbore, double precision).
inline BruteHit bruteRaycast(const TriangleMesh& m, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  BruteHit best;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Eigen::Vector3d a = m.vertices_m[m.triangles[t][0]].cast<double>();
    const Eigen::Vector3d b = m.vertices_m[m.triangles[t][1]].cast<double>();
    const Eigen::Vector3d c = m.vertices_m[m.triangles[t][2]].cast<double>();
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::fabs(det) < 1e-14) continue;
    const Eigen::Vector3d s = origin - a;
    const double u = s.dot(p) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double dist = e2.dot(q) / det;
    if (dist > 1e-9 && dist < best.distance) {
      best.distance = dist;
      best.part = m.triangle_part_ids[t];
    }
  }
  return best;
}

/// Camera pose looking from `eye` toward `target` with world +z up (optical: z forward, y down).
// A camera of w x h pixels and a horizontal field of view [deg], principal point at the centre.
inline PinholeCameraParams pinholeCamera(int w, int h, double hfov_deg, const char* name = "test") {
  PinholeCameraParams c;
  c.name = name;
  c.width_px = w;
  c.height_px = h;
  c.setHorizontalFov(hfov_deg);
  return c;
}

inline Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = eye;
  return t;
}

}  // namespace test
}  // namespace agri_fly
