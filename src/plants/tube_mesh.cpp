// Mesh primitives for plants: tubes, leaves, icospheres, boxes, cylinders (see mesh_builders.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "agri_fly/plants/mesh_builders.h"

namespace agri_fly {
namespace {

constexpr float kApexRadius_m = 1e-6f;
constexpr float kPi = 3.14159265358979323846f;

int addVertex(TriangleMesh* mesh, const Eigen::Vector3f& p, const Eigen::Vector3f& n, Rgb8 c) {
  mesh->vertices_m.push_back(p);
  mesh->normals.push_back(n);
  mesh->colors.push_back(c);
  return static_cast<int>(mesh->vertices_m.size()) - 1;
}

void addTriangle(TriangleMesh* mesh, int a, int b, int c, PartId part) {
  mesh->triangles.emplace_back(a, b, c);
  mesh->triangle_part_ids.push_back(part);
}

// Any unit vector perpendicular to `t` (deterministic: crosses with the axis t is least aligned with).
Eigen::Vector3f anyPerpendicular(const Eigen::Vector3f& t) {
  const Eigen::Vector3f a = t.cwiseAbs();
  Eigen::Vector3f axis = Eigen::Vector3f::UnitX();
  if (a.y() <= a.x() && a.y() <= a.z()) axis = Eigen::Vector3f::UnitY();
  else if (a.z() <= a.x() && a.z() <= a.y()) axis = Eigen::Vector3f::UnitZ();
  return t.cross(axis).normalized();
}

struct UnitSphere {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

UnitSphere subdivide(const UnitSphere& in) {
  UnitSphere out;
  out.vertices = in.vertices;
  std::map<std::pair<int, int>, int> midpoints;
  auto midpoint = [&](int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    const auto it = midpoints.find(key);
    if (it != midpoints.end()) return it->second;
    out.vertices.push_back((out.vertices[a] + out.vertices[b]).normalized());
    const int index = static_cast<int>(out.vertices.size()) - 1;
    midpoints.emplace(key, index);
    return index;
  };
  out.triangles.reserve(in.triangles.size() * 4);
  for (const auto& t : in.triangles) {
    const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.emplace_back(t[0], ab, ca);
    out.triangles.emplace_back(t[1], bc, ab);
    out.triangles.emplace_back(t[2], ca, bc);
    out.triangles.emplace_back(ab, bc, ca);
  }
  return out;
}

constexpr int kMaxIcosphereSubdivisions = 5;

const std::array<UnitSphere, kMaxIcosphereSubdivisions + 1>& unitSpheres() {
  static const std::array<UnitSphere, kMaxIcosphereSubdivisions + 1> spheres = [] {
    std::array<UnitSphere, kMaxIcosphereSubdivisions + 1> s;
    const float g = (1.0f + std::sqrt(5.0f)) / 2.0f;
    const float raw[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                              {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    for (const auto& v : raw) s[0].vertices.push_back(Eigen::Vector3f(v[0], v[1], v[2]).normalized());
    const int faces[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                              {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                              {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (const auto& f : faces) s[0].triangles.emplace_back(f[0], f[1], f[2]);
    for (int level = 1; level <= kMaxIcosphereSubdivisions; ++level) s[level] = subdivide(s[level - 1]);
    // Make every face counter-clockwise seen from outside, whatever the table's winding.
    for (auto& sphere : s) {
      for (auto& t : sphere.triangles) {
        const Eigen::Vector3f& a = sphere.vertices[t[0]];
        const Eigen::Vector3f& b = sphere.vertices[t[1]];
        const Eigen::Vector3f& c = sphere.vertices[t[2]];
        if ((b - a).cross(c - a).dot(a + b + c) < 0.0f) std::swap(t[1], t[2]);
      }
    }
    return s;
  }();
  return spheres;
}

}  // namespace

namespace {
// Grow geometrically: reserving exactly size + n on every append would reallocate every time.
template <typename Vector>
void growFor(Vector* v, std::size_t extra) {
  if (v->size() + extra > v->capacity()) v->reserve(std::max(2 * v->capacity(), v->size() + extra));
}
}  // namespace

void reserveMore(TriangleMesh* mesh, std::size_t vertices, std::size_t triangles) {
  growFor(&mesh->vertices_m, vertices);
  growFor(&mesh->normals, vertices);
  growFor(&mesh->colors, vertices);
  growFor(&mesh->triangles, triangles);
  growFor(&mesh->triangle_part_ids, triangles);
}

std::size_t tubeTriangleCount(std::size_t count, const TubeStyle& style, bool start_is_apex, bool end_is_apex) {
  if (count < 2) return 0;
  const std::size_t f = static_cast<std::size_t>(std::max(3, style.facets));
  std::size_t n = (count - 1) * 2 * f;
  if (start_is_apex) n -= f;
  if (end_is_apex) n -= f;
  if (count == 2 && start_is_apex && end_is_apex) return 0;
  if (style.cap_start && !start_is_apex) n += f;
  if (style.cap_end && !end_is_apex) n += f;
  return n;
}

std::size_t appendTube(TriangleMesh* mesh, const Eigen::Vector3f* points_m, const float* radii_m,
                       std::size_t count, const TubeStyle& style, PartId part, Rgb8 color) {
  if (count < 2) return 0;
  const int facets = std::max(3, style.facets);
  const bool start_apex = radii_m[0] < kApexRadius_m;
  const bool end_apex = radii_m[count - 1] < kApexRadius_m;
  if (count == 2 && start_apex && end_apex) return 0;
  const std::size_t before = mesh->triangles.size();
  reserveMore(mesh, count * facets + 2 * (facets + 1), tubeTriangleCount(count, style, start_apex, end_apex));

  // Segment directions; a zero-length segment inherits its neighbour's direction.
  std::vector<Eigen::Vector3f> seg(count - 1);
  Eigen::Vector3f last = Eigen::Vector3f::UnitZ();
  for (std::size_t i = 0; i + 1 < count; ++i) {
    const Eigen::Vector3f d = points_m[i + 1] - points_m[i];
    const float len = d.norm();
    if (len > 1e-9f) last = d / len;
    seg[i] = last;
  }
  // Ring planes bisect the angle between adjacent segments (mitred joints).
  auto tangentAt = [&](std::size_t i) -> Eigen::Vector3f {
    if (i == 0) return seg[0];
    if (i == count - 1) return seg[count - 2];
    const Eigen::Vector3f t = seg[i - 1] + seg[i];
    return t.squaredNorm() > 1e-12f ? t.normalized() : seg[i];
  };

  std::vector<float> cos_t(facets), sin_t(facets), lobe(facets, 1.0f);
  for (int j = 0; j < facets; ++j) {
    const float theta = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(facets);
    cos_t[j] = std::cos(theta);
    sin_t[j] = std::sin(theta);
    if (style.lobes > 0) lobe[j] = 1.0f + style.lobe_depth * std::sin(static_cast<float>(style.lobes) * theta);
  }

  Eigen::Vector3f tangent = tangentAt(0);
  Eigen::Vector3f normal = anyPerpendicular(tangent);
  int prev_first = -1;  // first vertex of the previous ring (or the apex)
  bool prev_apex = false;
  int first_ring = -1, last_ring = -1;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3f t = tangentAt(i);
    if (i > 0) {
      // Parallel transport: rotate the ring's reference direction by the tangent's change.
      normal = Eigen::Quaternionf::FromTwoVectors(tangent, t) * normal;
      normal = (normal - normal.dot(t) * t).normalized();
      tangent = t;
    }
    const Eigen::Vector3f binormal = t.cross(normal);
    const bool apex = (i == 0 && start_apex) || (i == count - 1 && end_apex);
    int first;
    if (apex) {
      first = addVertex(mesh, points_m[i], i == 0 ? Eigen::Vector3f(-t) : t, color);
    } else {
      first = static_cast<int>(mesh->vertices_m.size());
      for (int j = 0; j < facets; ++j) {
        const Eigen::Vector3f dir = cos_t[j] * normal + sin_t[j] * binormal;
        addVertex(mesh, points_m[i] + (radii_m[i] * lobe[j]) * dir, dir, color);
      }
      if (first_ring < 0) first_ring = first;
      last_ring = first;
    }
    if (i > 0) {
      for (int j = 0; j < facets; ++j) {
        const int jn = (j + 1) % facets;
        if (prev_apex) {
          addTriangle(mesh, prev_first, first + jn, first + j, part);
        } else if (apex) {
          addTriangle(mesh, prev_first + j, prev_first + jn, first, part);
        } else {
          addTriangle(mesh, prev_first + j, prev_first + jn, first + j, part);
          addTriangle(mesh, prev_first + jn, first + jn, first + j, part);
        }
      }
    }
    prev_first = first;
    prev_apex = apex;
  }

  // Flat caps get their own vertices so their shading is flat.
  auto cap = [&](int ring, const Eigen::Vector3f& center, const Eigen::Vector3f& n, bool flip) {
    const int c = addVertex(mesh, center, n, color);
    const int rim = static_cast<int>(mesh->vertices_m.size());
    for (int j = 0; j < facets; ++j) addVertex(mesh, mesh->vertices_m[ring + j], n, color);
    for (int j = 0; j < facets; ++j) {
      const int jn = (j + 1) % facets;
      if (flip) addTriangle(mesh, c, rim + jn, rim + j, part);
      else addTriangle(mesh, c, rim + j, rim + jn, part);
    }
  };
  if (style.cap_start && !start_apex) cap(first_ring, points_m[0], -tangentAt(0), true);
  if (style.cap_end && !end_apex) cap(last_ring, points_m[count - 1], tangentAt(count - 1), false);
  return mesh->triangles.size() - before;
}

std::size_t appendTube(TriangleMesh* mesh, const std::vector<Eigen::Vector3f>& points_m,
                       const std::vector<float>& radii_m, const TubeStyle& style, PartId part, Rgb8 color) {
  return appendTube(mesh, points_m.data(), radii_m.data(), std::min(points_m.size(), radii_m.size()), style, part,
                    color);
}

std::size_t appendCylinder(TriangleMesh* mesh, const Eigen::Vector3f& a_m, const Eigen::Vector3f& b_m,
                           float radius_m, int facets, bool caps, PartId part, Rgb8 color) {
  const Eigen::Vector3f points[2] = {a_m, b_m};
  const float radii[2] = {radius_m, radius_m};
  TubeStyle style;
  style.facets = facets;
  style.cap_start = caps;
  style.cap_end = caps;
  return appendTube(mesh, points, radii, 2, style, part, color);
}

std::size_t appendBox(TriangleMesh* mesh, const Eigen::Isometry3f& pose, const Eigen::Vector3f& size_m,
                      PartId part, Rgb8 color) {
  reserveMore(mesh, 24, 12);
  const Eigen::Vector3f h = 0.5f * size_m;
  const Eigen::Matrix3f rot = pose.rotation();
  // For each face: the outward axis and two in-plane axes with u x v = n (so the quad is CCW from outside).
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      Eigen::Vector3f u = Eigen::Vector3f::Zero(), v = Eigen::Vector3f::Zero();
      u[(axis + 1) % 3] = 1.0f;
      v = n.cross(u);
      const Eigen::Vector3f center = n.cwiseProduct(h);
      const float hu = h[(axis + 1) % 3];
      const float hv = h.dot(v.cwiseAbs());
      const int base = static_cast<int>(mesh->vertices_m.size());
      const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners)
        addVertex(mesh, pose * (center + c[0] * hu * u + c[1] * hv * v), rot * n, color);
      addTriangle(mesh, base, base + 1, base + 2, part);
      addTriangle(mesh, base, base + 2, base + 3, part);
    }
  }
  return 12;
}

float leafHalfWidthFraction(LeafOutline outline, float t) {
  t = std::min(1.0f, std::max(0.0f, t));
  // sin(pi) is -4e-8 in float: clamp so that powers and roots of the profile stay real.
  auto sinPi = [](float x) { return std::max(0.0f, std::sin(kPi * x)); };
  switch (outline) {
    case LeafOutline::kElliptic: return 0.5f * sinPi(t);
    case LeafOutline::kLanceolate: return 0.5f * std::pow(sinPi(std::pow(t, 0.6f)), 1.5f);
    case LeafOutline::kOvate: return 0.5f * sinPi(std::pow(t, 0.7f));
    case LeafOutline::kObovate: return 0.5f * sinPi(std::pow(t, 1.5f));
    case LeafOutline::kLinear: return 0.5f * std::min(1.0f, 5.0f * std::min(t, 1.0f - t));
    case LeafOutline::kRound: return 0.5f * std::sqrt(sinPi(t));
  }
  return 0.5f * sinPi(t);
}

std::size_t leafTriangleCount(const LeafStyle& style) {
  if (style.segments_along <= 0 || style.segments_across <= 0) return 2;
  const std::size_t along = static_cast<std::size_t>(std::max(2, style.segments_along));
  return 2 * static_cast<std::size_t>(style.segments_across) * (along - 1);
}

std::size_t appendLeaf(TriangleMesh* mesh, const Eigen::Isometry3f& pose, float length_m, float width_m,
                       const LeafStyle& style, PartId part, Rgb8 color) {
  const Eigen::Matrix3f rot = pose.rotation();
  if (style.segments_along <= 0 || style.segments_across <= 0) {
    reserveMore(mesh, 4, 2);
    const Eigen::Vector3f n = rot * Eigen::Vector3f::UnitZ();
    const float hw = 0.5f * width_m;
    const int base = static_cast<int>(mesh->vertices_m.size());
    addVertex(mesh, pose * Eigen::Vector3f(-hw, 0, 0), n, color);
    addVertex(mesh, pose * Eigen::Vector3f(hw, 0, 0), n, color);
    addVertex(mesh, pose * Eigen::Vector3f(hw, length_m, -style.droop_m), n, color);
    addVertex(mesh, pose * Eigen::Vector3f(-hw, length_m, -style.droop_m), n, color);
    addTriangle(mesh, base, base + 1, base + 2, part);
    addTriangle(mesh, base, base + 2, base + 3, part);
    return 2;
  }
  const int along = std::max(2, style.segments_along);
  const int across = style.segments_across;
  const std::size_t tris = leafTriangleCount(style);
  reserveMore(mesh, static_cast<std::size_t>((along - 1) * (across + 1) + 2), tris);
  const float fold = std::tan(style.fold_rad);
  auto local = [&](float t, float u) {  // u in [-1, 1] across the blade
    const float x = u * leafHalfWidthFraction(style.outline, t) * width_m;
    return Eigen::Vector3f(x, t * length_m, std::abs(x) * fold - style.droop_m * t * t);
  };
  // Vertices: base apex, interior rows, tip apex. Normals are accumulated from the faces.
  const int v0 = static_cast<int>(mesh->vertices_m.size());
  std::vector<Eigen::Vector3f> lp;
  lp.reserve((along - 1) * (across + 1) + 2);
  lp.push_back(local(0.0f, 0.0f));
  for (int i = 1; i < along; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(along);
    for (int j = 0; j <= across; ++j) lp.push_back(local(t, 2.0f * static_cast<float>(j) / across - 1.0f));
  }
  lp.push_back(local(1.0f, 0.0f));
  const int tip = static_cast<int>(lp.size()) - 1;
  auto row = [&](int i, int j) { return 1 + (i - 1) * (across + 1) + j; };  // i in 1..along-1
  std::vector<Eigen::Vector3i> local_tris;
  local_tris.reserve(tris);
  // Seen from +z, x grows to the right and y (length) upward: (i,j),(i,j+1),(i+1,j+1) is CCW.
  for (int j = 0; j < across; ++j) local_tris.emplace_back(0, row(1, j + 1), row(1, j));
  for (int i = 1; i + 1 < along; ++i) {
    for (int j = 0; j < across; ++j) {
      local_tris.emplace_back(row(i, j), row(i, j + 1), row(i + 1, j + 1));
      local_tris.emplace_back(row(i, j), row(i + 1, j + 1), row(i + 1, j));
    }
  }
  for (int j = 0; j < across; ++j) local_tris.emplace_back(row(along - 1, j), row(along - 1, j + 1), tip);
  std::vector<Eigen::Vector3f> ln(lp.size(), Eigen::Vector3f::Zero());
  for (const auto& t : local_tris) {
    const Eigen::Vector3f fn = (lp[t[1]] - lp[t[0]]).cross(lp[t[2]] - lp[t[0]]);
    ln[t[0]] += fn;
    ln[t[1]] += fn;
    ln[t[2]] += fn;
  }
  for (std::size_t k = 0; k < lp.size(); ++k) {
    const Eigen::Vector3f n = ln[k].squaredNorm() > 1e-20f ? ln[k].normalized() : Eigen::Vector3f::UnitZ();
    addVertex(mesh, pose * lp[k], rot * n, color);
  }
  for (const auto& t : local_tris) addTriangle(mesh, v0 + t[0], v0 + t[1], v0 + t[2], part);
  return local_tris.size();
}

std::size_t icosphereTriangleCount(int subdivisions) {
  subdivisions = std::min(kMaxIcosphereSubdivisions, std::max(0, subdivisions));
  return static_cast<std::size_t>(20) << (2 * subdivisions);
}

std::size_t appendIcosphere(TriangleMesh* mesh, const Eigen::Vector3f& center_m, const Eigen::Quaternionf& orientation,
                            const Eigen::Vector3f& radii_m, int subdivisions, PartId part, Rgb8 color) {
  const UnitSphere& unit = unitSpheres()[std::min(kMaxIcosphereSubdivisions, std::max(0, subdivisions))];
  reserveMore(mesh, unit.vertices.size(), unit.triangles.size());
  const Eigen::Matrix3f rot = orientation.normalized().toRotationMatrix();
  const int base = static_cast<int>(mesh->vertices_m.size());
  const Eigen::Vector3f inv_radii = radii_m.cwiseMax(1e-9f).cwiseInverse();
  for (const auto& u : unit.vertices) {
    addVertex(mesh, center_m + rot * radii_m.cwiseProduct(u), (rot * u.cwiseProduct(inv_radii)).normalized(), color);
  }
  for (const auto& t : unit.triangles) addTriangle(mesh, base + t[0], base + t[1], base + t[2], part);
  return unit.triangles.size();
}

std::size_t appendSphere(TriangleMesh* mesh, const Eigen::Vector3f& center_m, float radius_m, int subdivisions,
                         PartId part, Rgb8 color) {
  return appendIcosphere(mesh, center_m, Eigen::Quaternionf::Identity(), Eigen::Vector3f::Constant(radius_m),
                         subdivisions, part, color);
}

}  // namespace agri_fly
