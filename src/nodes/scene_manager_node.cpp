// scene_manager: builds the scene a scene file describes and publishes its ground truth.
//   latched scene/plants (agri_fly/PlantArray), scene/parts (agri_fly/PlantParts, one message per
//   plant plus one for the fixtures, re-sent to every new subscriber, e.g. rosbag record),
//   latched scene/markers (visualization_msgs/MarkerArray, coloured by part type);
//   services scene/get_parts (agri_fly/GetSceneParts) and scene/export (agri_fly/ExportScene).
//   In a wind the plants sway: scene/parts stays the rest pose (stamp 0), scene/moving_parts
//   (agri_fly/PlantParts, stamped) gives the parts of moving_parts.types where they are at sim
//   time t, scene/moving_markers (visualization_msgs/MarkerArray) draws them there, and
//   scene/get_parts answers for the request's stamp (docs/sway.md).
// Params (private): scene (name or path), models_dir, scenes_dir, seed (>= 0 overrides the
// file's), config (YAML, see config/scene_manager.yaml); the run's air as the simulator has it:
// sim_config (its `seed`, `wind:`, `sway:`), run_seed, wind_speed_mps, wind_direction_deg.
#include <agri_fly/ExportScene.h>
#include <agri_fly/GetSceneParts.h>
#include <agri_fly/PlantArray.h>
#include <agri_fly/PlantParts.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/package_paths.h"
#include "agri_fly/common/run_root.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/scene_export.h"
#include "agri_fly/scene/scene_manager_config.h"
#include "agri_fly/scene/scene_params.h"
#include "agri_fly/sway/scene_in_wind.h"
#include "agri_fly/visualization/part_markers.h"
#include "agri_fly/visualization/scene_markers.h"
#include "marker_msgs.h"
#include "ros_conversions.h"
#include "run_wind_param.h"
#include "scene_param.h"
#include "startup_failure.h"

namespace agri_fly {
namespace {

namespace rc = ros_conversions;

agri_fly::PlantInfo toPlantInfo(const PlacedPlant& p) {
  agri_fly::PlantInfo m;
  m.plant_id = p.plant_id;
  m.species = p.species;
  m.pose.position = rc::toPoint(p.pose.translation());
  m.pose.orientation = rc::toQuaternion(Eigen::Quaterniond(p.pose.linear()));
  m.scale = p.scale;
  m.seed = p.seed;
  m.bounds_min = rc::toPoint(p.world_bounds.min().cast<double>());
  m.bounds_max = rc::toPoint(p.world_bounds.max().cast<double>());
  m.first_part_id = p.first_part_id;
  m.part_count = p.part_count;
  return m;
}

void appendPart(const Part& p, agri_fly::PlantParts* m) {
  m->ids.push_back(p.id);
  m->types.push_back(static_cast<std::uint8_t>(p.type));
  m->levels.push_back(p.level);
  m->parent_ids.push_back(p.parent_id);
  m->positions.insert(m->positions.end(), {p.position_m.x(), p.position_m.y(), p.position_m.z()});
  m->orientations.insert(m->orientations.end(),
                         {p.orientation.w(), p.orientation.x(), p.orientation.y(), p.orientation.z()});
  m->sizes.insert(m->sizes.end(), {p.size_m.x(), p.size_m.y(), p.size_m.z()});
}

class SceneManager {
 public:
  SceneManager(ros::NodeHandle& nh, ros::NodeHandle& pnh, SceneManagerParams params, Scene scene,
               const std::string& scene_file, const RunWind& air)
      : params_(std::move(params)), scene_(std::move(scene)),
        scene_file_(std::filesystem::absolute(scene_file).lexically_normal().string()),
        scene_file_digest_(sceneFileDigest(scene_file)) {
    if (!air.wind.off()) canopy_ = std::make_unique<SceneInWind>(scene_, air.wind, air.sway, air.run_seed);
    const auto t0 = std::chrono::steady_clock::now();
    buildPartMessages();
    plants_pub_ = nh.advertise<agri_fly::PlantArray>("scene/plants", 1, true);
    // Not latched (a latched topic keeps one message): every new subscriber gets all of them.
    parts_pub_ = nh.advertise<agri_fly::PlantParts>(
        "scene/parts", static_cast<std::uint32_t>(part_messages_.size() + 8),
        [this](const ros::SingleSubscriberPublisher& pub) {
          for (const auto& m : part_messages_) pub.publish(m);
        });
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("scene/markers", 1, true);
    get_parts_srv_ = nh.advertiseService("scene/get_parts", &SceneManager::getParts, this);
    export_srv_ = nh.advertiseService("scene/export", &SceneManager::exportScene, this);
    publishPlants();
    if (params_.markers_enabled) publishMarkers();
    if (canopy_ && params_.moving_parts_rate_hz > 0.0) startMovingParts(nh);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ROS_INFO("scene_manager: '%s' ready: %zu plants, %zu parts in %zu messages, %zu triangles (prepared in %.2f s)",
             scene_.params().name.c_str(), scene_.plants().size(), scene_.parts().size(), part_messages_.size(),
             scene_.triangleCount(0), seconds);
  }

