// The scene cache (scene_cache.h): a scene read from the cache is the built one (every part,
// mesh and capsule, and the answers of its queries), its key follows every input, a broken entry
// is rebuilt, and concurrent loaders build once.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <unistd.h>

#include "agri_fly/common/random.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/scene_cache.h"

namespace agri_fly {
namespace {

namespace fs = std::filesystem;

// Two short rows of the real vine generator on a trellis, and a bench: every kind of object a
// cache entry holds (plants with two LODs, structures, ground, capsules), built in well under a second.
constexpr char kSceneYaml[] = R"(name: cache_test
seed: 7
ground: {center_m: [4, 2], size_m: [20, 12], color: [118, 100, 70]}
blocks:
  - name: vines
    species: vsp_grapevine
    rows: 2
    plants_per_row: 2
    row_spacing_m: 3.0
    plant_spacing_m: 2.0
    origin_m: [0, 0, 0]
    trellis: {post_spacing_m: 6.0, post_height_m: 1.9, wire_heights_m: [0.9, 1.7], wire_radius_m: 0.0015, end_overhang_m: 1.0}
    lods:
      - {branch_facets: 5, fruit_subdivisions: 1, max_distance_m: 20}
      - {branch_facets: 3, fruit_subdivisions: 0, max_distance_m: 1000}
structures:
  - {type: bench, origin_m: [4, 8, 0], yaw_deg: 0, length_m: 4, width_m: 1.0, top_height_m: 0.9}
)";

class SceneCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("agri_fly_scene_cache_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "scenes");
    // A private copy of the species: a test may change one.
    fs::copy(fs::path(AGRI_FLY_SOURCE_DIR) / "models", root_ / "models", fs::copy_options::recursive);
    std::ofstream(scenePath()) << kSceneYaml;
    cache_.dir = (root_ / "cache").string();
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string scenePath() const { return (root_ / "scenes" / "cache_test.yaml").string(); }
  std::string scenesDir() const { return (root_ / "scenes").string(); }
  std::string modelsDir() const { return (root_ / "models").string(); }
  LoadedScene load(std::optional<std::uint64_t> seed = std::nullopt, const SceneLoadEvents& events = {}) const {
    return loadSceneShared("cache_test", scenesDir(), modelsDir(), seed, cache_, events);
  }
  std::string key(std::uint64_t seed = 7) const {
    SceneParams p = loadSceneParams(YamlReader::fromFile(scenePath()));
    p.seed = seed;
    return sceneCacheKey(scenePath(), p, modelsDir());
  }
  std::size_t entries() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(cache_.dir))
      if (e.path().extension() == ".scene") ++n;
    return n;
  }

  fs::path root_;
  SceneCacheParams cache_;
};

void expectSameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices_m.size(), b.vertices_m.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.vertices_m.size(); ++i) {
    ASSERT_EQ(a.vertices_m[i], b.vertices_m[i]);
    ASSERT_EQ(a.normals[i], b.normals[i]);
    ASSERT_EQ(a.colors[i].r, b.colors[i].r);
    ASSERT_EQ(a.colors[i].g, b.colors[i].g);
    ASSERT_EQ(a.colors[i].b, b.colors[i].b);
  }
  for (std::size_t t = 0; t < a.triangles.size(); ++t) {
    ASSERT_EQ(a.triangles[t], b.triangles[t]);
    ASSERT_EQ(a.triangle_part_ids[t], b.triangle_part_ids[t]);
  }
}

