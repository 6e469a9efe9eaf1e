// Scene file schema: defaults, mixes, and bad input reported with the file and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/scene_params.h"
#include "scene_test_support.h"

namespace agri_fly {
namespace {

SceneParams parse(const std::string& yaml) { return loadSceneParams(YamlReader::fromString(yaml, "test.yaml")); }

ConfigError parseError(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return ConfigError("", "", "");
}

const char* kMinimal = R"(
name: mini
seed: 7
blocks:
  - species: stick
    rows: 2
    plants_per_row: 3
)";

TEST(SceneParams, MinimalFileGetsDocumentedDefaults) {
  const SceneParams p = parse(kMinimal);
  EXPECT_EQ(p.name, "mini");
  EXPECT_EQ(p.seed, 7u);
  ASSERT_EQ(p.blocks.size(), 1u);
  const PlantBlockParams& b = p.blocks[0];
  ASSERT_EQ(b.species.size(), 1u);
  EXPECT_EQ(b.species[0].species, "stick");
  EXPECT_EQ(b.rows, 2);
  EXPECT_EQ(b.plants_per_row, 3);
  EXPECT_DOUBLE_EQ(b.row_spacing_m, PlantBlockParams{}.row_spacing_m);
  EXPECT_TRUE(p.ground.enabled);
  EXPECT_EQ(p.validate(), "");
}

TEST(SceneParams, WeightedMixAndLodsInheritFromThePreviousLevel) {
  const SceneParams p = parse(R"(
name: mix
blocks:
  - species: {stick: 3, twig: 1}
    lods:
      - {trunk_facets: 12, max_distance_m: 20}
      - {leaves: false, max_distance_m: 60}
)");
  const PlantBlockParams& b = p.blocks[0];
  ASSERT_EQ(b.species.size(), 2u);
  EXPECT_EQ(b.species[0].species, "stick");
  EXPECT_DOUBLE_EQ(b.species[0].weight, 3.0);
  ASSERT_EQ(b.lods.size(), 2u);
  EXPECT_EQ(b.lods[1].detail.trunk_facets, 12);  // inherited
  EXPECT_FALSE(b.lods[1].detail.leaves);
  EXPECT_FLOAT_EQ(b.lods[1].max_distance_m, 60.0f);
}

TEST(SceneParams, BadValuesNameFileAndKey) {
  struct Case {
    std::string yaml, key;
  };
  const std::vector<Case> cases = {
      {"name: x\nblocks:\n  - {species: stick, row_spacing_m: -6.5}\n", "blocks[0].row_spacing_m"},
      {"name: x\nblocks:\n  - {species: stick, rows: 0}\n", "blocks[0].rows"},
      {"name: x\nblocks:\n  - {species: stick, plants_per_row: -1}\n", "blocks[0].plants_per_row"},
      {"name: x\nblocks:\n  - {species: stick, missing_probability: 1.0}\n", "blocks[0].missing_probability"},
      {"name: x\nblocks:\n  - {species: stick, plant_spacing_m: .nan}\n", "blocks[0].plant_spacing_m"},
      {"name: x\nblocks:\n  - {rows: 2}\n", "blocks[0].species"},
      {"name: x\nblocks:\n  - {species: {stick: -1}}\n", "blocks[0].species.stick"},
      {"name: x\nblocks:\n  - {species: stick, lods: [{max_distance_m: 50}, {max_distance_m: 10}]}\n",
       "blocks[0].lods"},
      {"name: x\nblocks:\n  - {species: stick, lods: [{trunk_facets: 2}]}\n", "blocks[0].lods[0].trunk_facets"},
      {"name: x\nstructures:\n  - {type: castle}\n", "structures[0].type"},
      {"name: x\nstructures:\n  - {type: vertical_farm_rack, tiers: 0}\n", "structures[0].tiers"},
      {"name: x\nseed: -3\nblocks:\n  - {species: stick}\n", "seed"},
      {"name: x\nground: {size_m: [10]}\nblocks:\n  - {species: stick}\n", "ground.size_m"},
      {"blocks:\n  - {species: stick}\n", "name"},
      {"name: x\nblocks:\n  - {species: stick, trellis: {post_spacing_m: 0}}\n", "blocks[0].trellis"},
      {"name: x\nblocks:\n  - {species: stick, trellis: {end_overhang_m: -1}}\n", "blocks[0].trellis"},
  };
  for (const Case& c : cases) {
    const ConfigError e = parseError(c.yaml);
    EXPECT_EQ(e.file(), "test.yaml") << c.yaml;
    EXPECT_EQ(e.key().rfind(c.key, 0), 0u) << "key '" << e.key() << "' for:\n" << c.yaml << e.what();
  }
}

TEST(SceneParams, MalformedYamlNamesTheFile) {
  const ConfigError e = parseError("name: x\nblocks: [ {species: stick\n");
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_NE(std::string(e.what()).find("malformed"), std::string::npos);
}

TEST(SceneParams, MissingImportedMeshNamesTheKey) {
  test_support::StickModels models;
  const std::string path = models.path("scene.yaml");
  std::ofstream(path) << "name: x\nimports:\n  - {file: nowhere.obj}\n";
  try {
    loadSceneParams(YamlReader::fromFile(path));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), "imports[0].file");
    EXPECT_NE(e.reason().find("nowhere.obj"), std::string::npos);
  }
}