 private:
  std_msgs::Header header() const {
    std_msgs::Header h;
    h.frame_id = params_.frame_id;
    h.stamp = ros::Time(0);  // static ground truth: valid at every time
    return h;
  }

  void buildPartMessages() {
    agri_fly::PlantParts fixtures;
    fixtures.header = header();
    fixtures.plant_id = 0;
    fixtures.species = "fixtures";
    for (const PlacedPlant& f : scene_.fixtures())
      for (std::uint32_t i = 0; i < f.part_count; ++i) appendPart(scene_.part(f.first_part_id + i), &fixtures);
    part_messages_.push_back(std::move(fixtures));
    for (const PlacedPlant& p : scene_.plants()) {
      agri_fly::PlantParts m;
      m.header = header();
      m.plant_id = p.plant_id;
      m.species = p.species;
      m.ids.reserve(p.part_count);
      for (std::uint32_t i = 0; i < p.part_count; ++i) appendPart(scene_.part(p.first_part_id + i), &m);
      part_messages_.push_back(std::move(m));
    }
  }

  // The moving parts' ids in id order, and the timer that publishes where they are. Sim time: the
  // timer fires as /clock advances; each message carries the instant its poses are for.
  void startMovingParts(ros::NodeHandle& nh) {
    for (const Part& p : scene_.parts()) {
      const bool wanted = std::find(params_.moving_part_types.begin(), params_.moving_part_types.end(), p.type) !=
                          params_.moving_part_types.end();
      if (wanted && canopy_->sway().maxDisplacementM(p.id) > 0.0f) moving_ids_.push_back(p.id);
    }
    moving_pub_ = nh.advertise<agri_fly::PlantParts>("scene/moving_parts", 10);
    moving_markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("scene/moving_markers", 2);
    const double period_s = 1.0 / params_.moving_parts_rate_hz;
    moving_timer_ = nh.createTimer(ros::Duration(period_s), [this, period_s](const ros::TimerEvent& e) {
      const bool parts = moving_pub_.getNumSubscribers() > 0, markers = moving_markers_pub_.getNumSubscribers() > 0;
      if (!parts && !markers) return;
      // On the rate's grid of sim time, whatever the timer's jitter.
      const ros::Time stamp = ros::Time(std::round(e.current_real.toSec() / period_s) * period_s);
      std::vector<Part> moved;
      moved.reserve(moving_ids_.size());
      for (PartId id : moving_ids_) moved.push_back(canopy_->partAt(id, stamp.toSec()));
      std_msgs::Header h;
      h.frame_id = params_.frame_id;
      h.stamp = stamp;
      if (parts) {
        agri_fly::PlantParts m;
        m.header = h;
        m.species = "moving";
        m.ids.reserve(moved.size());
        for (const Part& p : moved) appendPart(p, &m);
        moving_pub_.publish(m);
      }
      // The same parts at the same instant, for rviz (rviz/mission.rviz shows them in a wind).
      if (markers) moving_markers_pub_.publish(rc::toMarkerArray(partMarkers(moved), h));
    });
    ROS_INFO("scene_manager: the canopy sways in a %.1f m/s wind; scene/moving_parts: %zu parts at %.1f Hz",
             canopy_->wind().speed_mps, moving_ids_.size(), params_.moving_parts_rate_hz);
  }

