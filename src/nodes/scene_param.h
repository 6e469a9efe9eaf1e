#pragma once
// The scene a node was given as ~scene (a name in ~scenes_dir, default the package's scenes/, or a
// path), built with the plant species of ~models_dir (default the package's models/; both found
// by packageDataDir()).
#include <ros/ros.h>

#include <memory>
#include <string>

#include "agri_fly/common/package_paths.h"
#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/scene/scene.h"

namespace agri_fly {

/// nullptr when ~scene is unset or empty. Throws ConfigError for an unknown scene or a bad file.
inline std::unique_ptr<Scene> loadSceneParam(const ros::NodeHandle& pnh) {
  std::string scene;
  if (!pnh.getParam("scene", scene) || scene.empty()) return nullptr;
  const std::string scenes_dir = packageDataPath("scenes", pnh.param<std::string>("scenes_dir", ""));
  const std::string models_dir = packageDataPath("models", pnh.param<std::string>("models_dir", ""));
  return std::make_unique<Scene>(Scene::load(scene, scenes_dir, PlantFactory(models_dir)));
}

}  // namespace agri_fly
