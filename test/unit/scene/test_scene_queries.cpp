// Spatial queries against closed-form cases and brute force over every capsule and triangle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../../../src/scene/geometry_queries.h"
#include "agri_fly/common/random.h"
#include "agri_fly/scene/scene.h"
#include "scene_test_support.h"

namespace agri_fly {
namespace {

using test_support::StickModels;

Scene orchard(const PlantFactory& factory) {
  SceneParams p;
  p.name = "queries";
  p.seed = 5;
  PlantBlockParams b;
  b.species = {{"stick", 2.0}, {"twig", 1.0}};
  b.rows = 4;
  b.plants_per_row = 6;
  b.row_spacing_m = 3.0;
  b.plant_spacing_m = 2.0;
  b.position_jitter_m = 0.3;
  b.scale_sigma = 0.1;
  b.trellis.enabled = true;
  p.blocks = {b};
  p.ground.size_m = {40, 40};
  p.ground.center_m = {5, 4};
  return Scene(p, factory);
}

TEST(GeometryPrimitives, ClosedForms) {
  using namespace scene_detail;
  EXPECT_TRUE(closestPointOnSegment({5, 1, 0}, {0, 0, 0}, {2, 0, 0}).isApprox(Eigen::Vector3f(2, 0, 0)));
  EXPECT_TRUE(closestPointOnSegment({1, 1, 0}, {0, 0, 0}, {2, 0, 0}).isApprox(Eigen::Vector3f(1, 0, 0)));
  const Eigen::Vector3f a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closestPointOnTriangle({0.2f, 0.2f, 3}, a, b, c).isApprox(Eigen::Vector3f(0.2f, 0.2f, 0)));
  EXPECT_TRUE(closestPointOnTriangle({-1, -1, 0}, a, b, c).isApprox(a));
  EXPECT_TRUE(closestPointOnTriangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3f(0.5f, 0.5f, 0)));
  float t = 0;
  EXPECT_TRUE(rayTriangle({0.25f, 0.25f, 2}, {0, 0, -1}, a, b, c, &t));
  EXPECT_FLOAT_EQ(t, 2.0f);
  EXPECT_FALSE(rayTriangle({0.75f, 0.75f, 2}, {0, 0, -1}, a, b, c, &t));
  EXPECT_FALSE(rayTriangle({0.25f, 0.25f, 2}, {0, 0, 1}, a, b, c, &t));  // behind the origin
}

TEST(SceneQueries, GroundClosedForms) {
  StickModels models;
  const Scene scene = orchard(models.factory());
  // Far from every plant (x = 20 is beyond the block), inside the ground.
  const auto hit = scene.raycast({20, 20, 10}, {0, 0, -2}, 50);
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->distance_m, 10.0f);
  EXPECT_EQ(scene.part(hit->part_id).type, PartType::kGround);
  EXPECT_TRUE(hit->normal.isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_FALSE(scene.raycast({20, 20, 10}, {0, 0, -1}, 9.5f));
  EXPECT_FALSE(scene.raycast({20, 20, 10}, {0, 0, 1}, 50));
  const auto contact = scene.sphereCollision({20, 20, 0.1f}, 0.3f);
  ASSERT_TRUE(contact);
  EXPECT_EQ(contact->type, PartType::kGround);
  EXPECT_NEAR(contact->penetration_m, 0.2f, 1e-6f);
  EXPECT_FALSE(scene.sphereCollision({20, 20, 0.5f}, 0.3f));
  EXPECT_FALSE(scene.sphereCollision({40, 40, 0.1f}, 0.3f));  // off the ground's extent
}