  void publishPlants() {
    agri_fly::PlantArray msg;
    msg.header = header();
    msg.scene = scene_.params().name;
    msg.seed = scene_.params().seed;
    msg.scene_file = scene_file_;
    msg.scene_file_digest = scene_file_digest_;
    msg.part_count = static_cast<std::uint32_t>(scene_.parts().size());
    for (const PlacedPlant& p : scene_.plants()) msg.plants.push_back(toPlantInfo(p));
    for (const PlacedPlant& p : scene_.fixtures()) msg.fixtures.push_back(toPlantInfo(p));
    plants_pub_.publish(msg);
  }

  void publishMarkers() {
    SceneMarkerParams params;
    params.lod = params_.markers_lod;
    params.leaves = params_.markers_leaves;
    params.max_triangles = params_.markers_max_triangles;
    const SceneMarkers markers = sceneMarkers(scene_, params);
    if (markers.truncated) ROS_WARN("scene_manager: markers stop at %ld triangles (markers.max_triangles)", markers.triangles);
    markers_pub_.publish(rc::toMarkerArray(markers.markers, header()));
  }

  bool getParts(agri_fly::GetSceneParts::Request& req, agri_fly::GetSceneParts::Response& res) {
    PartType type = PartType::kGround;
    if (!req.type.empty() && !parsePartType(req.type, &type)) {
      res.success = false;
      res.message = "unknown part type '" + req.type + "' (ground, trunk, branch, leaf, fruit, flower, structure)";
      return true;
    }
    // In a wind the poses are those at the request's stamp (0: at rest).
    const bool moved = canopy_ && !req.stamp.isZero();
    std::vector<PartId> candidates;
    if (req.plant_id != 0) {
      candidates = scene_.partsOfPlant(req.plant_id);
      if (candidates.empty()) {
        res.success = false;
        res.message = "no plant with id " + std::to_string(req.plant_id) + " (1.." +
                      std::to_string(scene_.plants().size()) + ")";
        return true;
      }
    } else if (req.use_box) {
      // Whatever may have swayed into the box: its rest pose lies within the bound of it.
      Eigen::AlignedBox3f box(rc::fromPoint(req.box_min).cast<float>(), rc::fromPoint(req.box_max).cast<float>());
      const float reach = moved ? canopy_->maxDisplacementM() : 0.0f;
      box.min().array() -= reach;
      box.max().array() += reach;
      candidates = scene_.partsInBox(box);
    } else if (!req.type.empty()) {
      candidates = scene_.partsOfType(type);
    } else {
      candidates.resize(scene_.parts().size());
      for (std::size_t i = 0; i < candidates.size(); ++i) candidates[i] = static_cast<PartId>(i + 1);
    }
    const Eigen::AlignedBox3f box(rc::fromPoint(req.box_min).cast<float>(), rc::fromPoint(req.box_max).cast<float>());
    res.parts.header = header();
    if (moved) res.parts.header.stamp = req.stamp;
    res.parts.plant_id = req.plant_id;
    if (req.plant_id != 0) res.parts.species = scene_.plants()[req.plant_id - 1].species;
    res.truncated = false;
    for (PartId id : candidates) {
      const Part p = moved ? canopy_->partAt(id, req.stamp.toSec()) : scene_.part(id);
      if (!req.type.empty() && p.type != type) continue;
      if (req.use_box && !box.contains(p.position_m)) continue;
      if (req.max_parts > 0 && res.parts.ids.size() >= req.max_parts) {
        res.truncated = true;
        break;
      }
      appendPart(p, &res.parts);
    }
    res.success = true;
    res.message = std::to_string(res.parts.ids.size()) + " parts";
    return true;
  }

