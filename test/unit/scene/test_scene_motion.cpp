// The spatial queries with the canopy moving (ScenePartMotion): against brute force over every
// capsule and triangle moved the same way, and with no motion the same answers as the static
// queries, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "../../../src/scene/geometry_queries.h"
#include "agri_fly/common/random.h"
#include "agri_fly/scene/scene.h"
#include "scene_test_support.h"

namespace agri_fly {
namespace {

using test_support::StickModels;

Scene rows(const PlantFactory& factory) {
  SceneParams p;
  p.name = "motion";
  p.seed = 8;
  PlantBlockParams b;
  b.species = {{"stick", 2.0}, {"twig", 1.0}};
  b.rows = 3;
  b.plants_per_row = 5;
  b.row_spacing_m = 3.0;
  b.plant_spacing_m = 2.0;
  b.position_jitter_m = 0.3;
  b.trellis.enabled = true;
  p.blocks = {b};
  p.ground.size_m = {30, 30};
  p.ground.center_m = {4, 3};
  return Scene(p, factory);
}

bool rigid(PartType t) { return t == PartType::kStructure || t == PartType::kGround; }
bool soft(PartType t) { return t == PartType::kLeaf || t == PartType::kFruit || t == PartType::kFlower; }

// A rigid motion per part (a turn of up to 0.3 rad about a seeded axis through the part's
// position, then a shift of up to 0.2 m), as a swaying canopy gives one; structures and the
// ground stay. The bound is the largest move of any capsule end or triangle corner (|T x - x| is
// convex in x, so a segment or a triangle moves most at a corner).
struct Motion {
  std::vector<Eigen::Isometry3f> transforms;
  ScenePartMotion query;
};
Motion randomMotion(const Scene& scene, std::uint64_t seed) {
  Motion m;
  Random rng(seed);
  for (const Part& part : scene.parts()) {
    Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
    if (!rigid(part.type)) {
      const Eigen::Vector3f axis = rng.gaussian3(1.0).cast<float>().normalized();
      const float angle = static_cast<float>(rng.uniform(0.0, 0.3));
      const Eigen::Vector3f shift = rng.gaussian3(0.1).cast<float>();
      t = Eigen::Translation3f(part.position_m + shift) * Eigen::AngleAxisf(angle, axis) *
          Eigen::Translation3f(-part.position_m);
    }
    m.transforms.push_back(t);
  }
  float bound = 0.0f;
  for (const Capsule& c : scene.capsules())
    for (const Eigen::Vector3f& x : {c.a_m, c.b_m})
      bound = std::max(bound, (m.transforms[c.part_id - 1] * x - x).norm());
  for (const SceneChunk& chunk : scene.chunks()) {
    const TriangleMesh& mesh = chunk.lods[0];
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f& x = mesh.vertices_m[mesh.triangles[t][k]];
        bound = std::max(bound, (m.transforms[mesh.triangle_part_ids[t] - 1] * x - x).norm());
      }
  }
  const auto table = std::make_shared<const std::vector<Eigen::Isometry3f>>(m.transforms);
  m.query.transform = [table](PartId id) { return (*table)[id - 1]; };
  m.query.max_displacement_m = bound;
  return m;
}

TEST(SceneMotion, MovedPartsAgreeWithBruteForce) {
  StickModels models;
  const Scene scene = rows(models.factory());
  const Motion motion = randomMotion(scene, 17);
  ASSERT_GT(motion.query.max_displacement_m, 0.3f);
  Random rng(23);
  int contacts = 0, soft_contacts = 0, moved_differently = 0;
  for (int q = 0; q < 2000; ++q) {
    const Eigen::Vector3f p(rng.uniform(-2, 11), rng.uniform(-2, 8), rng.uniform(-0.2, 3.5));
    float best = std::numeric_limits<float>::infinity(), rest_best = best;
    for (const Capsule& c : scene.capsules()) {
      const Eigen::Isometry3f& t = motion.transforms[c.part_id - 1];
      best = std::min(best, (p - scene_detail::closestPointOnSegment(p, t * c.a_m, t * c.b_m)).norm() - c.radius_m);
      rest_best = std::min(rest_best, (p - scene_detail::closestPointOnSegment(p, c.a_m, c.b_m)).norm() - c.radius_m);
    }
    PartId nearest = kNoPart;
    ASSERT_FLOAT_EQ(scene.distanceToWoody(p, &nearest, motion.query), best) << q;
    moved_differently += best != rest_best;

    const float r = static_cast<float>(rng.uniform(0.05, 0.6));
    for (bool with_soft : {false, true}) {
      float deepest = 0.0f;
      for (const Capsule& c : scene.capsules()) {
        const Eigen::Isometry3f& t = motion.transforms[c.part_id - 1];
        deepest = std::max(deepest, r + c.radius_m - (p - scene_detail::closestPointOnSegment(p, t * c.a_m, t * c.b_m)).norm());
      }
      if (std::abs(p.x() - 4) <= 15 && std::abs(p.y() - 3) <= 15) deepest = std::max(deepest, r - p.z());
      for (const SceneChunk& chunk : scene.chunks()) {
        const TriangleMesh& m = chunk.lods[0];
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
          const PartId id = m.triangle_part_ids[t];
          const PartType type = scene.part(id).type;
          if (type != PartType::kStructure && !(with_soft && soft(type))) continue;
          const Eigen::Isometry3f& move = motion.transforms[id - 1];
          const auto& tri = m.triangles[t];
          const Eigen::Vector3f cp = scene_detail::closestPointOnTriangle(
              p, move * m.vertices_m[tri[0]], move * m.vertices_m[tri[1]], move * m.vertices_m[tri[2]]);
          deepest = std::max(deepest, r - (p - cp).norm());
        }
      }
      const auto contact = scene.sphereCollision(p, r, with_soft, motion.query);
      if (deepest > 0.0f) {
        ASSERT_TRUE(contact.has_value()) << q;
        ASSERT_NEAR(contact->penetration_m, deepest, 1e-5f) << q;
        (with_soft ? soft_contacts : contacts)++;
      } else {
        ASSERT_FALSE(contact.has_value()) << q;
      }
    }
  }
  EXPECT_GT(contacts, 100);  // both outcomes, and the motion matters
  EXPECT_GT(soft_contacts, contacts);
  EXPECT_GT(moved_differently, 1000);
}

// The identity motion (nothing moves, no slack) answers as the static queries do, bit for bit.
TEST(SceneMotion, StillCanopyIsTheStaticScene) {
  StickModels models;
  const Scene scene = rows(models.factory());
  ScenePartMotion still;
  still.transform = [](PartId) { return Eigen::Isometry3f::Identity(); };
  Random rng(5);
  for (int q = 0; q < 500; ++q) {
    const Eigen::Vector3f p(rng.uniform(-2, 11), rng.uniform(-2, 8), rng.uniform(-0.2, 3.5));
    PartId a = kNoPart, b = kNoPart;
    const float da = scene.distanceToWoody(p, &a), db = scene.distanceToWoody(p, &b, still);
    ASSERT_EQ(da, db);
    ASSERT_EQ(a, b);
    const auto ca = scene.sphereCollision(p, 0.3f, true), cb = scene.sphereCollision(p, 0.3f, true, still);
    ASSERT_EQ(ca.has_value(), cb.has_value());
    if (ca) {
      ASSERT_EQ(ca->part_id, cb->part_id);
      ASSERT_EQ(ca->penetration_m, cb->penetration_m);
    }
  }
}

}  // namespace
}  // namespace agri_fly
