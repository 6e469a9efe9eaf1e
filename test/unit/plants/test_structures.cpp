// Farm structures: trellis rows, greenhouse frames, benches, strawberry tables, vertical-farm racks.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/structures.h"
#include "test_structural_helpers.h"

namespace agri_fly {
namespace {

using structural_test::expectConsistent;
using structural_test::partBounds;

/// Part boxes sorted into "vertical members" (taller than wide) and the rest.
struct Members {
  std::vector<Eigen::AlignedBox3f> vertical, horizontal;
};
Members splitMembers(const PlantGeometry& g) {
  Members m;
  const auto boxes = partBounds(g);
  for (std::size_t id = 1; id < boxes.size(); ++id) {
    const Eigen::Vector3f s = boxes[id].sizes();
    (s.z() > s.head<2>().maxCoeff() ? m.vertical : m.horizontal).push_back(boxes[id]);
  }
  return m;
}

void expectAllStructure(const PlantGeometry& g) {
  for (const Part& p : g.parts) {
    EXPECT_EQ(p.type, PartType::kStructure);
    EXPECT_EQ(p.parent_id, kNoPart);
  }
}

// ---- trellis ------------------------------------------------------------------------------

TEST(Trellis, PostsWiresAndCrossArmsFollowTheParameters) {
  TrellisParams p;  // 30 m row, posts <= 6 m apart, VSP wires
  ASSERT_EQ(p.validate(), "");
  EXPECT_EQ(p.postCount(), 6);
  const PlantGeometry g = generateTrellis(p, PlantDetailParams());
  EXPECT_EQ(g.species, "trellis");
  expectConsistent(g, true);
  expectAllStructure(g);
  // 6 posts + 2 cross-arm heights x 6 posts + 5 wires.
  ASSERT_EQ(g.parts.size(), 6u + 12u + 5u);
  const auto boxes = partBounds(g);
  std::vector<float> post_x;
  for (int i = 0; i < 6; ++i) {
    const Eigen::AlignedBox3f& b = boxes[i + 1];
    EXPECT_NEAR(b.min().z(), 0.0f, 1e-5f);
    EXPECT_NEAR(b.max().z(), p.post_height_m, 1e-5f);
    // A faceted cylinder's box is between cos(pi / facets) and 1 times the radius.
    const float r = 0.5f * b.sizes().head<2>().maxCoeff();
    const float expected_r = static_cast<float>((i == 0 || i == 5) ? p.end_post_radius_m : p.post_radius_m);
    EXPECT_LE(r, expected_r + 1e-5f);
    EXPECT_GE(r, 0.85f * expected_r);
    post_x.push_back(b.center().x());
  }
  EXPECT_NEAR(post_x.front(), -0.5 * p.row_length_m, 1e-4);
  EXPECT_NEAR(post_x.back(), 0.5 * p.row_length_m, 1e-4);
  for (std::size_t i = 1; i < post_x.size(); ++i) EXPECT_LE(post_x[i] - post_x[i - 1], p.post_spacing_m + 1e-4);
  // Wires span the row at their heights and offsets, carried by the cross-arms.
  for (std::size_t w = 0; w < p.wires.size(); ++w) {
    const Part& wire = g.parts[18 + w];
    const Eigen::AlignedBox3f& b = boxes[wire.id];
    EXPECT_NEAR(b.sizes().x(), p.row_length_m, 1e-3);
    EXPECT_NEAR(b.center().z(), p.wires[w].height_m, p.wire_radius_m);
    EXPECT_NEAR(b.center().y(), p.wires[w].lateral_offset_m, p.wire_radius_m);
    if (p.wires[w].lateral_offset_m != 0.0) {
      bool carried = false;
      for (int a = 7; a <= 18; ++a)
        carried |= std::abs(boxes[a].max().z() - (p.wires[w].height_m - p.wire_radius_m)) < 1e-4 &&
                   boxes[a].max().y() >= p.wires[w].lateral_offset_m;
      EXPECT_TRUE(carried) << "wire " << w << " rests on a cross-arm";
    }
  }
}

TEST(Trellis, PostCountRoundsUpToKeepTheSpacing) {
  TrellisParams p;
  p.row_length_m = 10.0;
  p.post_spacing_m = 3.0;
  EXPECT_EQ(p.postCount(), 5);  // 4 gaps of 2.5 m
  p.post_spacing_m = 2.5;
  EXPECT_EQ(p.postCount(), 5);  // exact fit: 4 gaps
  p.post_spacing_m = 100.0;
  EXPECT_EQ(p.postCount(), 2);  // end posts only
  p.wires.clear();
  const PlantGeometry g = generateTrellis(p, PlantDetailParams());
  EXPECT_EQ(g.parts.size(), 2u);
}

// ---- greenhouse ---------------------------------------------------------------------------

TEST(GreenhouseFrame, PostsGuttersRoofAndRidgesMatchTheGeometry) {
  GreenhouseFrameParams p;  // 40 m x 6 spans of 4 m, posts every 5 m, gutter 4.5 m, ridge 5.3 m
  const int nx = p.postLineCount();
  ASSERT_EQ(nx, 9);
  const PlantGeometry g = generateGreenhouseFrame(p, PlantDetailParams());
  EXPECT_EQ(g.species, "greenhouse_frame");
  expectConsistent(g, true);
  expectAllStructure(g);
  const std::size_t posts = nx * (p.spans + 1), gutters = p.spans + 1, roofs = nx * p.spans, ridges = p.spans;
  ASSERT_EQ(g.parts.size(), posts + gutters + roofs + ridges);
  const Eigen::AlignedBox3f all = g.mesh.bounds();
  EXPECT_NEAR(all.sizes().x(), p.length_m + p.post_width_m, 1e-3);
  EXPECT_NEAR(all.max().z(), p.ridge_height_m + 0.5 * p.member_width_m, 1e-3);
  EXPECT_NEAR(all.min().z(), 0.0, 1e-5);
  const auto boxes = partBounds(g);
  for (std::size_t i = posts; i < posts + gutters; ++i)
    EXPECT_NEAR(boxes[i + 1].max().z(), p.gutter_height_m, 1e-4) << "gutter tops at gutter height";
  // Every roof vertex follows the documented roof profile (within the member's half width).
  for (std::size_t t = 0; t < g.mesh.triangles.size(); ++t) {
    const PartId id = g.mesh.triangle_part_ids[t];
    if (id <= posts + gutters || id > posts + gutters + roofs) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f v = g.mesh.vertices_m[g.mesh.triangles[t][k]];
      EXPECT_NEAR(v.z(), p.roofHeightAt(v.y()), 0.8 * p.member_width_m);
    }
  }
  EXPECT_DOUBLE_EQ(p.roofHeightAt(0.5 * p.span_width_m - 0.5 * p.widthM()), p.ridge_height_m);
  EXPECT_DOUBLE_EQ(p.roofHeightAt(-0.5 * p.widthM()), p.gutter_height_m);
  EXPECT_NEAR(p.roofHeightAt(0.25 * p.span_width_m - 0.5 * p.widthM()),
              0.5 * (p.gutter_height_m + p.ridge_height_m), 1e-9)
      << "two roof segments: straight Venlo rafters";
}

TEST(GreenhouseFrame, ArchedRoofFollowsTheSine) {
  GreenhouseFrameParams p;
  p.spans = 1;
  p.span_width_m = 9.6;
  p.roof_segments = 32;
  p.ridge_height_m = 7.0;
  const double quarter = p.roofHeightAt(-0.5 * p.widthM() + 0.25 * p.span_width_m);
  EXPECT_NEAR(quarter, p.gutter_height_m + (p.ridge_height_m - p.gutter_height_m) * std::sin(M_PI / 4), 1e-2);
  expectConsistent(generateGreenhouseFrame(p, PlantDetailParams()), true);
}

// ---- bench and strawberry table -----------------------------------------------------------

TEST(Bench, TopAtItsHeightOnEvenlySpacedLegs) {
  BenchParams p;
  const PlantGeometry g = generateBench(p, PlantDetailParams());
  expectConsistent(g, true);
  expectAllStructure(g);
  ASSERT_EQ(g.parts.size(), 1u + 2u * p.legPairCount());
  const Eigen::AlignedBox3f all = g.mesh.bounds();
  EXPECT_NEAR(all.max().z(), p.top_height_m, 1e-5);
  EXPECT_NEAR(all.sizes().x(), p.length_m, 1e-4);
  EXPECT_NEAR(all.sizes().y(), p.width_m, 1e-4);
  const Members m = splitMembers(g);
  ASSERT_EQ(m.vertical.size(), 2u * p.legPairCount());
  for (const auto& leg : m.vertical) EXPECT_NEAR(leg.max().z(), p.top_height_m - p.top_thickness_m, 1e-5);
  // The slab's capsules cover its full length and width.
  Eigen::AlignedBox3f covered;
  for (const Capsule& c : g.capsules)
    if (c.part_id == 1) {
      covered.extend(c.a_m - Eigen::Vector3f::Constant(c.radius_m));
      covered.extend(c.b_m + Eigen::Vector3f::Constant(c.radius_m));
    }
  EXPECT_NEAR(covered.sizes().x(), p.length_m, 1e-4);
  EXPECT_NEAR(covered.sizes().y(), p.width_m, 1e-4);
  EXPECT_NEAR(covered.sizes().z(), p.top_thickness_m, 1e-4);
}

TEST(StrawberryTable, TroughsAtRimHeightAndPlantSitesOnTheSubstrate) {
  StrawberryTableParams p;
  p.troughs = 2;
  const PlantGeometry g = generateStrawberryTable(p, PlantDetailParams());
  EXPECT_EQ(g.species, "strawberry_table");
  expectConsistent(g, true);
  expectAllStructure(g);
  EXPECT_NEAR(g.mesh.bounds().max().z(), p.rim_height_m, 1e-5);
  // Per trough: bottom, two walls, substrate, legs.
  ASSERT_EQ(g.parts.size(), 2u * (4u + 2u * p.legPairCount()));
  const double spacing = 0.25;
  const auto sites = strawberryTablePlantSites(p, spacing);
  ASSERT_EQ(sites.size(), 2u * 80u);
  for (const auto& s : sites) {
    EXPECT_NEAR(s.z(), p.rim_height_m - p.substrate_below_rim_m, 1e-6);
    EXPECT_LE(std::abs(s.x()), 0.5 * p.length_m - 0.5 * spacing + 1e-4);
    EXPECT_NEAR(std::abs(s.y()), 0.5 * p.trough_spacing_m, 1e-6);
  }
  // The substrate's top is exactly where the plants stand.
  const auto boxes = partBounds(g);
  EXPECT_NEAR(boxes[4].max().z(), p.plantingHeightM(), 1e-5);
  EXPECT_THROW(strawberryTablePlantSites(p, 0.0), std::invalid_argument);
}

// ---- vertical farm ------------------------------------------------------------------------

TEST(VerticalFarmRack, TiersAtTheirHeightsWithLightsAndUprights) {
  VerticalFarmRackParams p;
  const PlantGeometry g = generateVerticalFarmRack(p, PlantDetailParams());
  EXPECT_EQ(g.species, "vertical_farm_rack");
  expectConsistent(g, true);
  expectAllStructure(g);
  const int uprights = 2 * p.uprightsPerSide();
  ASSERT_EQ(g.parts.size(), static_cast<std::size_t>(uprights + p.tiers + p.tiers * p.lights_per_tier));
  const auto boxes = partBounds(g);
  for (int i = 1; i <= uprights; ++i) {
    EXPECT_NEAR(boxes[i].min().z(), 0.0f, 1e-5f);
    EXPECT_NEAR(boxes[i].max().z(), p.uprightHeightM(), 1e-5);
  }
  for (int t = 0; t < p.tiers; ++t) {
    const Eigen::AlignedBox3f& tray = boxes[uprights + 1 + t];
    EXPECT_NEAR(tray.max().z(), p.tierHeightM(t), 1e-5) << "tier " << t;
    EXPECT_NEAR(tray.max().z(), 0.3 + 0.6 * t, 1e-5);
    for (int b = 0; b < p.lights_per_tier; ++b) {
      const Eigen::AlignedBox3f& light = boxes[uprights + p.tiers + 1 + t * p.lights_per_tier + b];
      EXPECT_GT(light.min().z(), tray.max().z() + 0.05) << "growing room between tray and light";
      if (t + 1 < p.tiers) {
        EXPECT_NEAR(light.max().z(), p.tierHeightM(t + 1) - p.tray_thickness_m, 1e-5);
      }
    }
  }
  const auto sites = verticalFarmRackPlantSites(p, 0.2, 0.2);
  const double tray_l = p.length_m - 2 * p.upright_width_m, tray_d = p.depth_m - 2 * p.upright_width_m;
  const int nx = static_cast<int>(tray_l / 0.2), ny = static_cast<int>(tray_d / 0.2);
  ASSERT_EQ(sites.size(), static_cast<std::size_t>(p.tiers * nx * ny));
  for (const auto& s : sites) {
    EXPECT_LE(std::abs(s.x()), 0.5 * tray_l - 0.1 + 1e-4);
    EXPECT_LE(std::abs(s.y()), 0.5 * tray_d - 0.1 + 1e-4);
    const double tier = (s.z() - p.first_tier_height_m) / p.tier_spacing_m;
    EXPECT_NEAR(tier, std::round(tier), 1e-5) << "sites sit on tray tops";
  }
}

TEST(VerticalFarmRack, TierCountScalesTheRack) {
  for (int tiers : {1, 2, 7}) {
    VerticalFarmRackParams p;
    p.tiers = tiers;
    const PlantGeometry g = generateVerticalFarmRack(p, PlantDetailParams());
    expectConsistent(g, true);
    EXPECT_NEAR(g.mesh.bounds().max().z(), p.first_tier_height_m + (tiers - 1) * p.tier_spacing_m + p.top_light_gap_m +
                                               p.light_thickness_m,
                1e-5);
  }
}

// ---- determinism and loaders --------------------------------------------------------------

TEST(Structures, DeterministicAndDetailOnlyChangesRoundMembers) {
  const PlantGeometry a = generateTrellis(TrellisParams(), PlantDetailParams());
  const PlantGeometry b = generateTrellis(TrellisParams(), PlantDetailParams());
  EXPECT_TRUE(structural_test::sameBits(a, b));
  PlantDetailParams light;
  light.branch_facets = 3;
  const PlantGeometry c = generateTrellis(TrellisParams(), light);
  EXPECT_TRUE(structural_test::samePartTable(a, c));
  EXPECT_LT(c.mesh.triangleCount(), a.mesh.triangleCount());
}

void expectConfigError(const std::function<void()>& load, const std::string& key) {
  try {
    load();
    ADD_FAILURE() << "expected ConfigError for " << key;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "scene.yaml") << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(StructureLoaders, OptionalKeysOverrideDefaults) {
  const YamlReader r = YamlReader::fromString(
      "trellis: {row_length_m: 12, wires: [{height_m: 1.0}, {height_m: 1.5, lateral_offset_m: 0.2}],"
      " post_color: [10, 20, 30], type: trellis}\n"
      "rack: {tiers: 6, tier_spacing_m: 0.45}\n"
      "gh: {}\n",
      "scene.yaml");
  const TrellisParams t = loadTrellisParams(r.child("trellis"));
  EXPECT_DOUBLE_EQ(t.row_length_m, 12.0);
  EXPECT_DOUBLE_EQ(t.post_spacing_m, TrellisParams().post_spacing_m);
  ASSERT_EQ(t.wires.size(), 2u);
  EXPECT_DOUBLE_EQ(t.wires[1].lateral_offset_m, 0.2);
  EXPECT_EQ(t.post_color.g, 20);
  const VerticalFarmRackParams rack = loadVerticalFarmRackParams(r.child("rack"));
  EXPECT_EQ(rack.tiers, 6);
  EXPECT_DOUBLE_EQ(rack.tierHeightM(5), 0.3 + 5 * 0.45);
  EXPECT_DOUBLE_EQ(loadGreenhouseFrameParams(r.child("gh")).gutter_height_m, GreenhouseFrameParams().gutter_height_m);
  const TrellisParams centred =
      loadTrellisParams(YamlReader::fromString("wire_heights_m: [0.9, 1.15, 1.7]", "scene.yaml"));
  ASSERT_EQ(centred.wires.size(), 3u);
  EXPECT_DOUBLE_EQ(centred.wires[2].height_m, 1.7);
  EXPECT_DOUBLE_EQ(centred.wires[2].lateral_offset_m, 0.0);
  EXPECT_EQ(generateTrellis(centred, PlantDetailParams()).parts.size(), 6u + 3u) << "no cross-arms for centred wires";
}

TEST(StructureLoaders, DispatchByTypeName) {
  const YamlReader r = YamlReader::fromString("s: {type: vertical_farm_rack, tiers: 3}\n", "scene.yaml");
  for (const std::string& type : structureTypeNames()) {
    const PlantGeometry g = generateStructure(type, r.child("s"), PlantDetailParams());
    EXPECT_EQ(g.species, type);
    expectConsistent(g, true);
  }
  EXPECT_EQ(generateStructure("vertical_farm_rack", r.child("s"), PlantDetailParams()).parts.size(),
            static_cast<std::size_t>(2 * VerticalFarmRackParams().uprightsPerSide() + 3 + 3 * 3));
  try {
    generateStructure("pergola", r.child("s"), PlantDetailParams());
    ADD_FAILURE() << "unknown type accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "s.type");
    EXPECT_NE(e.reason().find("trellis"), std::string::npos) << "lists the valid types: " << e.what();
  }
}

TEST(StructureLoaders, BadValuesNameFileAndKey) {
  auto reader = [](const std::string& text) { return YamlReader::fromString(text, "scene.yaml"); };
  expectConfigError([&] { loadTrellisParams(reader("s: {post_spacing_m: -6}").child("s")); }, "s.post_spacing_m");
  expectConfigError([&] { loadTrellisParams(reader("s: {wires: [{height_m: 1}, {height_m: 9}]}").child("s")); },
                    "s.wires[1].height_m");
  expectConfigError([&] { loadTrellisParams(reader("s: {wires: [{lateral_offset_m: 0.1}]}").child("s")); },
                    "s.wires[0].height_m");
  expectConfigError([&] { loadTrellisParams(reader("s: {post_height_m: 1.0}").child("s")); }, "s.post_height_m");
  expectConfigError([&] { loadTrellisParams(reader("s: {wire_heights_m: [0.9, 2.5]}").child("s")); },
                    "s.wire_heights_m");
  expectConfigError(
      [&] { loadTrellisParams(reader("s: {wire_heights_m: [0.9], wires: [{height_m: 1}]}").child("s")); },
      "s.wire_heights_m");
  expectConfigError([&] { loadVerticalFarmRackParams(reader("s: {tiers: 0}").child("s")); }, "s.tiers");
  expectConfigError([&] { loadVerticalFarmRackParams(reader("s: {tier_spacing_m: 0.05}").child("s")); },
                    "s.tier_spacing_m");
  expectConfigError([&] { loadGreenhouseFrameParams(reader("s: {spans: 0}").child("s")); }, "s.spans");
  expectConfigError([&] { loadGreenhouseFrameParams(reader("s: {ridge_height_m: 3}").child("s")); }, "s.ridge_height_m");
  expectConfigError([&] { loadGreenhouseFrameParams(reader("s: {color: [1, 2]}").child("s")); }, "s.color");
  expectConfigError([&] { loadBenchParams(reader("s: {leg_spacing_m: 0}").child("s")); }, "s.leg_spacing_m");
  expectConfigError([&] { loadBenchParams(reader("s: {width_m: .nan}").child("s")); }, "s.width_m");
  expectConfigError([&] { loadStrawberryTableParams(reader("s: {troughs: 3, trough_spacing_m: 0.1}").child("s")); },
                    "s.trough_spacing_m");
  expectConfigError([&] { loadStrawberryTableParams(reader("s: {length_m: long}").child("s")); }, "s.length_m");
  EXPECT_THROW(generateBench([] {
                 BenchParams b;
                 b.length_m = -1;
                 return b;
               }(),
                             PlantDetailParams()),
               std::invalid_argument);
}

}  // namespace
}  // namespace agri_fly