TEST(SceneQueries, AgreeWithBruteForceOnRandomQueries) {
  StickModels models;
  const Scene scene = orchard(models.factory());
  Random rng(99);
  const auto& capsules = scene.capsules();
  ASSERT_GT(capsules.size(), 50u);
  int sphere_contacts = 0, soft_contacts = 0, ray_hits = 0;
  for (int q = 0; q < 3000; ++q) {
    const Eigen::Vector3f p(rng.uniform(-2, 18), rng.uniform(-2, 11), rng.uniform(-0.2, 3.5));
    // Woody distance.
    float best = std::numeric_limits<float>::infinity();
    PartId best_id = kNoPart;
    for (const Capsule& c : capsules) {
      const float d = (p - scene_detail::closestPointOnSegment(p, c.a_m, c.b_m)).norm() - c.radius_m;
      if (d < best) best = d, best_id = c.part_id;
    }
    PartId nearest = kNoPart;
    const float d = scene.distanceToWoody(p, &nearest);
    ASSERT_FLOAT_EQ(d, best) << q;
    if (nearest != best_id) {
      ASSERT_FLOAT_EQ(d, best);  // a tie
    }

    // Sphere collision: deepest contact over capsules, ground and (soft) triangles.
    const float r = static_cast<float>(rng.uniform(0.05, 0.6));
    for (bool soft : {false, true}) {
      float deepest = 0.0f;
      for (const Capsule& c : capsules)
        deepest = std::max(deepest, r + c.radius_m - (p - scene_detail::closestPointOnSegment(p, c.a_m, c.b_m)).norm());
      if (std::abs(p.x() - 5) <= 20 && std::abs(p.y() - 4) <= 20) deepest = std::max(deepest, r - p.z());
      for (const SceneChunk& chunk : scene.chunks()) {
        const TriangleMesh& m = chunk.lods[0];
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
          const PartType type = scene.part(m.triangle_part_ids[t]).type;
          const bool rigid = type == PartType::kStructure;
          const bool leafy = type == PartType::kLeaf || type == PartType::kFruit || type == PartType::kFlower;
          if (!rigid && !(soft && leafy)) continue;
          const auto& tri = m.triangles[t];
          const Eigen::Vector3f cp = scene_detail::closestPointOnTriangle(p, m.vertices_m[tri[0]], m.vertices_m[tri[1]],
                                                                          m.vertices_m[tri[2]]);
          deepest = std::max(deepest, r - (p - cp).norm());
        }
      }
      const auto contact = scene.sphereCollision(p, r, soft);
      if (deepest > 0.0f) {
        ASSERT_TRUE(contact.has_value()) << q;
        ASSERT_NEAR(contact->penetration_m, deepest, 1e-5f) << q;
        (soft ? soft_contacts : sphere_contacts)++;
      } else {
        ASSERT_FALSE(contact.has_value()) << q;
      }
    }

    // Ray cast: nearest hit over every triangle.
    const Eigen::Vector3f dir = rng.gaussian3(1.0).cast<float>().normalized();
    float t_best = 8.0f;
    PartId hit_id = kNoPart;
    for (const SceneChunk& chunk : scene.chunks()) {
      const TriangleMesh& m = chunk.lods[0];
      for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const auto& tri = m.triangles[t];
        float th;
        if (scene_detail::rayTriangle(p, dir, m.vertices_m[tri[0]], m.vertices_m[tri[1]], m.vertices_m[tri[2]], &th) &&
            th <= t_best) {
          if (th < t_best || m.triangle_part_ids[t] < hit_id) hit_id = m.triangle_part_ids[t];
          t_best = th;
        }
      }
    }
    const auto hit = scene.raycast(p, 3.0f * dir, 8.0f);
    if (hit_id != kNoPart) {
      ASSERT_TRUE(hit.has_value()) << q;
      ASSERT_NEAR(hit->distance_m, t_best, 1e-5f) << q;  // (3 dir) / |3 dir| rounds differently from dir
      ASSERT_TRUE(hit->point_m.isApprox(p + t_best * dir, 1e-4f));
      ASSERT_LE(hit->normal.dot(dir), 0.0f);
      ++ray_hits;
    } else {
      ASSERT_FALSE(hit.has_value()) << q;
    }
  }
  // The sample must exercise both outcomes, or the comparison proves little.
  EXPECT_GT(sphere_contacts, 100);
  EXPECT_GT(soft_contacts, sphere_contacts);
  EXPECT_GT(ray_hits, 300);
  EXPECT_LT(ray_hits, 2900);
}

TEST(SceneQueries, BoxTypeAndPlantPartQueries) {
  StickModels models;
  const Scene scene = orchard(models.factory());
  const Eigen::AlignedBox3f box(Eigen::Vector3f(-1, -1, 0), Eigen::Vector3f(4, 4, 5));
  const auto in_box = scene.partsInBox(box);
  std::size_t brute = 0;
  for (const Part& p : scene.parts()) brute += box.contains(p.position_m);
  EXPECT_EQ(in_box.size(), brute);
  EXPECT_GT(brute, 0u);
  for (PartId id : in_box) EXPECT_TRUE(box.contains(scene.part(id).position_m));
  const auto leaves = scene.partsOfType(PartType::kLeaf);
  EXPECT_EQ(leaves.size(), scene.partCountsByType()[static_cast<int>(PartType::kLeaf)]);
  for (PartId id : leaves) EXPECT_EQ(scene.part(id).type, PartType::kLeaf);
}

}  // namespace
}  // namespace agri_fly
