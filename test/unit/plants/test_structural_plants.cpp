// Structural plant models: VSP grapevine, strawberry, greenhouse tomato, lettuce.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/structural_plants.h"
#include "test_structural_helpers.h"

namespace agri_fly {
namespace {

using structural_test::childCounts;
using structural_test::countParts;
using structural_test::expectConsistent;
using structural_test::partBounds;

std::string speciesPath(const std::string& name) {
  return std::string(AGRI_FLY_SOURCE_DIR) + "/models/species/" + name + ".yaml";
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The species file's text with the first occurrence of `from` replaced by `to`.
std::string editedSpecies(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = readText(speciesPath(name));
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

PlantDetailParams lightDetail() {
  PlantDetailParams d;
  d.trunk_facets = 4;
  d.branch_facets = 3;
  d.leaf_single_quad = true;
  d.fruit_subdivisions = 0;
  return d;
}

PlantDetailParams fullDetail() {
  PlantDetailParams d;
  d.leaf_single_quad = false;
  return d;
}

// ---- species files --------------------------------------------------------------------------

TEST(StructuralSpeciesFiles, LoadAndMatchTheDocumentedDefaults) {
  // The shipped files carry the same numbers as the struct defaults; a mis-mapped key would differ.
  const VspGrapevineParams vine = loadVspGrapevineParams(YamlReader::fromFile(speciesPath("vsp_grapevine")));
  const VspGrapevineParams vine_default;
  EXPECT_EQ(vine.species, "vsp_grapevine");
  EXPECT_DOUBLE_EQ(vine.trunk_height_m, vine_default.trunk_height_m);
  EXPECT_DOUBLE_EQ(vine.cordon_height_m, vine_default.cordon_height_m);
  EXPECT_DOUBLE_EQ(vine.cordon_length_m, vine_default.cordon_length_m);
  EXPECT_EQ(vine.shoots_per_cordon, vine_default.shoots_per_cordon);
  EXPECT_DOUBLE_EQ(vine.berry_radius_m, vine_default.berry_radius_m);
  EXPECT_DOUBLE_EQ(vine.cluster_height_m, vine_default.cluster_height_m);
  EXPECT_EQ(vine.fruit_type, "grape");
  EXPECT_EQ(vine.colors.fruit.r, 60);

  const StrawberryParams berry = loadStrawberryParams(YamlReader::fromFile(speciesPath("strawberry")));
  EXPECT_EQ(berry.stems_per_plant, StrawberryParams().stems_per_plant);
  EXPECT_DOUBLE_EQ(berry.clusters_per_stem, 0.6);
  EXPECT_DOUBLE_EQ(berry.plant_height_m, 0.4);

  const TomatoParams tomato = loadTomatoParams(YamlReader::fromFile(speciesPath("tomato")));
  EXPECT_DOUBLE_EQ(tomato.stem_height_m, TomatoParams().stem_height_m);
  EXPECT_EQ(tomato.leaflets_per_leaf, 7);
  EXPECT_EQ(tomato.colors.fruit.r, 179);

  const LettuceParams lettuce = loadLettuceParams(YamlReader::fromFile(speciesPath("lettuce")));
  EXPECT_EQ(lettuce.leaf_count, LettuceParams().leaf_count);
  EXPECT_DOUBLE_EQ(lettuce.inner_leaf_elevation_rad, 1.3);
}

TEST(StructuralSpeciesFiles, LoaderMapsEveryKeyToItsField) {
  const YamlReader f = YamlReader::fromString(
      editedSpecies("vsp_grapevine", "per_cordon: 10", "per_cordon: 7"), "vine.yaml");
  const VspGrapevineParams p = loadVspGrapevineParams(f);
  EXPECT_EQ(p.shoots_per_cordon, 7);
  EXPECT_EQ(p.species, "vine") << "species defaults to the file name";
  const TomatoParams t = loadTomatoParams(
      YamlReader::fromString(editedSpecies("tomato", "internode_m: 0.22", "internode_m: 0.3"), "t.yaml"));
  EXPECT_DOUBLE_EQ(t.internode_m, 0.3);
  EXPECT_DOUBLE_EQ(t.first_node_height_m, 0.3);
}

void expectConfigError(const std::function<void()>& load, const std::string& file, const std::string& key) {
  try {
    load();
    ADD_FAILURE() << "expected ConfigError for " << key;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(StructuralSpeciesFiles, BadInputNamesFileAndKey) {
  const std::string file = "bad.yaml";
  // Missing key.
  expectConfigError(
      [&] { loadVspGrapevineParams(YamlReader::fromString(editedSpecies("vsp_grapevine", "  height_m: 0.9\n", ""), file)); },
      file, "cordon.height_m");
  // Negative size.
  expectConfigError(
      [&] {
        loadVspGrapevineParams(
            YamlReader::fromString(editedSpecies("vsp_grapevine", "radius_m: 0.005", "radius_m: -0.005"), file));
      },
      file, "shoots.radius_m");
  // Zero count.
  expectConfigError(
      [&] { loadStrawberryParams(YamlReader::fromString(editedSpecies("strawberry", "count: 50", "count: 0"), file)); },
      file, "stems.count");
  expectConfigError(
      [&] { loadLettuceParams(YamlReader::fromString(editedSpecies("lettuce", "count: 24", "count: 0"), file)); }, file,
      "leaves.count");
  // Impossible relation: the cordon below the trunk head.
  expectConfigError(
      [&] {
        loadVspGrapevineParams(
            YamlReader::fromString(editedSpecies("vsp_grapevine", "height_m: 0.9", "height_m: 0.5"), file));
      },
      file, "cordon.height_m");
  // NaN.
  expectConfigError(
      [&] { loadTomatoParams(YamlReader::fromString(editedSpecies("tomato", "height_m: 2.5", "height_m: .nan"), file)); },
      file, "stem.height_m");
  // Typo.
  expectConfigError(
      [&] {
        loadTomatoParams(YamlReader::fromString(editedSpecies("tomato", "droop_rad:", "drop_rad:"), file));
      },
      file, "leaves.drop_rad");
  // Colour out of range, wrong model, wrong type.
  expectConfigError(
      [&] {
        loadLettuceParams(
            YamlReader::fromString(editedSpecies("lettuce", "color: [110, 170, 60]", "color: [110, 370, 60]"), file));
      },
      file, "leaves.color");
  expectConfigError(
      [&] { loadLettuceParams(YamlReader::fromString(editedSpecies("lettuce", "model: lettuce", "model: tomato"), file)); },
      file, "model");
  expectConfigError(
      [&] {
        loadStrawberryParams(
            YamlReader::fromString(editedSpecies("strawberry", "per_cluster_max: 3", "per_cluster_max: many"), file));
      },
      file, "fruit.per_cluster_max");
  // Malformed YAML and a missing file.
  EXPECT_THROW(YamlReader::fromString("model: [lettuce", file), ConfigError);
  expectConfigError([&] { YamlReader::fromFile("/nonexistent/lettuce.yaml"); }, "/nonexistent/lettuce.yaml", "");
  // Unknown model through the dispatcher.
  expectConfigError([&] { generateStructuralPlant(YamlReader::fromString("model: cactus\n", file), 1, PlantDetailParams()); },
                    file, "model");
}

TEST(StructuralParams, ValidateNamesTheField) {
  VspGrapevineParams v;
  EXPECT_EQ(v.validate(), "");
  v.berries_per_cluster_spread = v.berries_per_cluster;
  EXPECT_EQ(v.validate().rfind("berries_per_cluster_spread", 0), 0u) << v.validate();
  StrawberryParams s;
  EXPECT_EQ(s.validate(), "");
  s.clusters_per_stem = 1.5;
  EXPECT_EQ(s.validate().rfind("clusters_per_stem", 0), 0u);
  TomatoParams t;
  EXPECT_EQ(t.validate(), "");
  t.fruit_per_truss_max = 2;
  EXPECT_EQ(t.validate().rfind("fruit_per_truss_max", 0), 0u);
  LettuceParams l;
  EXPECT_EQ(l.validate(), "");
  l.outer_leaf_length_m = std::nan("");
  EXPECT_EQ(l.validate().rfind("outer_leaf_length_m", 0), 0u);
  EXPECT_THROW(generateLettuce(l, 1, PlantDetailParams()), std::invalid_argument);
}

// ---- invariants shared by every model --------------------------------------------------------

PlantGeometry makeModel(const std::string& species, std::uint64_t seed, const PlantDetailParams& detail) {
  return generateStructuralPlant(YamlReader::fromFile(speciesPath(species)), seed, detail);
}

class EveryStructuralModel : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryStructuralModel, MeshAndPartTableAreConsistent) {
  for (std::uint64_t seed : {1ull, 2ull, 77ull}) {
    SCOPED_TRACE(seed);
    expectConsistent(makeModel(GetParam(), seed, fullDetail()), true);
    const PlantGeometry light = makeModel(GetParam(), seed, lightDetail());
    expectConsistent(light, true);
    EXPECT_EQ(light.species, GetParam());
  }
}

TEST_P(EveryStructuralModel, SameSeedSameBitsOtherSeedOtherPlant) {
  const PlantGeometry a = makeModel(GetParam(), 42, PlantDetailParams());
  const PlantGeometry b = makeModel(GetParam(), 42, PlantDetailParams());
  const PlantGeometry c = makeModel(GetParam(), 43, PlantDetailParams());
  EXPECT_TRUE(structural_test::sameBits(a, b));
  EXPECT_FALSE(structural_test::sameBits(a, c));
}

TEST_P(EveryStructuralModel, DetailChangesTheMeshButNotThePartTable) {
  const PlantGeometry full = makeModel(GetParam(), 5, fullDetail());
  const PlantGeometry light = makeModel(GetParam(), 5, lightDetail());
  EXPECT_TRUE(structural_test::samePartTable(full, light));
  EXPECT_LT(light.mesh.triangleCount(), full.mesh.triangleCount());
  // Without leaves and without branches above the trunk, only trunk, fruit and flowers are meshed.
  PlantDetailParams bare = lightDetail();
  bare.leaves = false;
  bare.max_meshed_level = 0;
  const PlantGeometry trunk_only = makeModel(GetParam(), 5, bare);
  EXPECT_TRUE(structural_test::samePartTable(full, trunk_only));
  expectConsistent(trunk_only, false);
  for (PartId id : trunk_only.mesh.triangle_part_ids) {
    const PartType type = trunk_only.parts[id - 1].type;
    EXPECT_TRUE(type == PartType::kTrunk || type == PartType::kFruit || type == PartType::kFlower)
        << partTypeName(type);
  }
}

TEST_P(EveryStructuralModel, StandsOnTheGroundAtTheOrigin) {
  const PlantGeometry g = makeModel(GetParam(), 9, PlantDetailParams());
  EXPECT_EQ(g.parts.front().type, PartType::kTrunk);
  EXPECT_NEAR(g.parts.front().position_m.norm(), 0.0f, 1e-6f);
  EXPECT_NEAR(partBounds(g)[1].min().z(), 0.0f, 1e-4f) << "the trunk base sits on the ground";
  // Only table-top strawberry fruit (hang_below_crown_m 0.25 in the shipped file) reach below the base.
  const float lowest = GetParam() == "strawberry" ? -0.25f : 0.0f;
  EXPECT_GE(g.mesh.bounds().min().z(), lowest - 1e-4f);
  for (const Part& p : g.parts) EXPECT_GE(p.position_m.z(), lowest - 1e-4f);
}

INSTANTIATE_TEST_SUITE_P(Models, EveryStructuralModel,
                         ::testing::Values("vsp_grapevine", "strawberry", "tomato", "lettuce"));

// ---- VSP grapevine --------------------------------------------------------------------------

TEST(VspGrapevine, TrainingSystemGeometryMatchesTheParameters) {
  const VspGrapevineParams p;
  const PlantGeometry g = generateVspGrapevine(p, 3, PlantDetailParams());
  ASSERT_EQ(countParts(g, PartType::kTrunk), 1u);
  ASSERT_EQ(countParts(g, PartType::kBranch, 1), 2u) << "two cordon arms";
  EXPECT_EQ(countParts(g, PartType::kBranch, 2), 2u * p.shoots_per_cordon);
  const auto boxes = partBounds(g);
  // Trunk height, cordon height and arm length, measured on the mesh.
  const Part& trunk = g.parts[0];
  EXPECT_NEAR(trunk.size_m.z(), p.trunk_height_m, 1e-6);
  EXPECT_NEAR(boxes[trunk.id].max().z(), p.trunk_height_m, 1e-4);
  for (const Part& cordon : g.parts) {
    if (cordon.type != PartType::kBranch || cordon.level != 1) continue;
    EXPECT_EQ(cordon.parent_id, trunk.id);
    const Eigen::AlignedBox3f& b = boxes[cordon.id];
    EXPECT_NEAR(std::max(std::abs(b.min().x()), std::abs(b.max().x())), p.cordon_length_m, 1e-3);
    EXPECT_NEAR(b.max().z(), p.cordon_height_m + p.cordon_radius_m, 0.3 * p.cordon_radius_m + 1e-3) << "cordon on the fruiting wire";
    EXPECT_NEAR(std::abs(b.center().y()), 0.0, 1e-3) << "cordons run along the row (x)";
  }
  // Every shoot starts on top of a cordon, in the row, and is about shoot_length long.
  for (const Part& s : g.parts) {
    if (s.type != PartType::kBranch || s.level != 2) continue;
    EXPECT_EQ(g.parts[s.parent_id - 1].level, 1);
    EXPECT_NEAR(s.position_m.z(), p.cordon_height_m + 0.8 * p.cordon_radius_m, 1e-4);
    EXPECT_LE(std::abs(s.position_m.x()), p.cordon_length_m);
    EXPECT_GE(s.size_m.z(), p.shoot_length_m - p.shoot_length_spread_m - 1e-5);
    EXPECT_LE(s.size_m.z(), p.shoot_length_m + p.shoot_length_spread_m + 1e-5);
    EXPECT_GT(boxes[s.id].max().z(), p.cordon_height_m + 0.5 * p.shoot_length_m) << "shoots grow upward";
  }
}

TEST(VspGrapevine, LeavesClustersAndBerriesFollowTheCounts) {
  const VspGrapevineParams p;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PlantGeometry g = generateVspGrapevine(p, seed, PlantDetailParams());
    const auto leaves = childCounts(g, PartType::kLeaf);
    const auto berries = childCounts(g, PartType::kFruit);
    std::size_t rachis_count = 0;
    for (const Part& part : g.parts) {
      if (part.type == PartType::kBranch && part.level == 2) {
        // Leaf nodes every leaf_spacing_fraction * leaf_width along the shoot.
        const int expected = static_cast<int>(std::floor(part.size_m.z() / (p.leaf_spacing_fraction * p.leaf_width_m)));
        EXPECT_EQ(leaves[part.id], expected);
      }
      if (part.type == PartType::kBranch && part.level == 3) {
        ++rachis_count;
        EXPECT_GE(berries[part.id], p.berries_per_cluster - p.berries_per_cluster_spread);
        EXPECT_LE(berries[part.id], p.berries_per_cluster + p.berries_per_cluster_spread);
        EXPECT_EQ(g.parts[part.parent_id - 1].level, 2) << "clusters hang from shoots";
      }
      if (part.type == PartType::kFruit) {
        // Each berry lies inside its cluster's cone: within cluster_radius of the rachis axis.
        const Part& rachis = g.parts[part.parent_id - 1];
        ASSERT_EQ(rachis.level, 3);
        const Eigen::Vector3f axis = rachis.orientation * Eigen::Vector3f::UnitZ();
        const Eigen::Vector3f d = part.position_m - rachis.position_m;
        const float along = d.dot(axis);
        EXPECT_GE(along, 0.0f);
        EXPECT_LE(along, rachis.size_m.z() + 1e-5f);
        EXPECT_LE((d - along * axis).norm(), p.cluster_radius_m + 1e-5);
        EXPECT_NEAR(part.size_m.x(), 2 * p.berry_radius_m, 0.2 * 2 * p.berry_radius_m + 1e-6);
        EXPECT_LT(part.position_m.z(), p.cordon_height_m + 0.3) << "clusters hang low in the fruit zone";
      }
    }
    EXPECT_EQ(rachis_count, 2u * p.shoots_per_cordon) << "clusters_per_shoot = 1 gives one per shoot";
  }
}

TEST(VspGrapevine, FractionalClusterDensityHasTheExpectedRate) {
  VspGrapevineParams p;
  p.clusters_per_shoot = 1.5;  // one cluster, plus a second with probability 0.5
  std::size_t clusters = 0, shoots = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const PlantGeometry g = generateVspGrapevine(p, seed, lightDetail());
    clusters += countParts(g, PartType::kBranch, 3);
    shoots += countParts(g, PartType::kBranch, 2);
  }
  // Binomial(400, 0.5) extra clusters: mean 200, sd 10; 5 sd bounds.
  EXPECT_GE(clusters, shoots + 150);
  EXPECT_LE(clusters, shoots + 250);
}

TEST(VspGrapevine, BerriesAreCheapByDefault) {
  const PlantGeometry g = generateVspGrapevine(VspGrapevineParams(), 1, PlantDetailParams());
  std::vector<int> triangles(g.parts.size() + 1, 0);
  for (PartId id : g.mesh.triangle_part_ids) ++triangles[id];
  for (const Part& part : g.parts)
    if (part.type == PartType::kFruit) {
      EXPECT_EQ(triangles[part.id], 20) << "20-40 triangles per berry";
    }
  EXPECT_LT(g.mesh.triangleCount(), 60000u);
  PlantDetailParams lightest;
  lightest.fruit_subdivisions = 0;
  const PlantGeometry l = generateVspGrapevine(VspGrapevineParams(), 1, lightest);
  std::vector<int> light_triangles(l.parts.size() + 1, 0);
  for (PartId id : l.mesh.triangle_part_ids) ++light_triangles[id];
  for (const Part& part : l.parts) {
    if (part.type == PartType::kFruit) {
      EXPECT_EQ(light_triangles[part.id], 8) << "octahedral berries at fruit_subdivisions 0";
    }
  }
}

TEST(StructuralFruit, TrianglesFaceOutward) {
  // Winding check for every fruit mesh (icosphere and octahedron): each face's normal points away
  // from its fruit's centre, and agrees with the vertex normals.
  for (int subdivisions : {0, 2}) {
    PlantDetailParams d;
    d.fruit_subdivisions = subdivisions;
    for (const PlantGeometry& g : {generateVspGrapevine(VspGrapevineParams(), 2, d),
                                   generateStrawberry(StrawberryParams(), 2, d), generateTomato(TomatoParams(), 2, d)}) {
      std::size_t checked = 0;
      for (std::size_t t = 0; t < g.mesh.triangles.size(); ++t) {
        const Part& part = g.parts[g.mesh.triangle_part_ids[t] - 1];
        if (part.type != PartType::kFruit) continue;
        const Eigen::Vector3i& tri = g.mesh.triangles[t];
        const Eigen::Vector3f a = g.mesh.vertices_m[tri[0]], b = g.mesh.vertices_m[tri[1]], c = g.mesh.vertices_m[tri[2]];
        const Eigen::Vector3f n = (b - a).cross(c - a);
        EXPECT_GT(n.dot((a + b + c) / 3.0f - part.position_m), 0.0f);
        EXPECT_GT(n.dot(g.mesh.normals[tri[0]]), 0.0f);
        ++checked;
      }
      EXPECT_GT(checked, 0u);
    }
  }
}

// ---- strawberry -----------------------------------------------------------------------------

TEST(Strawberry, StemsLeafletsAndTrussesFollowTheParameters) {
  const StrawberryParams p;
  std::size_t trusses = 0, stems_total = 0, flowers_total = 0, fruit_total = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const PlantGeometry g = generateStrawberry(p, seed, PlantDetailParams());
    const auto leaves = childCounts(g, PartType::kLeaf);
    const auto fruit = childCounts(g, PartType::kFruit);
    const auto flowers = childCounts(g, PartType::kFlower);
    const auto boxes = partBounds(g);
    std::size_t stems = 0;
    for (const Part& part : g.parts) {
      if (part.type != PartType::kBranch) continue;
      EXPECT_EQ(part.parent_id, 1u) << "petioles and trusses grow from the crown";
      if (leaves[part.id] > 0) {
        ++stems;
        EXPECT_EQ(leaves[part.id], p.leaflets_per_leaf);
        EXPECT_EQ(fruit[part.id], 0);
        // Petiole tips reach plant_height * (1 - spread) .. plant_height.
        EXPECT_LE(boxes[part.id].max().z(), p.plant_height_m + p.stem_radius_m + 1e-4);
        EXPECT_GE(boxes[part.id].max().z(), p.plant_height_m * (1 - p.stem_height_spread_fraction) - 1e-4);
      } else {
        ++trusses;
        // Truss positions are fruit or flowers.
        EXPECT_GE(fruit[part.id] + flowers[part.id], p.fruit_per_cluster_min);
        EXPECT_LE(fruit[part.id] + flowers[part.id], p.fruit_per_cluster_max);
        flowers_total += flowers[part.id];
        fruit_total += fruit[part.id];
      }
    }
    EXPECT_EQ(stems, static_cast<std::size_t>(p.stems_per_plant));
    stems_total += stems;
    for (const Part& part : g.parts) {
      if (part.type != PartType::kFruit) continue;
      EXPECT_GE(boxes[part.id].min().z(), -1e-4f) << "fruit never below the ground";
      EXPECT_LT(part.position_m.z(), p.plant_height_m) << "fruit hang below the leaf canopy top";
    }
  }
  // Binomial(1000, 0.6): mean 600, sd 15.5; 5 sd bounds.
  EXPECT_GE(trusses, 522u);
  EXPECT_LE(trusses, 678u);
  EXPECT_EQ(stems_total, 20u * p.stems_per_plant);
  // Flowers: Binomial(n, 0.15) of the truss positions; 5 sd bounds.
  const double n = static_cast<double>(flowers_total + fruit_total);
  const double sd = std::sqrt(n * p.flower_fraction * (1 - p.flower_fraction));
  EXPECT_NEAR(static_cast<double>(flowers_total), n * p.flower_fraction, 5 * sd);
  EXPECT_GT(flowers_total, 0u);
}

TEST(Strawberry, TableTopFruitHangOverTheRimButNoLower) {
  StrawberryParams p;
  p.fruit_hang_below_crown_m = 0.25;
  p.peduncle_reach_m = 0.25;
  std::size_t below = 0, fruit = 0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const PlantGeometry g = generateStrawberry(p, seed, PlantDetailParams());
    expectConsistent(g, true);
    const auto boxes = partBounds(g);
    for (const Part& part : g.parts) {
      if (part.type != PartType::kFruit) continue;
      ++fruit;
      EXPECT_GE(boxes[part.id].min().z(), -p.fruit_hang_below_crown_m - 1e-4);
      if (part.position_m.z() < 0.0f) ++below;
      // Over the rims of a trough along x: fruit hang to the sides, clear of a 0.3 m trough.
      EXPECT_GT(std::abs(part.position_m.y()) - 0.5f * part.size_m.x(), 0.15f) << "fruit hang outside the trough";
    }
  }
  EXPECT_GT(fruit, 0u);
  EXPECT_EQ(below, fruit) << "every truss ends below the crown";
}

// ---- tomato ---------------------------------------------------------------------------------

TEST(Tomato, NodesTrussesAndLeafletsFollowThePhyllotaxis) {
  const TomatoParams p;
  const PlantGeometry g = generateTomato(p, 11, PlantDetailParams());
  const auto leaves = childCounts(g, PartType::kLeaf);
  const auto fruit = childCounts(g, PartType::kFruit);
  const auto boxes = partBounds(g);
  const int nodes = static_cast<int>(std::floor((p.stem_height_m - p.first_node_height_m) / p.internode_m + 1e-9)) + 1;
  ASSERT_EQ(nodes, 11);
  std::vector<float> leaf_heights, truss_heights;
  for (const Part& part : g.parts) {
    if (part.type != PartType::kBranch) continue;
    EXPECT_EQ(part.parent_id, 1u);
    if (leaves[part.id] > 0) {
      EXPECT_EQ(leaves[part.id], p.leaflets_per_leaf);
      leaf_heights.push_back(part.position_m.z());
    } else {
      EXPECT_GE(fruit[part.id], p.fruit_per_truss_min);
      EXPECT_LE(fruit[part.id], p.fruit_per_truss_max);
      truss_heights.push_back(part.position_m.z());
    }
  }
  ASSERT_EQ(leaf_heights.size(), static_cast<std::size_t>(nodes));
  for (int k = 0; k < nodes; ++k) EXPECT_NEAR(leaf_heights[k], p.first_node_height_m + k * p.internode_m, 1e-4);
  // Trusses at nodes 3, 6, 9, a third of an internode above their node.
  ASSERT_EQ(truss_heights.size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(truss_heights[i], p.first_node_height_m + (3 + 3 * i + 0.3) * p.internode_m, 1e-4);
  EXPECT_NEAR(boxes[1].max().z(), p.stem_height_m, 1e-3);
  // Successive leaves turn by the phyllotaxis angle (+-0.2 rad jitter).
  std::vector<float> az;
  for (const Part& part : g.parts)
    if (part.type == PartType::kBranch && leaves[part.id] > 0) az.push_back(std::atan2(part.position_m.y(), part.position_m.x()));
  for (std::size_t k = 1; k < az.size(); ++k) {
    float step = std::remainder(az[k] - az[k - 1] - static_cast<float>(p.phyllotaxis_rad), 2.0f * static_cast<float>(M_PI));
    EXPECT_LE(std::abs(step), 0.4f + 1e-4f);
  }
}

// ---- lettuce --------------------------------------------------------------------------------

TEST(Lettuce, RosetteOpensOutwardAndStaysCompact) {
  const LettuceParams p;
  const PlantGeometry g = generateLettuce(p, 4, PlantDetailParams());
  ASSERT_EQ(countParts(g, PartType::kLeaf), static_cast<std::size_t>(p.leaf_count));
  ASSERT_EQ(countParts(g, PartType::kTrunk), 1u);
  float first_up = 0, last_up = 0;
  int index = 0;
  for (const Part& part : g.parts) {
    if (part.type != PartType::kLeaf) continue;
    EXPECT_EQ(part.parent_id, 1u);
    const float up = (part.orientation * Eigen::Vector3f::UnitY()).z();  // blade direction's rise
    if (index == 0) first_up = up;
    if (index == p.leaf_count - 1) last_up = up;
    EXPECT_NEAR(part.size_m.y(), p.outer_leaf_length_m + (p.inner_leaf_length_m - p.outer_leaf_length_m) *
                                                              index / (p.leaf_count - 1),
                0.11 * p.outer_leaf_length_m);
    ++index;
  }
  EXPECT_NEAR(first_up, std::sin(p.outer_leaf_elevation_rad), 0.11);
  EXPECT_NEAR(last_up, std::sin(p.inner_leaf_elevation_rad), 0.11);
  const Eigen::AlignedBox3f box = g.mesh.bounds();
  const float reach = static_cast<float>(p.core_radius_m + 1.1 * p.outer_leaf_length_m * (1 + p.leaf_width_fraction));
  EXPECT_LE(box.max().head<2>().cwiseAbs().maxCoeff(), reach);
  EXPECT_LE(box.max().z(), p.core_height_m + 1.1 * p.outer_leaf_length_m + 1e-3);
}

}  // namespace
}  // namespace agri_fly
