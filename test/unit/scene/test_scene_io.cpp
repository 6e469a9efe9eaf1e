// Mesh export -> import round trips (OBJ, PLY, glTF) and ground-truth CSV / JSON files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/scene_export.h"
#include "agri_fly/scene/scene_mesh_io.h"
#include "scene_test_support.h"

namespace agri_fly {
namespace {

using test_support::StickModels;

Scene smallScene(const PlantFactory& factory) { return test_support::smallTrellisScene(factory, "io"); }

TriangleMesh sceneMesh(const Scene& scene) {
  TriangleMesh all;
  for (const auto& c : scene.chunks()) all.append(c.lods[0]);
  return all;
}

class MeshRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshRoundTrip, KeepsTriangleCountsPartIdsAndTypes) {
  StickModels models;
  const Scene scene = smallScene(models.factory());
  const TriangleMesh original = sceneMesh(scene);
  const std::string path = models.path("scene." + GetParam());
  exportSceneMesh(scene, path);
  const ImportedMesh imported = importMeshFile(path);
  ASSERT_TRUE(imported.had_part_ids);
  const PlantGeometry& g = imported.geometry;
  EXPECT_EQ(g.mesh.validate(), "");
  ASSERT_EQ(g.mesh.triangleCount(), original.triangleCount());
  // Per part: the same number of triangles and the same type; vertex positions preserved.
  std::map<PartId, int> want, got;
  for (PartId id : original.triangle_part_ids) ++want[id];
  for (PartId id : g.mesh.triangle_part_ids) {
    const PartId file_id = imported.file_part_ids[id - 1];
    ++got[file_id];
    ASSERT_EQ(g.parts[id - 1].type, scene.part(file_id).type);
  }
  EXPECT_EQ(want, got);
  Eigen::AlignedBox3f a = original.bounds(), b = g.mesh.bounds();
  EXPECT_TRUE(a.min().isApprox(b.min(), 1e-5f) && a.max().isApprox(b.max(), 1e-5f));
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshRoundTrip, ::testing::Values("obj", "ply", "gltf", "glb"));

TEST(MeshImport, LabelsFromGroupNamesOnePartPerComponent) {
  StickModels models;
  const std::string path = models.path("helios.obj");
  // Two leaves (disjoint quads) in group "leaves", a trunk triangle pair in "Trunk_0", and an
  // unlabelled triangle. Units: cm (scale 0.01).
  std::ofstream(path) << "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\n"
                         "v 50 0 0\nv 60 0 0\nv 60 10 0\nv 50 10 0\n"
                         "v 0 0 0\nv 5 0 0\nv 5 0 200\nv 0 0 200\n"
                         "v 100 100 0\nv 110 100 0\nv 100 110 0\n"
                         "g leaves\nf 1 2 3 4\nf 5 6 7 8\n"
                         "g Trunk_0\nf 9 10 11 12\n"
                         "g misc\nf 13 14 15\n";
  MeshImportParams params;
  params.scale = 0.01;
  const PlantGeometry g = importMesh(path, params);
  EXPECT_EQ(g.mesh.validate(), "");
  EXPECT_EQ(g.mesh.triangleCount(), 7u);
  std::map<PartType, int> by_type;
  for (const Part& p : g.parts) ++by_type[p.type];
  EXPECT_EQ(by_type[PartType::kLeaf], 2);
  EXPECT_EQ(by_type[PartType::kTrunk], 1);
  EXPECT_EQ(by_type[PartType::kStructure], 1);
  for (const Part& p : g.parts) {
    if (p.type == PartType::kTrunk) {
      EXPECT_NEAR(p.size_m.z(), 2.0f, 1e-5f);
      EXPECT_NEAR(p.position_m.z(), 1.0f, 1e-5f);
    }
  }
  ASSERT_EQ(g.capsules.size(), 1u);  // the trunk
  EXPECT_NEAR((g.capsules[0].a_m - g.capsules[0].b_m).norm() + 2 * g.capsules[0].radius_m, 2.0f, 0.05f);
}

TEST(MeshImport, ImportedMeshInASceneBecomesAPlant) {
  StickModels models;
  const std::string mesh = models.path("tree.ply");
  const Scene source = smallScene(models.factory());
  exportSceneMesh(source, mesh);
  const std::string scene_file = models.path("with_import.yaml");
  std::ofstream(scene_file) << "name: with_import\nground: {enabled: false}\n"
                               "imports:\n  - {file: tree.ply, species: imported_tree, origin_m: [100, 0, 0]}\n";
  const Scene scene = Scene::load(scene_file, models.dir(), models.factory());
  ASSERT_EQ(scene.plants().size(), 1u);
  EXPECT_EQ(scene.plants()[0].species, "imported_tree");
  const Eigen::AlignedBox3f want = sceneMesh(source).bounds();
  EXPECT_NEAR(scene.plants()[0].world_bounds.min().x(), want.min().x() + 100.0f, 1e-3f);
  EXPECT_NEAR(scene.plants()[0].world_bounds.max().z(), want.max().z(), 1e-4f);
  EXPECT_EQ(scene.triangleCount(0), source.triangleCount(0));
  // The file's part ids are restored, then re-based in this scene: same counts per type.
  EXPECT_EQ(scene.partCountsByType(), source.partCountsByType());
  // Woody capsules are refitted to the imported trunks: one per trunk and branch.
  EXPECT_EQ(scene.capsules().size(),
            source.partsOfType(PartType::kTrunk).size() + source.partsOfType(PartType::kBranch).size());
}

TEST(MeshImport, BadFilesGiveClearErrors) {
  StickModels models;
  try {
    importMesh(models.path("missing.obj"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(e.file().find("missing.obj"), std::string::npos);
    EXPECT_NE(e.reason().find("not found"), std::string::npos);
  }
  std::ofstream(models.path("garbage.ply")) << "this is not a ply file\n";
  EXPECT_THROW(importMesh(models.path("garbage.ply")), ConfigError);
  TriangleMesh empty;
  EXPECT_THROW(exportMesh(empty, {}, models.path("x.obj")), ConfigError);
  EXPECT_THROW(exportMesh(empty, {}, models.path("x.stl")), ConfigError);
}

TEST(GroundTruth, CsvRowsMatchThePartTable) {
  StickModels models;
  const Scene scene = smallScene(models.factory());
  const std::string path = models.path("gt/parts.csv");
  writeGroundTruthCsv(scene, path);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "id,plant_id,type,level,parent_id,x,y,z,qw,qx,qy,qz,sx,sy,sz");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<std::string> f;
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    ASSERT_EQ(f.size(), 15u);
    const Part& p = scene.part(static_cast<PartId>(std::stoul(f[0])));
    EXPECT_EQ(std::stoul(f[1]), p.plant_id);
    EXPECT_EQ(f[2], partTypeName(p.type));
    EXPECT_EQ(std::stoul(f[4]), p.parent_id);
    EXPECT_EQ(std::stof(f[5]), p.position_m.x());  // %.9g: exact
    EXPECT_EQ(std::stof(f[7]), p.position_m.z());
    EXPECT_EQ(std::stof(f[14]), p.size_m.z());
    ++rows;
  }
  EXPECT_EQ(rows, scene.parts().size());
  writeGroundTruthCsv(scene, models.path("some.csv"), {2, 3});
  std::ifstream some(models.path("some.csv"));
  int n = 0;
  while (std::getline(some, line)) ++n;
  EXPECT_EQ(n, 3);
}

TEST(GroundTruth, JsonHasEveryPlantAndPart) {
  StickModels models;
  const Scene scene = smallScene(models.factory());
  const std::string path = models.path("gt.json");
  writeGroundTruthJson(scene, path);
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scene"], "io");
  ASSERT_EQ(j["plants"].size(), scene.plants().size());
  ASSERT_EQ(j["parts"].size(), scene.parts().size());
  const auto& p5 = j["parts"][4];
  EXPECT_EQ(p5["id"], 5);
  EXPECT_EQ(p5["type"], partTypeName(scene.part(5).type));
  EXPECT_FLOAT_EQ(p5["position_m"][1].get<float>(), scene.part(5).position_m.y());
  EXPECT_EQ(j["plants"][0]["first_part_id"], scene.plants()[0].first_part_id);
  EXPECT_THROW(writeGroundTruthJson(scene, "/proc/forbidden/gt.json"), ConfigError);
}

TEST(GroundTruth, SummaryCountsPartsByType) {
  StickModels models;
  const Scene scene = smallScene(models.factory());
  const nlohmann::json j = nlohmann::json::parse(sceneSummaryJson(scene, 1.23456));
  EXPECT_EQ(j["plants"], 6);
  EXPECT_EQ(j["parts"]["trunk"], 6);
  EXPECT_EQ(j["parts"]["leaf"], scene.partsOfType(PartType::kLeaf).size());
  EXPECT_EQ(j["triangles"], scene.triangleCount(0));
  EXPECT_DOUBLE_EQ(j["seconds"].get<double>(), 1.235);
}

}  // namespace
}  // namespace agri_fly
