// The organ builders of structural_organs.h.
#include "structural_organs.h"

namespace agri_fly {
namespace structural {

StructuralBuild::StructuralBuild(const std::string& params_reason, const char* params_name,
                                 const std::string& species, std::uint64_t seed, const PlantDetailParams& detail)
    : GeometryBuild(species),
      policy(detail),
      wood_rng(Random::deriveSeed(seed, kStreamWood)),
      leaf_rng(Random::deriveSeed(seed, kStreamLeaves)),
      fruit_rng(Random::deriveSeed(seed, kStreamFruit)) {
  requireValid(params_reason, params_name);
  requireValid(detail.validate(), "PlantDetailParams");
}

void meshStem(StructuralBuild* b, int level, const std::vector<Eigen::Vector3f>& points_m,
              const std::vector<float>& radii_m, PartId part, Rgb8 color) {
  if (!b->policy.meshLevel(level)) return;
  TubeStyle style;
  style.facets = b->policy.facets(level);
  style.cap_start = false;
  style.cap_end = true;
  growFor(b->mesh(), 1024, 2048);
  appendTube(b->mesh(), points_m, radii_m, style, part, color);
}

PartId addTrunk(StructuralBuild* b, float height_m, float radius_m, float top_radius_m, Rgb8 color) {
  const std::vector<Eigen::Vector3f> points = {Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, height_m)};
  const std::vector<float> radii = {radius_m, top_radius_m};
  const PartId id = b->table()->add(PartType::kTrunk, 0, kNoPart, Eigen::Vector3f::Zero(),
                                    Eigen::Quaternionf::Identity(),
                                    Eigen::Vector3f(2 * radius_m, 2 * radius_m, height_m));
  b->table()->capsulePolyline(points, radii, id);
  meshStem(b, 0, points, radii, id, color);
  return id;
}

PartId addStem(StructuralBuild* b, int level, PartId parent, const std::vector<Eigen::Vector3f>& points_m,
               const std::vector<float>& radii_m, float radius_m, float length_m, Rgb8 color) {
  const PartId id = b->table()->add(PartType::kBranch, level, parent, points_m.front(),
                                    alongZ(points_m.back() - points_m.front()),
                                    Eigen::Vector3f(2 * radius_m, 2 * radius_m, length_m));
  b->table()->capsulePolyline(points_m, radii_m, id);
  meshStem(b, level, points_m, radii_m, id, color);
  return id;
}

PartId addLeaf(StructuralBuild* b, PartId parent, const Eigen::Vector3f& base_m, const Eigen::Matrix3f& frame,
               float length_m, float width_m, Rgb8 color, LeafOutline outline, float fold_rad) {
  const Eigen::Quaternionf q(frame);
  const Eigen::Vector3f center = base_m + frame.col(1) * (0.5f * length_m);
  const PartId id = b->table()->add(PartType::kLeaf, 0, parent, center, q, Eigen::Vector3f(width_m, length_m, 0.0f));
  if (b->policy.detail.leaves) {
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.linear() = frame;
    pose.translation() = base_m;
    LeafStyle style = b->policy.leaf_style;
    style.outline = outline;
    style.fold_rad = style.segments_along > 0 ? fold_rad : 0.0f;  // a single quad stays flat
    growFor(b->mesh(), 1024, 2048);
    appendLeaf(b->mesh(), pose, length_m, width_m, style, id, color);
  }
  return id;
}

}  // namespace structural
}  // namespace agri_fly
