// bench_scene build <scene> [--models DIR] [--scenes DIR] [--threads N]
//   -> "build_<scene>: <seconds> s", "peak_rss_<scene>: <MB> MB" and the scene cache entry's size,
//      write and read times ("cache_entry_<scene>: ...")
// bench_scene queries <scene> [--n N] [...]
//   -> sphere collision, woody distance and ray-cast queries per second on random points in the
//      scene's flight volume (fixed seed), last line "bench_scene: <N> collision queries/s".
// Timing uses the wall clock: this is a benchmark, not part of the core.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <iostream>
#include <string>
#include <vector>

#include "agri_fly/common/package_paths.h"
#include "agri_fly/common/config_error.h"
#include "agri_fly/common/random.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/scene_cache.h"

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace agri_fly;
  if (argc < 3) {
    std::cerr << "usage: " << argv[0] << " build|queries <scene> [--n N] [--threads N] [--models DIR] [--scenes DIR]\n";
    return 2;
  }
  const std::string mode = argv[1], scene_arg = argv[2];
  std::string models_dir, scenes_dir;  // default: the package data (packageDataDir)
  int n = 1000000, threads = -1;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--n") n = std::stoi(v);
    else if (a == "--threads") threads = std::stoi(v);
    else if (a == "--models") models_dir = v;
    else if (a == "--scenes") scenes_dir = v;
  }
  try {
    SceneParams params = loadSceneParams(YamlReader::fromFile(resolveScenePath(scene_arg, packageDataPath("scenes", scenes_dir))));
    if (threads > 0) params.build_threads = threads;
    PlantFactory factory(packageDataPath("models", models_dir));
    const double t0 = now();
    Scene scene(params, factory);
    const double build_s = now() - t0;
    const std::string name = params.name;
    if (mode == "build") {
      std::printf("%s: %zu plants, %zu parts, %zu triangles lod0, %zu triangles lod1\n", name.c_str(),
                  scene.plants().size(), scene.parts().size(), scene.triangleCount(0), scene.triangleCount(1));
      for (const PlacedPlant& p : scene.plants()) {
        if (p.plant_id != 1) break;
        const SceneChunk* chunk = nullptr;
        for (const auto& c : scene.chunks())
          if (c.plant_id == 1) chunk = &c;
        for (std::size_t l = 0; chunk && l < chunk->lods.size(); ++l)
          std::printf("triangles_per_plant_%s_lod%zu: %zu\n", p.species.c_str(), l, chunk->lods[l].triangleCount());
      }
      const double t_index = now();
      scene.buildIndices(params.build_threads);
      std::printf("index_build_%s: %.3f s (triangle BVHs, built lazily unless asked for)\n", name.c_str(), now() - t_index);
      std::printf("peak_rss_%s: %.0f MB\n", name.c_str(), peakRssMb());
      // The scene cache's costs (scene_cache.h): what a node pays instead of building.
      const std::string scene_file = resolveScenePath(scene_arg, packageDataPath("scenes", scenes_dir));
      const std::string key = sceneCacheKey(scene_file, params, packageDataPath("models", models_dir));
      const std::string entry = (std::filesystem::temp_directory_path() / ("bench_scene_" + key + ".scene")).string();
      const double t_write = now();
      writeSceneFile(scene, key, entry);
      const double write_s = now() - t_write;
      const double t_read = now();
      const std::optional<Scene> read = readSceneFile(entry, key, params);
      const double read_s = now() - t_read;
      std::printf("cache_entry_%s: %.0f MB, written in %.3f s, read in %.3f s%s\n", name.c_str(),
                  std::filesystem::file_size(entry) / 1e6, write_s, read_s, read ? "" : " (READ FAILED)");
      std::filesystem::remove(entry);
      std::printf("build_%s: %.3f s\n", name.c_str(), build_s);
      return read ? 0 : 1;
    }
    const double t_index = now();
    scene.buildIndices(params.build_threads);
    std::printf("index_build_%s: %.3f s\n", name.c_str(), now() - t_index);
    // Random query points inside the plants' bounds, from 0.2 m to 4 m up: where a drone flies.
    Eigen::AlignedBox3f box;
    for (const auto& p : scene.plants()) box.extend(p.world_bounds);
    if (box.isEmpty()) box = scene.chunks().front().bounds;
    Random rng(42);
    const int m = 4096;
    std::vector<Eigen::Vector3f> pts(m), dirs(m);
    for (int i = 0; i < m; ++i) {
      pts[i] = Eigen::Vector3f(rng.uniform(box.min().x(), box.max().x()), rng.uniform(box.min().y(), box.max().y()),
                               rng.uniform(0.2, 4.0));
      dirs[i] = rng.gaussian3(1.0).cast<float>().normalized();
    }
    std::size_t hits = 0;
    double t = now();
    for (int i = 0; i < n; ++i) hits += scene.sphereCollision(pts[i & (m - 1)], 0.25f).has_value();
    const double collision_rate = n / (now() - t);
    const int nd = n / 4;
    t = now();
    double sum = 0.0;
    for (int i = 0; i < nd; ++i) sum += scene.distanceToWoody(pts[i & (m - 1)]);
    const double distance_rate = nd / (now() - t);
    const int nr = n / 10;
    t = now();
    std::size_t ray_hits = 0;
    for (int i = 0; i < nr; ++i) ray_hits += scene.raycast(pts[i & (m - 1)], dirs[i & (m - 1)], 10.0f).has_value();
    const double ray_rate = nr / (now() - t);
    std::printf("%s: %zu triangles, %zu capsules; %zu/%d spheres in contact, %zu/%d rays hit (sum %.1f)\n", name.c_str(),
                scene.triangleCount(0), scene.capsules().size(), hits, n, ray_hits, nr, sum);
    std::printf("raycasts_%s: %.0f per_s\n", name.c_str(), ray_rate);
    std::printf("woody_distance_queries_%s: %.0f per_s\n", name.c_str(), distance_rate);
    std::printf("bench_scene: %.0f collision queries/s\n", collision_rate);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
