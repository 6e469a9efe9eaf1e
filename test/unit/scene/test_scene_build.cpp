// Building scenes: placement statistics against the parameters, missing-plant rate, part-id
// assignment, LOD chunks, structures and determinism (seed, thread count).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <set>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/structures.h"
#include "agri_fly/scene/scene.h"
#include "scene_test_support.h"

namespace agri_fly {
namespace {

using test_support::StickModels;

SceneParams gridScene(int rows, int plants, double row_spacing, double plant_spacing) {
  SceneParams p;
  p.name = "grid";
  p.seed = 11;
  PlantBlockParams b;
  b.species = {{"stick", 1.0}};
  b.rows = rows;
  b.plants_per_row = plants;
  b.row_spacing_m = row_spacing;
  b.plant_spacing_m = plant_spacing;
  b.yaw_jitter_deg = 0.0;
  p.blocks = {b};
  return p;
}

TEST(SceneBuild, ExactGridWithoutJitterAlongTheRowDirection) {
  StickModels models;
  SceneParams p = gridScene(3, 4, 6.5, 5.0);
  p.blocks[0].origin_m = {10.0, -2.0, 0.0};
  p.blocks[0].row_direction_deg = 30.0;
  const Scene scene(p, models.factory());
  ASSERT_EQ(scene.plants().size(), 12u);
  const double d = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d along(std::cos(d), std::sin(d), 0), across(-std::sin(d), std::cos(d), 0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      const PlacedPlant& pl = scene.plants()[r * 4 + c];
      const Eigen::Vector3d expected = Eigen::Vector3d(10, -2, 0) + r * 6.5 * across + c * 5.0 * along;
      EXPECT_LT((pl.pose.translation() - expected).norm(), 1e-9) << r << "," << c;
      // Yaw jitter 0: every plant faces along the row.
      EXPECT_NEAR(std::atan2(pl.pose.linear()(1, 0), pl.pose.linear()(0, 0)), d, 1e-9);
    }
}

TEST(SceneBuild, JitterScaleAndMissingStatisticsMatchTheParameters) {
  StickModels models;
  SceneParams p = gridScene(40, 50, 3.0, 2.0);
  PlantBlockParams& b = p.blocks[0];
  b.position_jitter_m = 0.15;
  b.yaw_jitter_deg = 30.0;
  b.scale_mean = 1.2;
  b.scale_sigma = 0.1;
  b.missing_probability = 0.2;
  b.lods = {SceneLodParams{}};
  b.lods[0].detail.leaves = false;
  p.ground.enabled = false;
  const Scene scene(p, models.factory());
  const double slots = 40 * 50;
  const double n = static_cast<double>(scene.plants().size());
  // Missing rate: binomial, 4 sigma.
  const double sigma_missing = std::sqrt(slots * 0.2 * 0.8);
  EXPECT_NEAR(slots - n, slots * 0.2, 4 * sigma_missing);
  double sx = 0, sxx = 0, ss = 0, sss = 0, max_yaw = 0;
  for (const PlacedPlant& pl : scene.plants()) {
    // Residual from the nearest grid node (jitter << spacing).
    const double gx = std::round(pl.pose.translation().x() / 2.0) * 2.0;
    const double gy = std::round(pl.pose.translation().y() / 3.0) * 3.0;
    const double dx = pl.pose.translation().x() - gx, dy = pl.pose.translation().y() - gy;
    sx += dx + dy;
    sxx += dx * dx + dy * dy;
    ss += pl.scale;
    sss += pl.scale * pl.scale;
    max_yaw = std::max(max_yaw, std::abs(std::atan2(pl.pose.linear()(1, 0), pl.pose.linear()(0, 0))));
    EXPECT_GE(pl.scale, 1.2 - 3 * 0.1 - 1e-12);
    EXPECT_LE(pl.scale, 1.2 + 3 * 0.1 + 1e-12);
    EXPECT_DOUBLE_EQ(pl.pose.translation().z(), 0.0);
  }
  const double m = 2 * n;
  EXPECT_NEAR(sx / m, 0.0, 4 * 0.15 / std::sqrt(m));
  EXPECT_NEAR(std::sqrt(sxx / m), 0.15, 0.15 * 0.05);
  const double mean_scale = ss / n;
  EXPECT_NEAR(mean_scale, 1.2, 4 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sss / n - mean_scale * mean_scale), 0.1, 0.1 * 0.06);  // clamp at 3 sigma: -1.1 %
  EXPECT_LE(max_yaw, 30.0 * M_PI / 180.0 + 1e-9);
  EXPECT_GT(max_yaw, 29.0 * M_PI / 180.0);
  // Scaled geometry: each trunk's length is 3 m times the plant's scale.
  for (const PlacedPlant& pl : scene.plants()) {
    const Part& trunk = scene.part(pl.first_part_id);
    ASSERT_EQ(trunk.type, PartType::kTrunk);
    EXPECT_NEAR(trunk.size_m.z(), 3.0 * pl.scale, 1e-5);
  }
}

TEST(SceneBuild, WeightedMixFrequencies) {
  StickModels models;
  SceneParams p = gridScene(30, 40, 3.0, 2.0);
  p.blocks[0].species = {{"stick", 3.0}, {"twig", 1.0}};
  p.blocks[0].lods = {SceneLodParams{}};
  p.blocks[0].lods[0].detail.leaves = false;
  const Scene scene(p, models.factory());
  double sticks = 0;
  for (const auto& pl : scene.plants()) sticks += pl.species == "stick";
  const double n = static_cast<double>(scene.plants().size());
  EXPECT_NEAR(sticks / n, 0.75, 4 * std::sqrt(0.75 * 0.25 / n));
}

TEST(SceneBuild, PartIdsAreDenseAndEveryTriangleBelongsToItsPlant) {
  StickModels models;
  SceneParams p = gridScene(2, 3, 6.5, 5.0);
  p.blocks[0].lods = {SceneLodParams{}, SceneLodParams{}};
  p.blocks[0].lods[0].max_distance_m = 30.0f;
  p.blocks[0].lods[1].max_distance_m = 100.0f;
  p.blocks[0].lods[1].detail.leaves = false;
  p.blocks[0].lods[1].detail.max_meshed_level = 0;
  p.blocks[0].trellis.enabled = true;
  StructureParams table;
  table.type = "strawberry_table";
  table.origin_m = {0, 20, 0};
  p.structures = {table};
  const Scene scene(p, models.factory());
  const auto& parts = scene.parts();
  for (std::size_t i = 0; i < parts.size(); ++i) ASSERT_EQ(parts[i].id, i + 1);
  EXPECT_EQ(scene.part(1).type, PartType::kGround);
  EXPECT_THROW(scene.part(0), std::out_of_range);
  EXPECT_THROW(scene.part(static_cast<PartId>(parts.size() + 1)), std::out_of_range);
  // 6 plants x (trunk, 2 branches, 6 leaves, fruit) = 60 plant parts.
  const auto counts = scene.partCountsByType();
  EXPECT_EQ(counts[static_cast<int>(PartType::kTrunk)], 6u);
  EXPECT_EQ(counts[static_cast<int>(PartType::kBranch)], 12u);
  EXPECT_EQ(counts[static_cast<int>(PartType::kLeaf)], 36u);
  EXPECT_EQ(counts[static_cast<int>(PartType::kFruit)], 6u);
  EXPECT_GT(counts[static_cast<int>(PartType::kStructure)], 0u);
  for (const PlacedPlant& pl : scene.plants()) {
    EXPECT_EQ(pl.part_count, 10u);
    const auto ids = scene.partsOfPlant(pl.plant_id);
    ASSERT_EQ(ids.size(), 10u);
    for (PartId id : ids) {
      EXPECT_EQ(scene.part(id).plant_id, pl.plant_id);
      const PartId parent = scene.part(id).parent_id;
      if (parent != kNoPart) {
        EXPECT_EQ(scene.part(parent).plant_id, pl.plant_id);  // rebased within the plant
      }
    }
    EXPECT_EQ(scene.part(pl.first_part_id).parent_id, kNoPart);
  }
  EXPECT_TRUE(scene.partsOfPlant(0).empty());
  EXPECT_TRUE(scene.partsOfPlant(7).empty());
  // Chunks: ground, 6 plants (2 LODs), 2 trellis rows, 1 table; all LOD ids within the owner's range.
  std::size_t plant_chunks = 0;
  for (const SceneChunk& c : scene.chunks()) {
    ASSERT_EQ(c.lods.size(), c.lod_max_distance_m.size());
    EXPECT_EQ(c.lods[0].validate(), "");
    for (std::size_t l = 0; l < c.lods.size(); ++l) {
      for (PartId id : c.lods[l].triangle_part_ids) {
        ASSERT_GE(id, 1u);
        ASSERT_LE(id, parts.size());
        EXPECT_EQ(scene.part(id).plant_id, c.plant_id);
      }
      EXPECT_TRUE(c.bounds.contains(c.lods[l].bounds())) << "LOD " << l << " outside the chunk bounds";
    }
    if (c.plant_id) {
      ++plant_chunks;
      ASSERT_EQ(c.lods.size(), 2u);
      EXPECT_LT(c.lods[1].triangleCount(), c.lods[0].triangleCount());
      EXPECT_FLOAT_EQ(c.lod_max_distance_m[1], 100.0f);
    }
  }
  EXPECT_EQ(plant_chunks, 6u);
  EXPECT_EQ(scene.chunks().size(), 1u + 6u + 2u + 1u);
  EXPECT_EQ(scene.fixtures().size(), 1u + 2u + 1u);
  // Part poses lie on their meshes: a trunk's centre is on its axis, 0.1 m from its surface.
  for (const PlacedPlant& pl : scene.plants()) {
    PartId nearest = kNoPart;
    const float d = scene.distanceToWoody(scene.part(pl.first_part_id).position_m, &nearest);
    EXPECT_NEAR(d, -0.1f, 1e-4f);
    EXPECT_EQ(nearest, pl.first_part_id);
  }
}

TEST(SceneBuild, SameSeedIdenticalWhateverTheThreadCountOtherSeedDiffers) {
  StickModels models;
  SceneParams p = gridScene(4, 5, 3.0, 2.0);
  p.blocks[0].position_jitter_m = 0.2;
  p.blocks[0].yaw_jitter_deg = 180;
  p.blocks[0].missing_probability = 0.2;
  p.build_threads = 1;
  const Scene a(p, models.factory());
  p.build_threads = 2;
  const Scene b(p, models.factory());
  p.seed = 12;
  const Scene c(p, models.factory());
  ASSERT_EQ(a.parts().size(), b.parts().size());
  for (std::size_t i = 0; i < a.parts().size(); ++i) {
    EXPECT_EQ(a.parts()[i].position_m, b.parts()[i].position_m);
    EXPECT_EQ(a.parts()[i].orientation.coeffs(), b.parts()[i].orientation.coeffs());
  }
  ASSERT_EQ(a.chunks().size(), b.chunks().size());
  for (std::size_t i = 0; i < a.chunks().size(); ++i) {
    ASSERT_EQ(a.chunks()[i].lods[0].vertices_m, b.chunks()[i].lods[0].vertices_m);
    ASSERT_EQ(a.chunks()[i].lods[0].triangle_part_ids, b.chunks()[i].lods[0].triangle_part_ids);
  }
  bool differs = a.plants().size() != c.plants().size();
  for (std::size_t i = 0; !differs && i < a.plants().size(); ++i)
    differs = !a.plants()[i].pose.isApprox(c.plants()[i].pose);
  EXPECT_TRUE(differs);
}

TEST(SceneBuild, TiersRepeatTheGridAtEachHeight) {
  StickModels models;
  SceneParams p = gridScene(2, 3, 1.0, 0.5);
  p.blocks[0].tier_heights_m = {0.3, 1.0, 1.7};
  const Scene scene(p, models.factory());
  ASSERT_EQ(scene.plants().size(), 18u);
  std::multiset<double> heights;
  for (const auto& pl : scene.plants()) heights.insert(pl.pose.translation().z());
  EXPECT_EQ(heights.count(0.3), 6u);
  EXPECT_EQ(heights.count(1.0), 6u);
  EXPECT_EQ(heights.count(1.7), 6u);
}

TEST(SceneBuild, TrellisPostsAndWiresSpanEachRow) {
  StickModels models;
  SceneParams p = gridScene(2, 5, 3.0, 2.0);  // rows 8 m long
  RowTrellisParams& t = p.blocks[0].trellis;
  t.enabled = true;
  t.end_overhang_m = 1.0;  // trellis from x = -1 to 9
  t.trellis.post_spacing_m = 2.5;
  const Scene scene(p, models.factory());
  TrellisParams one_row = t.trellis;
  one_row.row_length_m = 10.0;
  const std::size_t per_row = generateTrellis(one_row, PlantDetailParams{}).parts.size();
  EXPECT_EQ(one_row.postCount(), 5);
  EXPECT_EQ(scene.partCountsByType()[static_cast<int>(PartType::kStructure)], 2 * per_row);
  EXPECT_EQ(scene.fixtures().size(), 1u + 2u);  // ground + one trellis per row
  for (const PlacedPlant& f : scene.fixtures()) {
    if (f.species != "trellis") continue;
    EXPECT_NEAR(f.world_bounds.min().x(), -1.0f, 0.1f);  // end posts at the overhang (+- post radius)
    EXPECT_NEAR(f.world_bounds.max().x(), 9.0f, 0.1f);
  }
  // The fruiting wire (0.9 m, on the row line) blocks a ray across the row between the posts.
  const auto hit = scene.raycast({3.0f, -1.0f, 0.9f}, {0, 1, 0}, 5.0f);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(scene.part(hit->part_id).type, PartType::kStructure);
  // The wire is a faceted tube: the ray meets a facet between its inscribed and outer radius.
  const float r = static_cast<float>(t.trellis.wire_radius_m);
  EXPECT_GE(hit->distance_m, 1.0f - r - 1e-5f);
  EXPECT_LE(hit->distance_m, 1.0f - 0.4f * r);
  // The first end post stands at x = -1 m: a drone there touches it.
  const auto contact = scene.sphereCollision({-1.0f, 0.0f, 1.0f}, 0.2f);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->type, PartType::kStructure);
  EXPECT_EQ(contact->plant_id, 0u);
}

