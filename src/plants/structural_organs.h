#pragma once
// Private helpers of the structural crop generators (vsp_grapevine.cpp, strawberry.cpp,
// tomato.cpp, lettuce.cpp): random streams, directions, the build every generator starts with
// (StructuralBuild: validation, geometry, part table, detail policy, random streams) and the
// organs they share (trunk, stems, leaves), meshed under the detail settings
// (structural_organs.cpp). Not installed; not part of the public API.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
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

/// A structural plant under construction: its geometry and part table, the detail policy and
/// the seeded random streams of its organ families.
class StructuralBuild : public GeometryBuild {
 public:
  /// Throws std::invalid_argument("<params_name>: <reason>") unless `params_reason` (the params'
  /// validate()) is empty, and likewise for the detail.
  StructuralBuild(const std::string& params_reason, const char* params_name, const std::string& species,
                  std::uint64_t seed, const PlantDetailParams& detail);

  const MeshPolicy policy;
  Random wood_rng, leaf_rng, fruit_rng;
};

/// Meshes a stem polyline (tube, end capped) when the detail meshes its branch level.
void meshStem(StructuralBuild* b, int level, const std::vector<Eigen::Vector3f>& points_m,
              const std::vector<float>& radii_m, PartId part, Rgb8 color);

/// The plant's main axis: a vertical tube from the origin to height_m, radius_m at the base and
/// top_radius_m at the top; a kTrunk part of size (2 radius, 2 radius, height), capsules and mesh.
PartId addTrunk(StructuralBuild* b, float height_m, float radius_m, float top_radius_m, Rgb8 color);

/// A stem on `parent` along the polyline: a kBranch part at its start with +z toward its end, of
/// size (2 radius_m, 2 radius_m, length_m), capsules and mesh.
PartId addStem(StructuralBuild* b, int level, PartId parent, const std::vector<Eigen::Vector3f>& points_m,
               const std::vector<float>& radii_m, float radius_m, float length_m, Rgb8 color);

/// Adds a leaf part whose pose is the blade centre and meshes it when leaves are on.
PartId addLeaf(StructuralBuild* b, PartId parent, const Eigen::Vector3f& base_m, const Eigen::Matrix3f& frame,
               float length_m, float width_m, Rgb8 color, LeafOutline outline, float fold_rad = 0.0f);

}  // namespace structural
}  // namespace agri_fly
