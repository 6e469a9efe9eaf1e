// generate_scene_tool <name-or-path> [--export DIR] [--seed N] [--models DIR] [--scenes DIR]
//                     [--formats obj,ply,gltf] [--lod N] [--threads N]
// Builds a scene, optionally exports its ground truth (CSV, JSON) and meshes, and prints as its
// LAST line one JSON object: {"plants": N, "parts": {...}, "triangles": N, "seconds": S}.
// Exit codes: 0 ok, 1 bad input (the message names the file and key), 2 usage.
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "agri_fly/common/package_paths.h"
#include "agri_fly/common/config_error.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/scene_export.h"

namespace {

int usage(const char* argv0) {
  std::cerr << "usage: " << argv0
            << " <scene-name-or-path> [--export DIR] [--seed N] [--models DIR] [--scenes DIR]"
               " [--formats obj,ply,gltf] [--lod N] [--threads N]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace agri_fly;
  std::string scene_arg, export_dir, formats = "obj,ply,gltf";
  std::string models_dir, scenes_dir;  // default: the package data (packageDataDir)
  std::optional<std::uint64_t> seed;
  int lod = 0, threads = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "missing value after " << a << "\n";
        std::exit(usage(argv[0]));
      }
      return argv[++i];
    };
    try {
      if (a == "--export") export_dir = value();
      else if (a == "--seed") seed = std::stoull(value());
      else if (a == "--models") models_dir = value();
      else if (a == "--scenes") scenes_dir = value();
      else if (a == "--formats") formats = value();
      else if (a == "--lod") lod = std::stoi(value());
      else if (a == "--threads") threads = std::stoi(value());
      else if (a == "-h" || a == "--help") return usage(argv[0]);
      else if (!a.empty() && a[0] == '-') {
        std::cerr << "unknown option " << a << "\n";
        return usage(argv[0]);
      } else if (scene_arg.empty()) scene_arg = a;
      else return usage(argv[0]);
    } catch (const std::exception&) {
      std::cerr << "bad number for " << a << "\n";
      return usage(argv[0]);
    }
  }
  if (scene_arg.empty()) return usage(argv[0]);
  try {
    const auto start = std::chrono::steady_clock::now();
    const std::string path = resolveScenePath(scene_arg, packageDataPath("scenes", scenes_dir));
    SceneParams params = loadSceneParams(YamlReader::fromFile(path));
    if (seed) params.seed = *seed;
    if (threads > 0) params.build_threads = threads;
    PlantFactory factory(packageDataPath("models", models_dir));
    Scene scene(params, factory);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "scene '" << params.name << "' from " << path << ": " << scene.plants().size() << " plants, "
              << scene.parts().size() << " parts, " << scene.triangleCount(0) << " triangles (lod 0)" << std::endl;
    if (!export_dir.empty()) {
      writeGroundTruthCsv(scene, export_dir + "/" + params.name + "_parts.csv");
      writeGroundTruthJson(scene, export_dir + "/" + params.name + "_ground_truth.json");
      std::stringstream ss(formats);
      std::string f;
      while (std::getline(ss, f, ',')) {
        if (f.empty()) continue;
        const std::string mesh_path = export_dir + "/" + params.name + "." + f;
        exportSceneMesh(scene, mesh_path, lod);
        std::cout << "wrote " << mesh_path << std::endl;
      }
      std::cout << "wrote " << export_dir << "/" << params.name << "_parts.csv and _ground_truth.json" << std::endl;
    }
    std::cout << sceneSummaryJson(scene, seconds) << std::endl;
    return 0;
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 1;
  }
}
