#pragma once
// An indexed triangle mesh in which every triangle belongs to exactly one Part. This is the
// currency between the plant generator, the scene, mesh import/export and the renderer.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "agri_fly/common/part.h"

namespace agri_fly {

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices_m;
  std::vector<Eigen::Vector3f> normals;         ///< unit, one per vertex
  std::vector<Rgb8> colors;                     ///< one per vertex
  std::vector<Eigen::Vector3i> triangles;       ///< vertex indices, counter-clockwise seen from outside
  std::vector<PartId> triangle_part_ids;        ///< one per triangle

  std::size_t vertexCount() const { return vertices_m.size(); }
  std::size_t triangleCount() const { return triangles.size(); }

  /// Appends `other` (indices are rebased).
  void append(const TriangleMesh& other);
  /// Applies a rigid transform (and rotates normals).
  void transform(const Eigen::Isometry3f& pose);
  /// Axis-aligned bounds; (min, max) = (+inf, -inf) for an empty mesh.
  Eigen::AlignedBox3f bounds() const;
  /// "" if consistent (sizes match, indices in range, finite vertices), else the reason.
  std::string validate() const;
};

}  // namespace agri_fly
