#pragma once
// The scene a node was given as ~scene (a name in ~scenes_dir, default the package's scenes/, or a
// path), built with the plant species of ~models_dir (default the package's models/; both found
// by packageDataDir()), through the scene cache (~scene_cache_dir, default
// defaultSceneCacheDir(): the first process builds it, the others read it), with progress logged.
#include <ros/ros.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "agri_fly/common/package_paths.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/scene_cache.h"

namespace agri_fly {

/// Loads a scene for node `who`, logging what takes time: the build's progress with an estimate of
/// the time left, the wait for another process building it, and where it came from. Throws
/// ConfigError for an unknown scene or a bad file.
inline std::unique_ptr<Scene> loadSceneLogged(const ros::NodeHandle& pnh, const std::string& who,
                                              const std::string& scene, std::optional<std::uint64_t> seed = {},
                                              std::optional<int> build_threads = {}) {
  const std::string scenes_dir = packageDataPath("scenes", pnh.param<std::string>("scenes_dir", ""));
  const std::string models_dir = packageDataPath("models", pnh.param<std::string>("models_dir", ""));
  SceneCacheParams cache;
  cache.dir = pnh.param<std::string>("scene_cache_dir", defaultSceneCacheDir());
  if (cache.dir == "off") cache.dir.clear();
  const ros::WallTime start = ros::WallTime::now();
  double next_log_s = 5.0;
  SceneLoadEvents events;
  events.building = [&](std::size_t built, std::size_t total) {
    const double t = (ros::WallTime::now() - start).toSec();
    if (t < next_log_s || built == 0) return;
    next_log_s = t + 5.0;
    ROS_INFO("%s: building scene '%s': %zu of %zu objects (%.0f s, about %.0f s left)", who.c_str(), scene.c_str(),
             built, total, t, t / static_cast<double>(built) * static_cast<double>(total - built));
  };
  events.waiting = [&](double waited_s) {
    ROS_INFO("%s: waiting for another process building scene '%s' (%.0f s)", who.c_str(), scene.c_str(), waited_s);
  };
  events.warning = [&](const std::string& what) { ROS_WARN("%s: %s", who.c_str(), what.c_str()); };
  LoadedScene loaded = loadSceneShared(scene, scenes_dir, models_dir, seed, cache, events, build_threads);
  ROS_INFO("%s: scene '%s' from %s: %s in %.1f s (%zu plants)%s%s", who.c_str(), loaded.scene.params().name.c_str(),
           loaded.scene_file.c_str(), loaded.from_cache ? "read from the cache" : "built", loaded.seconds,
           loaded.scene.plants().size(),
           loaded.cache_path.empty() ? "" : loaded.from_cache ? ": " : ", cached as ", loaded.cache_path.c_str());
  return std::make_unique<Scene>(std::move(loaded.scene));
}

/// nullptr when ~scene is unset or empty; else loadSceneLogged(pnh, who, ~scene).
inline std::unique_ptr<Scene> loadSceneParam(const ros::NodeHandle& pnh, const std::string& who) {
  std::string scene;
  if (!pnh.getParam("scene", scene) || scene.empty()) return nullptr;
  return loadSceneLogged(pnh, who, scene);
}

}  // namespace agri_fly
