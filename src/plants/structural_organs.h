#pragma once
// Private helpers of the structural crop generators (vsp_grapevine.cpp, strawberry.cpp,
// tomato.cpp, lettuce.cpp): random streams, directions, and meshing of stems and leaves under the
// detail settings. Not installed; not part of the public API.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "agri_fly/common/random.h"
#include "agri_fly/plants/mesh_builders.h"
#include "agri_fly/plants/structural_plants.h"
#include "structural_builder.h"

namespace agri_fly {
namespace structural {

constexpr float kPi = 3.14159265358979f;

// Every random draw happens whatever the detail, so the part table never depends on detail.
// Each organ family draws from its own derived stream, so e.g. more leaves do not move berries.
enum Stream : std::uint64_t { kStreamWood = 1, kStreamLeaves = 2, kStreamFruit = 3 };

inline float uniformF(Random& rng, double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); }

inline Eigen::Vector3f radial(float azimuth) { return Eigen::Vector3f(std::cos(azimuth), std::sin(azimuth), 0.0f); }

/// Unit direction with polar angle `lean` from +z toward azimuth `az`.
inline Eigen::Vector3f leaning(float lean, float az) {
  return Eigen::Vector3f(std::sin(lean) * std::cos(az), std::sin(lean) * std::sin(az), std::cos(lean));
}

/// What the detail settings mesh.
struct MeshPolicy {
  explicit MeshPolicy(const PlantDetailParams& d) : detail(d) {
    leaf_style.segments_along = d.leaf_single_quad ? 0 : 3;
    leaf_style.segments_across = 2;
  }
  bool meshLevel(int level) const { return level <= detail.max_meshed_level; }
  int facets(int level) const { return std::max(3, level == 0 ? detail.trunk_facets : detail.branch_facets); }
  /// Small organs (berries) get fewer subdivisions than the detail's fruit default.
  int smallFruitSubdivisions() const { return std::max(0, detail.fruit_subdivisions - 2); }
  int fruitSubdivisions() const { return std::max(0, std::min(5, detail.fruit_subdivisions)); }

  const PlantDetailParams& detail;
  LeafStyle leaf_style;
};

inline void meshStem(TriangleMesh* mesh, const MeshPolicy& policy, int level,
                     const std::vector<Eigen::Vector3f>& points, const std::vector<float>& radii, PartId part,
                     Rgb8 color, bool cap_start = false) {
  if (!policy.meshLevel(level)) return;
  TubeStyle style;
  style.facets = policy.facets(level);
  style.cap_start = cap_start;
  style.cap_end = true;
  structural::growFor(mesh, 1024, 2048);
  appendTube(mesh, points, radii, style, part, color);
}

/// Adds a leaf part whose pose is the blade centre and meshes it when leaves are on.
inline PartId addLeaf(PartTableBuilder* table, TriangleMesh* mesh, const MeshPolicy& policy, PartId parent,
                      const Eigen::Vector3f& base_m, const Eigen::Matrix3f& frame, float length_m, float width_m,
                      Rgb8 color, LeafOutline outline, float fold_rad = 0.0f) {
  const Eigen::Quaternionf q(frame);
  const Eigen::Vector3f center = base_m + frame.col(1) * (0.5f * length_m);
  const PartId id = table->add(PartType::kLeaf, 0, parent, center, q, Eigen::Vector3f(width_m, length_m, 0.0f));
  if (policy.detail.leaves) {
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.linear() = frame;
    pose.translation() = base_m;
    LeafStyle style = policy.leaf_style;
    style.outline = outline;
    style.fold_rad = style.segments_along > 0 ? fold_rad : 0.0f;  // a single quad stays flat
    structural::growFor(mesh, 1024, 2048);
    appendLeaf(mesh, pose, length_m, width_m, style, id, color);
  }
  return id;
}

}  // namespace structural
}  // namespace agri_fly
