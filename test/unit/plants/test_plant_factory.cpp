// PlantFactory: species discovery, dispatch on `model:`, scaling, and the errors users see.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/plant_factory.h"

namespace agri_fly {
namespace {

class FactoryDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("agri_fly_factory_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "species");
    std::ofstream(dir_ / "species" / "box.yaml") << "model: unit_box\nside_m: 2.0\n";
    std::ofstream(dir_ / "species" / "ghost.yaml") << "model: no_such_model\n";
    std::ofstream(dir_ / "species" / "broken.yaml") << "model: [unclosed\n";
    std::ofstream(dir_ / "species" / "README.txt") << "not a species\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  PlantFactory factory() const {
    PlantFactory f(dir_.string());
    // A "plant" that is one triangle of side side_m, a part at its centroid and a capsule; the
    // seed moves its apex so that determinism is observable.
    f.registerModel("unit_box", [](const YamlReader& file, std::uint64_t seed, const PlantDetailParams&) {
      const float s = static_cast<float>(file.getDouble("side_m"));
      PlantGeometry g;
      g.mesh.vertices_m = {{0, 0, 0}, {s, 0, 0}, {0, s, static_cast<float>(seed % 7)}};
      g.mesh.normals.assign(3, Eigen::Vector3f::UnitZ());
      g.mesh.colors.assign(3, Rgb8{});
      g.mesh.triangles = {{0, 1, 2}};
      g.mesh.triangle_part_ids = {1};
      Part p;
      p.id = 1;
      p.type = PartType::kTrunk;
      p.position_m = {s / 3, s / 3, 0};
      p.size_m = {0.1f, 0.1f, s};
      g.parts = {p};
      g.capsules = {Capsule{{0, 0, 0}, {0, 0, s}, 0.05f, 1}};
      return g;
    });
    return f;
  }
  std::filesystem::path dir_;
};

TEST_F(FactoryDir, ListsSpeciesFilesSorted) {
  EXPECT_EQ(factory().speciesNames(), (std::vector<std::string>{"box", "broken", "ghost"}));
  EXPECT_TRUE(PlantFactory((dir_ / "nowhere").string()).speciesNames().empty());
}

TEST_F(FactoryDir, UnknownSpeciesListsTheValidOnes) {
  try {
    factory().make("almondd", 1, PlantDetailParams{});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("almondd"), std::string::npos) << what;
    EXPECT_NE(what.find("box, broken, ghost"), std::string::npos) << what;
  }
}

TEST_F(FactoryDir, UnknownModelListsKnownModels) {
  try {
    factory().make("ghost", 1, PlantDetailParams{});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "model");
    EXPECT_NE(e.file().find("ghost.yaml"), std::string::npos);
    EXPECT_NE(e.reason().find("unit_box"), std::string::npos) << e.what();
  }
}

TEST_F(FactoryDir, MalformedSpeciesFileNamesTheFile) {
  try {
    factory().make("broken", 1, PlantDetailParams{});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.file().find("broken.yaml"), std::string::npos) << e.what();
  }
}

TEST_F(FactoryDir, ScaleMultipliesEveryLength) {
  const PlantFactory f = factory();
  const PlantGeometry a = f.make("box", 3, PlantDetailParams{}, 1.0);
  const PlantGeometry b = f.make("box", 3, PlantDetailParams{}, 2.5);
  EXPECT_EQ(b.species, "box");
  ASSERT_EQ(a.mesh.vertexCount(), b.mesh.vertexCount());
  for (std::size_t i = 0; i < a.mesh.vertexCount(); ++i)
    EXPECT_TRUE(b.mesh.vertices_m[i].isApprox(2.5f * a.mesh.vertices_m[i])) << i;
  EXPECT_TRUE(b.parts[0].position_m.isApprox(2.5f * a.parts[0].position_m));
  EXPECT_TRUE(b.parts[0].size_m.isApprox(2.5f * a.parts[0].size_m));
  EXPECT_FLOAT_EQ(b.capsules[0].radius_m, 2.5f * a.capsules[0].radius_m);
  EXPECT_TRUE(b.capsules[0].b_m.isApprox(2.5f * a.capsules[0].b_m));
  EXPECT_THROW(f.make("box", 3, PlantDetailParams{}, 0.0), ConfigError);
  EXPECT_THROW(f.make("box", 3, PlantDetailParams{}, std::nan("")), ConfigError);
}

TEST_F(FactoryDir, SameSeedSameGeometry) {
  const PlantFactory f = factory();
  const PlantGeometry a = f.make("box", 12, PlantDetailParams{});
  const PlantGeometry b = f.make("box", 12, PlantDetailParams{});
  const PlantGeometry c = f.make("box", 13, PlantDetailParams{});
  EXPECT_EQ(a.mesh.vertices_m[2], b.mesh.vertices_m[2]);
  EXPECT_NE(a.mesh.vertices_m[2], c.mesh.vertices_m[2]);
}

// The species files shipped in models/species: the ones the pre-built scenes plant are there, and
// each names a model this build can make.
TEST(PlantFactoryShipped, EverySpeciesFileNamesAKnownModel) {
  const PlantFactory f(std::string(AGRI_FLY_SOURCE_DIR) + "/models");
  const auto species = f.speciesNames();
  for (const char* needed : {"almond", "walnut", "vsp_grapevine", "tomato", "strawberry", "lettuce"})
    EXPECT_NE(std::find(species.begin(), species.end(), needed), species.end()) << "models/species/" << needed << ".yaml missing";
  const auto models = f.modelNames();
  for (const auto& s : species) {
    const YamlReader file = YamlReader::fromFile(f.speciesPath(s));
    const std::string model = file.getString("model");
    EXPECT_NE(std::find(models.begin(), models.end(), model), models.end()) << s << ": model " << model;
  }
}

}  // namespace
}  // namespace agri_fly
