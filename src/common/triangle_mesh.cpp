#include "agri_fly/common/triangle_mesh.h"

#include <cmath>

namespace agri_fly {

void TriangleMesh::append(const TriangleMesh& other) {
  const int base = static_cast<int>(vertices_m.size());
  vertices_m.insert(vertices_m.end(), other.vertices_m.begin(), other.vertices_m.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  colors.insert(colors.end(), other.colors.begin(), other.colors.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
  triangle_part_ids.insert(triangle_part_ids.end(), other.triangle_part_ids.begin(), other.triangle_part_ids.end());
}

void TriangleMesh::transform(const Eigen::Isometry3f& pose) {
  for (auto& v : vertices_m) v = pose * v;
  const Eigen::Matrix3f rotation = pose.rotation();
  for (auto& n : normals) n = rotation * n;
}

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& v : vertices_m) box.extend(v);
  return box;
}

std::string TriangleMesh::validate() const {
  if (normals.size() != vertices_m.size()) return "normals and vertices differ in count";
  if (colors.size() != vertices_m.size()) return "colors and vertices differ in count";
  if (triangle_part_ids.size() != triangles.size()) return "every triangle needs exactly one part id";
  const int n = static_cast<int>(vertices_m.size());
  for (const auto& v : vertices_m)
    if (!v.allFinite()) return "non-finite vertex";
  for (const auto& t : triangles)
    if (t.minCoeff() < 0 || t.maxCoeff() >= n) return "triangle index out of range";
  return "";
}

}  // namespace agri_fly
