// The living canopy in the scene's queries: a branch swaying in the wind hits a vehicle hovering
// beside it, and the hit names that branch, while the same vehicle is clear of the still canopy.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "../scene/scene_test_support.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/sway/canopy_sway.h"

namespace agri_fly {
namespace {

// A trunk 2 m tall and one thin branch (1.4 m, 1.2 cm across) from 1.6 m, sideways.
PlantGeometry thinBranchPlant() {
  PlantGeometry g;
  g.species = "thin";
  const PartId trunk = test_support::addPart(&g, PartType::kTrunk, 0, kNoPart, {0, 0, 1.0f}, {0.2f, 0.2f, 2.0f});
  test_support::addTube(&g, trunk, {0, 0, 0}, {0, 0, 2.0f}, 0.1f, 8);
  const Eigen::Vector3f a(0, 0, 1.6f), tip(0, 1.4f, 1.7f);
  const PartId branch =
      test_support::addPart(&g, PartType::kBranch, 1, trunk, 0.5f * (a + tip), {0.012f, 0.012f, (tip - a).norm()});
  test_support::addTube(&g, branch, a, tip, 0.006f, 6);
  return g;
}

ScenePartMotion motionAt(const CanopySway& sway, const Scene& scene, double t_s) {
  ScenePartMotion m;
  m.transform = [&sway, t_s](PartId id) { return sway.transformOf(id, t_s); };
  for (const Part& p : scene.parts()) m.max_displacement_m = std::max(m.max_displacement_m, sway.maxDisplacementM(p.id));
  return m;
}

TEST(SwayInTheScene, ASwayingBranchHitsAHoveringVehicleAndIsNamed) {
  test_support::StickModels models;
  std::ofstream(models.path("species/thin.yaml")) << "model: thin\n";
  PlantFactory factory = models.factory();
  factory.registerModel("thin", [](const YamlReader&, std::uint64_t, const PlantDetailParams&) { return thinBranchPlant(); });
  SceneParams params;
  params.name = "sway";
  PlantBlockParams block;
  block.species = {{"thin", 1.0}};
  params.blocks = {block};
  params.ground.size_m = {10, 10};
  const Scene scene(params, factory);

  PartId branch = kNoPart;
  for (const Part& p : scene.parts())
    if (p.type == PartType::kBranch) branch = p.id;
  ASSERT_NE(branch, kNoPart);
  const Capsule* capsule = nullptr;
  for (const Capsule& c : scene.capsules())
    if (c.part_id == branch) capsule = &c;
  ASSERT_NE(capsule, nullptr);

  WindParams wind;
  wind.speed_mps = 8.0;  // at the 2 m canopy top: 6.3 m/s at the branch
  wind.direction_deg = 0.0;
  wind.turbulence_intensity = 0.4;
  wind.canopy_height_m = 2.0;
  const CanopySway sway(scene.parts(), SwayParams(), wind, 3);
  ASSERT_TRUE(sway.moving());

  // When over 20 s does the tip move farthest from rest, and where to?
  double worst_t = 0.0;
  float worst = 0.0f;
  for (double t = 0.0; t < 20.0; t += 0.01) {
    const float d = (sway.transformOf(branch, t) * capsule->b_m - capsule->b_m).norm();
    if (d > worst) worst = d, worst_t = t;
  }
  ASSERT_GT(worst, 0.02f);  // a thin branch moves centimetres
  ASSERT_LE(worst, sway.maxDisplacementM(branch));
  const Eigen::Vector3f moved_tip = sway.transformOf(branch, worst_t) * capsule->b_m;
  const Eigen::Vector3f away = (moved_tip - capsule->b_m).normalized();
  // A vehicle (0.15 m sphere) hovering just beyond the swung tip's surface, half the swing out:
  // clear of the branch at rest, hit at worst_t.
  const float r = 0.15f;
  const Eigen::Vector3f hover = capsule->b_m + away * (0.5f * worst + r + capsule->radius_m);
  EXPECT_FALSE(scene.sphereCollision(hover, r));
  const auto hit = scene.sphereCollision(hover, r, false, motionAt(sway, scene, worst_t));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->part_id, branch);
  EXPECT_EQ(hit->type, PartType::kBranch);
  EXPECT_NEAR(hit->penetration_m, 0.5f * worst, 0.1f * worst);
  // The clearance the scene reports follows the branch: less than at rest at that instant.
  PartId nearest = kNoPart;
  EXPECT_LT(scene.distanceToWoody(hover, &nearest, motionAt(sway, scene, worst_t)), 0.0f + r);
  EXPECT_EQ(nearest, branch);
  EXPECT_GT(scene.distanceToWoody(hover), r);
}

}  // namespace
}  // namespace agri_fly