/// Everything a node can see of a scene is equal, bit for bit: tables, meshes and query answers.
void expectSameScene(const Scene& built, const Scene& read) {
  ASSERT_EQ(built.plants().size(), read.plants().size());
  for (std::size_t i = 0; i < built.plants().size(); ++i) {
    const PlacedPlant &a = built.plants()[i], &b = read.plants()[i];
    EXPECT_EQ(a.plant_id, b.plant_id);
    EXPECT_EQ(a.species, b.species);
    EXPECT_EQ(a.pose.matrix(), b.pose.matrix());
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.scale, b.scale);
    EXPECT_EQ(a.first_part_id, b.first_part_id);
    EXPECT_EQ(a.part_count, b.part_count);
    EXPECT_EQ(a.world_bounds.min(), b.world_bounds.min());
  }
  ASSERT_EQ(built.fixtures().size(), read.fixtures().size());
  for (std::size_t i = 0; i < built.fixtures().size(); ++i) EXPECT_EQ(built.fixtures()[i].species, read.fixtures()[i].species);
  ASSERT_EQ(built.parts().size(), read.parts().size());
  for (std::size_t i = 0; i < built.parts().size(); ++i) {
    const Part &a = built.parts()[i], &b = read.parts()[i];
    ASSERT_EQ(a.id, b.id);
    ASSERT_EQ(a.plant_id, b.plant_id);
    ASSERT_EQ(a.type, b.type);
    ASSERT_EQ(a.level, b.level);
    ASSERT_EQ(a.parent_id, b.parent_id);
    ASSERT_EQ(a.position_m, b.position_m);
    ASSERT_EQ(a.orientation.coeffs(), b.orientation.coeffs());
    ASSERT_EQ(a.size_m, b.size_m);
  }
  ASSERT_EQ(built.chunks().size(), read.chunks().size());
  for (std::size_t c = 0; c < built.chunks().size(); ++c) {
    const SceneChunk &a = built.chunks()[c], &b = read.chunks()[c];
    EXPECT_EQ(a.plant_id, b.plant_id);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.lod_max_distance_m, b.lod_max_distance_m);
    ASSERT_EQ(a.lods.size(), b.lods.size());
    for (std::size_t l = 0; l < a.lods.size(); ++l) expectSameMesh(a.lods[l], b.lods[l]);
  }
  ASSERT_EQ(built.capsules().size(), read.capsules().size());
  for (std::size_t i = 0; i < built.capsules().size(); ++i) {
    EXPECT_EQ(built.capsules()[i].a_m, read.capsules()[i].a_m);
    EXPECT_EQ(built.capsules()[i].radius_m, read.capsules()[i].radius_m);
    EXPECT_EQ(built.capsules()[i].part_id, read.capsules()[i].part_id);
  }
  // The indices rebuilt from the read data answer as the built ones do.
  Random rng(11);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3f p(rng.uniform(-2.0, 10.0), rng.uniform(-2.0, 9.0), rng.uniform(0.0, 2.5));
    const Eigen::Vector3f d(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    PartId na = kNoPart, nb = kNoPart;
    ASSERT_EQ(built.distanceToWoody(p, &na), read.distanceToWoody(p, &nb));
    ASSERT_EQ(na, nb);
    const auto ca = built.sphereCollision(p, 0.3f, true), cb = read.sphereCollision(p, 0.3f, true);
    ASSERT_EQ(ca.has_value(), cb.has_value());
    if (ca) ASSERT_EQ(ca->part_id, cb->part_id);
    const auto ra = built.raycast(p, d, 15.0f), rb = read.raycast(p, d, 15.0f);
    ASSERT_EQ(ra.has_value(), rb.has_value());
    if (ra) {
      ASSERT_EQ(ra->distance_m, rb->distance_m);
      ASSERT_EQ(ra->part_id, rb->part_id);
    }
  }
}

TEST_F(SceneCacheTest, TheFirstLoadBuildsAndStoresTheNextReadsTheSameScene) {
  const LoadedScene first = load();
  EXPECT_FALSE(first.from_cache);
  EXPECT_EQ(first.scene_file, scenePath());
  ASSERT_FALSE(first.cache_path.empty());
  EXPECT_TRUE(fs::is_regular_file(first.cache_path));
  EXPECT_GT(first.scene.plants().size(), 0u);
  const LoadedScene second = load();
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(second.cache_path, first.cache_path);
  EXPECT_EQ(second.scene.params().name, "cache_test");
  // Against an independent build without any cache.
  const Scene reference = Scene::load(scenePath(), scenesDir(), PlantFactory(modelsDir()));
  expectSameScene(reference, second.scene);
  expectSameScene(reference, first.scene);
  EXPECT_EQ(entries(), 1u);
}

TEST_F(SceneCacheTest, TheKeyFollowsEveryInput) {
  const std::string k = key();
  EXPECT_EQ(k.size(), 16u);
  EXPECT_EQ(k, key()) << "the key is a function of the inputs";
  EXPECT_NE(k, key(8)) << "another seed is another scene";
  std::ofstream(scenePath(), std::ios::app) << "# a comment is another file\n";
  const std::string after_scene_edit = key();
  EXPECT_NE(k, after_scene_edit);
  std::ofstream(fs::path(modelsDir()) / "species" / "vsp_grapevine.yaml", std::ios::app) << "# edited\n";
  EXPECT_NE(after_scene_edit, key()) << "a changed species file is another scene";
}

TEST_F(SceneCacheTest, AnotherSeedIsAnotherEntryAndOldEntriesArePruned) {
  cache_.max_entries = 2;
  const LoadedScene a = load(1);
  const LoadedScene b = load(2);
  EXPECT_NE(a.cache_path, b.cache_path);
  EXPECT_NE(a.scene.plants()[0].seed, b.scene.plants()[0].seed);
  const LoadedScene c = load(3);
  EXPECT_EQ(entries(), 2u);
  EXPECT_TRUE(fs::exists(c.cache_path));
  EXPECT_FALSE(c.from_cache);
}