  bool exportScene(agri_fly::ExportScene::Request& req, agri_fly::ExportScene::Response& res) {
    try {
      // Anyone who reaches the master can call this: it writes only inside the run root.
      const std::string dir = makeFolderInRunRoot(req.directory, "scene/export", "directory");
      const std::string base = dir + "/" + scene_.params().name;
      // A file there that is a link out of the run root is refused, not written through.
      std::vector<std::string> outputs;
      if (req.ground_truth) outputs = {base + "_parts.csv", base + "_ground_truth.json"};
      for (const std::string& f : req.mesh_formats) outputs.push_back(base + "." + f);
      for (const std::string& f : outputs) pathInRunRoot(f, runRoot(), "scene/export", "directory");
      if (req.ground_truth) {
        writeGroundTruthCsv(scene_, base + "_parts.csv");
        res.files.push_back(base + "_parts.csv");
        writeGroundTruthJson(scene_, base + "_ground_truth.json");
        res.files.push_back(base + "_ground_truth.json");
      }
      for (const std::string& f : req.mesh_formats) {
        exportSceneMesh(scene_, base + "." + f, req.lod);
        res.files.push_back(base + "." + f);
      }
      res.success = true;
      res.message = "wrote " + std::to_string(res.files.size()) + " files";
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
    }
    return true;
  }

  SceneManagerParams params_;
  std::string scene_file_, scene_file_digest_;  // recorded in bags: replay.launch rebuilds from them
  Scene scene_;
  std::unique_ptr<SceneInWind> canopy_;  // null in still air
  std::vector<PartId> moving_ids_;       // published on scene/moving_parts
  ros::Publisher moving_pub_, moving_markers_pub_;
  ros::Timer moving_timer_;
  std::vector<agri_fly::PlantParts> part_messages_;
  ros::Publisher plants_pub_, parts_pub_, markers_pub_;
  ros::ServiceServer get_parts_srv_, export_srv_;
};

}  // namespace
}  // namespace agri_fly

int main(int argc, char** argv) {
  ros::init(argc, argv, "scene_manager");
  ros::NodeHandle nh, pnh("~");
  using namespace agri_fly;
  std::unique_ptr<SceneManager> manager;
  try {
    SceneManagerParams params;
    std::string config;
    if (pnh.getParam("config", config)) params = loadSceneManagerParams(YamlReader::fromFile(config));
    const std::string scene_arg = ros_conversions::requiredParam(pnh, "scene");
    const RunWind air = loadRunWind(pnh, pnh.param<std::string>("sim_config", ""), "run_seed");  // before the build
    const std::string scenes_dir = packageDataPath("scenes", pnh.param<std::string>("scenes_dir", ""));
    int seed = -1;
    pnh.param("seed", seed, -1);
    const std::string path = resolveScenePath(scene_arg, scenes_dir);
    std::unique_ptr<Scene> scene =
        loadSceneLogged(pnh, "scene_manager", scene_arg,
                        seed >= 0 ? std::optional<std::uint64_t>(static_cast<std::uint64_t>(seed)) : std::nullopt,
                        params.build_threads);
    manager = std::make_unique<SceneManager>(nh, pnh, params, std::move(*scene), path, air);
  } catch (const ConfigError& e) {
    ROS_FATAL("scene_manager: %s", e.what());
    return agri_fly::startupFailure();
  } catch (const std::exception& e) {
    ROS_FATAL("scene_manager: %s", e.what());
    return agri_fly::startupFailure();
  }
  ros::spin();
  return 0;
}