TEST(SceneBuild, BenchTopAndRackTraysAtTheirHeights) {
  StickModels models;
  SceneParams p;
  p.name = "structures";
  StructureParams bench;
  bench.type = "bench";
  bench.bench.length_m = 6;
  bench.bench.width_m = 1;
  bench.bench.top_height_m = 0.9;
  StructureParams rack;
  rack.type = "vertical_farm_rack";
  rack.origin_m = {0, 5, 0};
  rack.yaw_deg = 90;  // its length runs along +y
  rack.vertical_farm_rack.length_m = 6;
  rack.vertical_farm_rack.depth_m = 1;
  rack.vertical_farm_rack.tiers = 3;
  rack.vertical_farm_rack.first_tier_height_m = 0.6;
  rack.vertical_farm_rack.tier_spacing_m = 0.7;
  p.structures = {bench, rack};
  const Scene scene(p, models.factory());
  EXPECT_TRUE(scene.plants().empty());
  auto hit = scene.raycast({0.3f, 0.1f, 5.0f}, {0, 0, -1}, 10.0f);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 5.0f - 0.9f, 1e-5f);
  EXPECT_NEAR(hit->normal.z(), 1.0f, 1e-6f);
  // From above, the top tray's light fixture is hit first; from 0.1 m up, the lowest tray's underside.
  hit = scene.raycast({0.1f, 5.3f, 0.1f}, {0, 0, 1}, 10.0f);
  ASSERT_TRUE(hit);
  const VerticalFarmRackParams& r = rack.vertical_farm_rack;
  EXPECT_NEAR(hit->distance_m, r.tierHeightM(0) - r.tray_thickness_m - 0.1, 1e-4f);
  // Rotated 90 deg: the rack spans y in [2, 8] and x in [-0.5, 0.5].
  const PlacedPlant& placed = scene.fixtures().back();
  EXPECT_NEAR(placed.world_bounds.min().y(), 2.0f, 0.05f);
  EXPECT_NEAR(placed.world_bounds.max().y(), 8.0f, 0.05f);
  EXPECT_NEAR(placed.world_bounds.max().x(), 0.5f, 0.05f);
  // A sphere resting 0.1 m above the bench top penetrates it by radius - 0.1.
  const auto contact = scene.sphereCollision({0.3f, 0.1f, 1.0f}, 0.15f);
  ASSERT_TRUE(contact);
  EXPECT_NEAR(contact->penetration_m, 0.05f, 1e-4f);
}

}  // namespace
}  // namespace agri_fly