TEST_F(SceneCacheTest, ABrokenEntryIsRebuiltWithAWarning) {
  const LoadedScene first = load();
  const auto size = fs::file_size(first.cache_path);
  fs::resize_file(first.cache_path, size / 2);
  std::string why;
  SceneParams params = loadSceneParams(YamlReader::fromFile(scenePath()));
  EXPECT_FALSE(readSceneFile(first.cache_path, key(), params, &why).has_value());
  EXPECT_NE(why.find("truncated"), std::string::npos) << why;
  EXPECT_FALSE(readSceneFile(first.cache_path, "0123456789abcdef", params, &why).has_value());

  std::vector<std::string> warnings;
  SceneLoadEvents events;
  events.warning = [&](const std::string& w) { warnings.push_back(w); };
  const LoadedScene again = load(std::nullopt, events);
  EXPECT_FALSE(again.from_cache);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("rebuilding"), std::string::npos) << warnings[0];
  EXPECT_EQ(fs::file_size(again.cache_path), size);
  EXPECT_TRUE(load().from_cache);
}

TEST_F(SceneCacheTest, AnEntryOfAnotherKeyIsNotRead) {
  const LoadedScene first = load();
  SceneParams params = loadSceneParams(YamlReader::fromFile(scenePath()));
  std::string why;
  EXPECT_FALSE(readSceneFile(first.cache_path, key(8), params, &why).has_value());
  EXPECT_NE(why.find("another scene"), std::string::npos) << why;
  std::ofstream(fs::path(cache_.dir) / "junk.scene") << "not a scene";
  EXPECT_FALSE(readSceneFile((fs::path(cache_.dir) / "junk.scene").string(), key(), params, &why).has_value());
  EXPECT_NE(why.find("not a scene cache file"), std::string::npos) << why;
}

TEST_F(SceneCacheTest, ConcurrentLoadersBuildOnce) {
  std::atomic<int> builders{0};
  SceneLoadEvents events;
  events.building = [&](std::size_t built, std::size_t) {
    if (built == 1) ++builders;
  };
  auto a = std::async(std::launch::async, [&] { return load(std::nullopt, events); });
  auto b = std::async(std::launch::async, [&] { return load(std::nullopt, events); });
  const LoadedScene la = a.get(), lb = b.get();
  EXPECT_EQ(builders.load(), 1);
  EXPECT_NE(la.from_cache, lb.from_cache) << "one built, the other read";
  expectSameScene(la.scene, lb.scene);
}

TEST_F(SceneCacheTest, AnUnusableCacheFolderBuildsHereWithAWarning) {
  std::ofstream(root_ / "a_file") << "x";
  cache_.dir = (root_ / "a_file" / "cache").string();  // under a regular file: cannot be created
  std::vector<std::string> warnings;
  SceneLoadEvents events;
  events.warning = [&](const std::string& w) { warnings.push_back(w); };
  const LoadedScene loaded = load(std::nullopt, events);
  EXPECT_FALSE(loaded.from_cache);
  EXPECT_GT(loaded.scene.plants().size(), 0u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("not writable"), std::string::npos) << warnings[0];
}

TEST_F(SceneCacheTest, NoCacheFolderMeansBuildEveryTime) {
  cache_.dir.clear();
  EXPECT_FALSE(load().from_cache);
  EXPECT_FALSE(load().from_cache);
  EXPECT_FALSE(fs::exists(root_ / "cache"));
}

TEST(SceneCacheDir, TheEnvironmentChoosesTheFolder) {
  const char* saved = std::getenv("AGRI_FLY_SCENE_CACHE");
  const std::string keep = saved ? saved : "";
  ::setenv("AGRI_FLY_SCENE_CACHE", "/somewhere/scenes", 1);
  EXPECT_EQ(defaultSceneCacheDir(), "/somewhere/scenes");
  ::setenv("AGRI_FLY_SCENE_CACHE", "off", 1);
  EXPECT_EQ(defaultSceneCacheDir(), "");
  ::setenv("AGRI_FLY_SCENE_CACHE", "", 1);
  ::setenv("XDG_CACHE_HOME", "/xdg", 1);
  EXPECT_EQ(defaultSceneCacheDir(), "/xdg/agri_fly/scenes");
  if (saved) ::setenv("AGRI_FLY_SCENE_CACHE", keep.c_str(), 1);
  else ::unsetenv("AGRI_FLY_SCENE_CACHE");
  ::unsetenv("XDG_CACHE_HOME");
}

}  // namespace
}  // namespace agri_fly
