#pragma once
// Checks shared by test_structural_plants.cpp and test_structures.cpp: invariants every
// PlantGeometry from a structural generator must satisfy, computed from the mesh itself.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <vector>

#include "agri_fly/plants/plant_geometry.h"

namespace agri_fly {
namespace structural_test {

/// Bounding box of each part's triangles (index = part id; [0] unused). Empty box: no triangles.
inline std::vector<Eigen::AlignedBox3f> partBounds(const PlantGeometry& g) {
  std::vector<Eigen::AlignedBox3f> boxes(g.parts.size() + 1);
  for (std::size_t t = 0; t < g.mesh.triangles.size(); ++t) {
    const PartId id = g.mesh.triangle_part_ids[t];
    if (id == 0 || id > g.parts.size()) continue;
    for (int k = 0; k < 3; ++k) boxes[id].extend(g.mesh.vertices_m[g.mesh.triangles[t][k]]);
  }
  return boxes;
}

inline std::vector<int> childCounts(const PlantGeometry& g, PartType child_type) {
  std::vector<int> counts(g.parts.size() + 1, 0);
  for (const Part& p : g.parts)
    if (p.type == child_type && p.parent_id != kNoPart) ++counts[p.parent_id];
  return counts;
}

/// The invariants of the part table, mesh and capsules. `full_detail`: every part must own triangles.
inline void expectConsistent(const PlantGeometry& g, bool full_detail) {
  ASSERT_EQ(g.mesh.validate(), "");
  ASSERT_FALSE(g.parts.empty());
  for (std::size_t i = 0; i < g.parts.size(); ++i) {
    const Part& p = g.parts[i];
    ASSERT_EQ(p.id, i + 1) << "ids must be dense from 1";
    EXPECT_LT(p.parent_id, p.id) << "a parent is listed before its children";
    EXPECT_TRUE(p.position_m.allFinite());
    EXPECT_TRUE(p.size_m.allFinite());
    EXPECT_NEAR(p.orientation.norm(), 1.0f, 1e-4f);
    EXPECT_TRUE((p.size_m.array() >= 0.0f).all());
  }
  for (PartId id : g.mesh.triangle_part_ids) {
    ASSERT_GE(id, 1u);
    ASSERT_LE(id, g.parts.size());
  }
  for (const auto& n : g.mesh.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-3f);
  const auto boxes = partBounds(g);
  for (const Part& p : g.parts) {
    if (boxes[p.id].isEmpty()) {
      EXPECT_FALSE(full_detail) << "part " << p.id << " (" << partTypeName(p.type) << ") has no triangles";
      continue;
    }
    // The pose lies on (or inside) the part's own geometry.
    const Eigen::AlignedBox3f grown(boxes[p.id].min() - Eigen::Vector3f::Constant(1e-4f),
                                    boxes[p.id].max() + Eigen::Vector3f::Constant(1e-4f));
    EXPECT_TRUE(grown.contains(p.position_m))
        << "part " << p.id << " (" << partTypeName(p.type) << ") pose " << p.position_m.transpose()
        << " outside its triangles' box " << boxes[p.id].min().transpose() << " / " << boxes[p.id].max().transpose();
  }
  for (const Capsule& c : g.capsules) {
    ASSERT_GE(c.part_id, 1u);
    ASSERT_LE(c.part_id, g.parts.size());
    const PartType type = g.parts[c.part_id - 1].type;
    EXPECT_TRUE(type == PartType::kTrunk || type == PartType::kBranch || type == PartType::kStructure)
        << "capsules are for woody parts and structures";
    EXPECT_GT(c.radius_m, 0.0f);
    EXPECT_TRUE(c.a_m.allFinite() && c.b_m.allFinite());
    if (full_detail && !boxes[c.part_id].isEmpty()) {
      // The capsule's axis runs inside its part's mesh, and it is no fatter than the mesh.
      const Eigen::AlignedBox3f grown(boxes[c.part_id].min() - Eigen::Vector3f::Constant(1e-4f),
                                      boxes[c.part_id].max() + Eigen::Vector3f::Constant(1e-4f));
      EXPECT_TRUE(grown.contains(c.a_m) && grown.contains(c.b_m)) << "capsule of part " << c.part_id << " leaves its mesh";
      EXPECT_LE(c.radius_m, 0.5f * boxes[c.part_id].sizes().maxCoeff() + 1e-4f);
    }
  }
}

inline bool sameBits(const PlantGeometry& a, const PlantGeometry& b) {
  if (a.mesh.vertices_m.size() != b.mesh.vertices_m.size() || a.mesh.triangles.size() != b.mesh.triangles.size() ||
      a.parts.size() != b.parts.size() || a.capsules.size() != b.capsules.size())
    return false;
  for (std::size_t i = 0; i < a.mesh.vertices_m.size(); ++i)
    if (a.mesh.vertices_m[i] != b.mesh.vertices_m[i]) return false;
  for (std::size_t i = 0; i < a.mesh.triangles.size(); ++i)
    if (a.mesh.triangles[i] != b.mesh.triangles[i] || a.mesh.triangle_part_ids[i] != b.mesh.triangle_part_ids[i])
      return false;
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const Part &p = a.parts[i], &q = b.parts[i];
    if (p.id != q.id || p.parent_id != q.parent_id || p.type != q.type || p.level != q.level ||
        p.position_m != q.position_m || p.size_m != q.size_m || p.orientation.coeffs() != q.orientation.coeffs())
      return false;
  }
  for (std::size_t i = 0; i < a.capsules.size(); ++i)
    if (a.capsules[i].a_m != b.capsules[i].a_m || a.capsules[i].b_m != b.capsules[i].b_m ||
        a.capsules[i].radius_m != b.capsules[i].radius_m || a.capsules[i].part_id != b.capsules[i].part_id)
      return false;
  return true;
}

/// Same part table (ids, types, parents, poses, sizes) — detail must not change it.
inline bool samePartTable(const PlantGeometry& a, const PlantGeometry& b) {
  if (a.parts.size() != b.parts.size()) return false;
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const Part &p = a.parts[i], &q = b.parts[i];
    if (p.id != q.id || p.parent_id != q.parent_id || p.type != q.type || p.level != q.level ||
        p.position_m != q.position_m || p.size_m != q.size_m)
      return false;
  }
  return true;
}

inline std::size_t countParts(const PlantGeometry& g, PartType type, int level = -1) {
  std::size_t n = 0;
  for (const Part& p : g.parts)
    if (p.type == type && (level < 0 || p.level == level)) ++n;
  return n;
}

}  // namespace structural_test
}  // namespace agri_fly
