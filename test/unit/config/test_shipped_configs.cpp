// Every shipped config and scene file against the loader that reads it: the file loads, and a
// typo in any one of its keys (at any depth) is refused naming the file, the misspelt key's full
// path and the key it should have been.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "agri_fly/common/timing_contract.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/control/cascaded_controller.h"
#include "agri_fly/estimation/estimator_config.h"
#include "agri_fly/lidar/lidar_model.h"
#include "agri_fly/mission/figure8.h"
#include "agri_fly/mission/mission_manager_config.h"
#include "agri_fly/planning/planner_config.h"
#include "agri_fly/render/camera_config.h"
#include "agri_fly/scene/scene_manager_config.h"
#include "agri_fly/scene/scene_params.h"
#include "agri_fly/sensors/sensor_config.h"
#include "agri_fly/simulation/sim_config.h"

namespace fs = std::filesystem;
using agri_fly::YamlReader;

namespace {

using Loader = std::function<void(const YamlReader&)>;

// config/<file> -> the loader the nodes use for it.
const std::map<std::string, Loader>& configLoaders() {
  static const std::map<std::string, Loader> loaders = {
      {"cameras.yaml", [](const YamlReader& r) { agri_fly::loadRendererConfig(r); }},
      {"controller.yaml", [](const YamlReader& r) { agri_fly::loadControllerParams(r); }},
      {"estimator.yaml", [](const YamlReader& r) { agri_fly::loadEstimatorParams(r); }},
      {"figure8.yaml", [](const YamlReader& r) { agri_fly::loadFigure8Config(r); }},
      {"lidar.yaml", [](const YamlReader& r) { agri_fly::loadLidarConfig(r); }},
      {"mission_manager.yaml", [](const YamlReader& r) { agri_fly::checkMissionManagerConfig(r); }},
      {"planner.yaml",
       [](const YamlReader& r) {
         agri_fly::checkPlannerConfigFile(r);
         agri_fly::loadDepthPyramidPlannerParams(r.child("planner"));
       }},
      {"scene_manager.yaml", [](const YamlReader& r) { agri_fly::loadSceneManagerParams(r); }},
      {"sensors.yaml", [](const YamlReader& r) { agri_fly::loadSensorConfig(r); }},
      {"sim.yaml", [](const YamlReader& r) { agri_fly::loadSimConfig(r, agri_fly::TimingContract()); }},
      {"timing.yaml", [](const YamlReader& r) { agri_fly::loadTimingContract(r); }},
  };
  return loaders;
}

struct ShippedFile {
  std::string path;  ///< relative to the source tree
  Loader load;
};

void PrintTo(const ShippedFile& file, std::ostream* out) { *out << file.path; }

std::vector<ShippedFile> shippedFiles() {
  std::vector<ShippedFile> files;
  for (const auto& [name, load] : configLoaders()) files.push_back({"config/" + name, load});
  const fs::path scenes = fs::path(AGRI_FLY_SOURCE_DIR) / "scenes";
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(scenes))
    if (e.path().extension() == ".yaml") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  for (const auto& n : names)
    files.push_back({"scenes/" + n, [](const YamlReader& r) { agri_fly::loadSceneParams(r); }});
  return files;
}

// The dotted path of every map key (sequence elements as key[i]), depth first in file order.
void keyPaths(const YAML::Node& node, const std::string& prefix, std::vector<std::string>* out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      out->push_back(path);
      keyPaths(kv.second, path, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) keyPaths(node[i], prefix + "[" + std::to_string(i) + "]", out);
  }
}

// A deep copy of `node` in which the key at `target` (a path from keyPaths) is called `name`.
YAML::Node renamed(const YAML::Node& node, const std::string& prefix, const std::string& target,
                   const std::string& name) {
  if (node.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      out[path == target ? name : key] = renamed(kv.second, path, target, name);
    }
    return out;
  }
  if (node.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < node.size(); ++i)
      out.push_back(renamed(node[i], prefix + "[" + std::to_string(i) + "]", target, name));
    return out;
  }
  return YAML::Clone(node);
}

// The typo a hurried hand makes: one letter dropped from the middle of the key.
std::string typo(const std::string& key) {
  if (key.size() < 4) return key + "x";
  std::string t = key;
  t.erase(key.size() / 2, 1);
  return t;
}

std::string lastKey(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::string tail = dot == std::string::npos ? path : path.substr(dot + 1);
  return tail;
}

std::string errorOf(const Loader& load, const YamlReader& r) {
  try {
    load(r);
  } catch (const agri_fly::ConfigError& e) {
    return e.what();
  }
  return "";
}

class ShippedConfig : public ::testing::TestWithParam<ShippedFile> {};

TEST_P(ShippedConfig, LoadsAsShipped) {
  const std::string path = std::string(AGRI_FLY_SOURCE_DIR) + "/" + GetParam().path;
  EXPECT_EQ(errorOf(GetParam().load, YamlReader::fromFile(path)), "");
}

TEST_P(ShippedConfig, EveryMisspeltKeyIsRefusedNamingFileKeyAndSuggestion) {
  const std::string source = std::string(AGRI_FLY_SOURCE_DIR) + "/" + GetParam().path;
  const YAML::Node doc = YAML::LoadFile(source);
  std::vector<std::string> paths;
  keyPaths(doc, "", &paths);
  ASSERT_FALSE(paths.empty());
  const fs::path dir = fs::temp_directory_path() / ("agri_fly_typo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string copy = (dir / fs::path(source).filename()).string();
  int checked = 0, data = 0;
  for (const std::string& path : paths) {
    const std::string key = lastKey(path);
    // Preset names are data (any name a user gives a preset), not keys a schema knows; the keys
    // inside each preset are checked like any other.
    const std::string parent = path.substr(0, path.size() - key.size());
    if (parent == "imu_presets." || parent == "effects_presets.") {
      ++data;
      continue;
    }
    const std::string bad = typo(key);
    const std::string bad_path = path.substr(0, path.size() - key.size()) + bad;
    YAML::Emitter out;
    out << renamed(doc, "", path, bad);
    std::ofstream(copy) << out.c_str() << "\n";
    const std::string error = errorOf(GetParam().load, YamlReader::fromFile(copy));
    EXPECT_EQ(error.rfind(copy + ": " + bad_path + ": unknown key", 0), 0u) << path << " -> " << bad << ": " << error;
    EXPECT_NE(error.find("'" + key + "'"), std::string::npos) << "no suggestion of " << key << ": " << error;
    ++checked;
  }
  fs::remove_all(dir);
  EXPECT_EQ(checked + data, static_cast<int>(paths.size()));
}

INSTANTIATE_TEST_SUITE_P(AllFiles, ShippedConfig, ::testing::ValuesIn(shippedFiles()),
                         [](const ::testing::TestParamInfo<ShippedFile>& info) {
                           std::string name = info.param.path;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(ShippedConfigs, EveryConfigFileHasALoader) {
  for (const auto& e : fs::directory_iterator(fs::path(AGRI_FLY_SOURCE_DIR) / "config")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_TRUE(configLoaders().count(e.path().filename().string()))
        << e.path() << " is shipped but no loader is tested against it";
  }
}

}  // namespace
