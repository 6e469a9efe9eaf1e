#pragma once
// The ground-truth unit of a scene: every trunk, branch, leaf, fruit, flower and structure piece
// is a Part with a stable id. Renderers map pixels to part ids; the scene manager publishes parts.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>

namespace agri_fly {

/// Part ids are unique within a scene; 0 means "nothing" (sky, background) in instance images.
using PartId = std::uint32_t;
constexpr PartId kNoPart = 0;

enum class PartType : std::uint8_t {
  kGround = 0,
  kTrunk = 1,
  kBranch = 2,
  kLeaf = 3,
  kFruit = 4,
  kFlower = 5,
  kStructure = 6,
};
constexpr int kPartTypeCount = 7;

/// "ground", "trunk", "branch", "leaf", "fruit", "flower", "structure".
const char* partTypeName(PartType type);
/// Inverse of partTypeName; returns false for an unknown name.
bool parsePartType(const std::string& name, PartType* type);

struct Part {
  PartId id = kNoPart;
  std::uint32_t plant_id = 0;       ///< 0 for scene-level parts (ground, structures not owned by a plant)
  PartType type = PartType::kGround;
  std::uint8_t level = 0;           ///< branch level (trunk 0, first branches 1, ...); 0 for non-woody
  PartId parent_id = kNoPart;       ///< the part this one grows on
  Eigen::Vector3f position_m = Eigen::Vector3f::Zero();  ///< world (or plant-local before placement)
  /// Local frame: +z along a stem's growth / a leaf's normal / a fruit's hanging axis.
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  /// Extent along the local axes [m]: stems (2r, 2r, length), leaves (width, length, 0), fruit (2r, 2r, 2r).
  Eigen::Vector3f size_m = Eigen::Vector3f::Zero();
};

}  // namespace agri_fly