TEST(SceneParams, ResolvesNamesAndListsKnownScenesWhenMissing) {
  test_support::StickModels models;
  std::ofstream(models.path("alpha.yaml")) << kMinimal;
  EXPECT_EQ(resolveScenePath("alpha", models.dir()), models.path("alpha.yaml"));
  EXPECT_EQ(resolveScenePath(models.path("alpha.yaml"), "/nonexistent"), models.path("alpha.yaml"));
  try {
    resolveScenePath("beta", models.dir());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.reason().find("alpha"), std::string::npos) << e.what();
  }
}

TEST(SceneParams, FileDigestIsFnv1a64OfTheBytes) {
  const std::string dir = ::testing::TempDir();
  // Published FNV-1a 64 test vectors: "" and "foobar".
  for (const auto& [text, digest] : {std::pair<std::string, std::string>{"", "fnv1a64:cbf29ce484222325"},
                                     {"foobar", "fnv1a64:85944171f73967e8"}}) {
    const std::string path = dir + "/digest_test.yaml";
    std::ofstream(path, std::ios::binary) << text;
    EXPECT_EQ(sceneFileDigest(path), digest) << text;
  }
  EXPECT_THROW(sceneFileDigest(dir + "/no_such_scene.yaml"), ConfigError);
}

TEST(SceneParams, UnknownSpeciesInASceneListsTheValidOnes) {
  test_support::StickModels models;
  const PlantFactory factory = models.factory();
  SceneParams p = parse(kMinimal);
  p.blocks[0].species[0].species = "almnd";
  try {
    Scene scene(p, factory);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.reason().find("almnd"), std::string::npos);
    EXPECT_NE(e.reason().find("stick, twig"), std::string::npos) << e.what();
  }
}

// Every pre-built scene parses, and the orchards have their real layouts (docs/references.md).
TEST(SceneParams, PrebuiltScenesParseAndMatchTheirBriefs) {
  const std::string dir = std::string(AGRI_FLY_SOURCE_DIR) + "/scenes";
  for (const std::string name : {"almond_orchard", "walnut_orchard", "vineyard", "greenhouse", "vertical_farm"}) {
    SCOPED_TRACE(name);
    const SceneParams p = loadSceneParams(YamlReader::fromFile(resolveScenePath(name, dir)));
    EXPECT_EQ(p.name, name);
    ASSERT_FALSE(p.blocks.empty());
  }
  const SceneParams almond = loadSceneParams(YamlReader::fromFile(dir + "/almond_orchard.yaml"));
  const PlantBlockParams& a = almond.blocks[0];
  EXPECT_GE(a.rows * a.plants_per_row * (1.0 - a.missing_probability), 40.0);
  EXPECT_NEAR(a.row_spacing_m, 6.5, 0.4);
  EXPECT_GE(a.plant_spacing_m, 5.0);
  EXPECT_LE(a.plant_spacing_m, 6.0);
  const SceneParams walnut = loadSceneParams(YamlReader::fromFile(dir + "/walnut_orchard.yaml"));
  EXPECT_GE(walnut.blocks[0].rows, 2);
  const SceneParams vineyard = loadSceneParams(YamlReader::fromFile(dir + "/vineyard.yaml"));
  EXPECT_NEAR(vineyard.blocks[0].row_spacing_m, 3.0, 0.3);
  EXPECT_TRUE(vineyard.blocks[0].trellis.enabled);
}

}  // namespace
}  // namespace agri_fly
