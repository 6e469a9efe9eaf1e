// renderer: renders every camera of config/cameras.yaml at its frame ticks (sim time) from the
// ground-truth pose and publishes, per camera <cam>: <cam>/image (rgb8) + <cam>/camera_info,
// <cam>/depth/image (32FC1 m, NaN = no data) + <cam>/depth/camera_info, <cam>/instance (32SC1
// part ids, 0 = nothing), all stamped with the frame tick in frame <cam>_optical. After a tick's
// images it publishes agri_fly/LockstepAck {stamp, source: "renderer"} so the simulator can step.
// Service fruit_visibility answers which fruits a camera sees; an optional dataset writer saves
// COCO-annotated images of the cameras marked `dataset: true`. In a wind (~sim_config's `wind:`,
// ~wind_speed_mps, ~run_seed: what the simulator flies in) the plants sway in every image, as the
// simulator's collisions and the scene manager's ground truth have them at the frame's stamp.
#include <agri_fly/FruitVisibility.h>
#include <agri_fly/LockstepAck.h>
#include <agri_fly/MissionStatus.h>
#include <agri_fly/VisibleFruit.h>
#include <image_transport/image_transport.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/UInt32.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <map>
#include <unordered_set>
#include <cstring>
#include <memory>
#include <optional>

#include "agri_fly/common/package_paths.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/render/camera_config.h"
#include "agri_fly/render/capture_policy.h"
#include "agri_fly/render/dataset_writer.h"
#include "agri_fly/render/frame_schedule.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/render/scene_adapter.h"
#include "agri_fly/render/sensor_effects.h"
#include "agri_fly/render/sway_rig.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/sway/scene_in_wind.h"
#include "ros_conversions.h"
#include "run_wind_param.h"
#include "scene_param.h"
#include "startup_failure.h"

namespace agri_fly {
namespace {

using ros_conversions::stampToTick;
using ros_conversions::tickToStamp;

struct NodeSettings {
  std::string config_path;
  RendererConfig config;
  std::string scene;       // name in scenes_dir or a path
  std::string scenes_dir;
  std::string models_dir;
  int scene_seed = -1;     // < 0: the scene file's seed
  std::string world_frame = "world";
  std::string dataset_dir; // "" = no dataset
  std::vector<std::size_t> config_index;  // of each served camera in the config file (noise streams)
  std::vector<std::string> on_demand;     // rendered only while subscribed (video cameras)
  bool capture_from_mission = false;      // dataset frames only while mission/status says capture
  RunWind air;                            // still air unless the run has a wind
};

/// "front, left, right, chase": for errors naming what is configured.
std::string cameraNames(const RendererConfig& config) {
  std::string names;
  for (const auto& cam : config.cameras) names += (names.empty() ? "" : ", ") + cam.intrinsics.name;
  return names;
}

NodeSettings loadSettings(const ros::NodeHandle& pnh) {
  NodeSettings s;
  s.config_path = ros_conversions::requiredParam(pnh, "config");
  s.config = loadRendererConfig(YamlReader::fromFile(s.config_path));
  // The simulator waits for the depth camera's frames at the contract's rate: a camera config
  // that disagrees would hang the mission, so it stops here.
  const TimingContract timing = ros_conversions::loadTimingContractParam();
  checkRendererTiming(s.config, timing, s.config_path);
  // ~depth_preset: the navigation depth camera's sensor effects from a preset of the cameras
  // config (the missions' depth_preset:= argument), e.g. d455; "" keeps what the file says.
  const std::string depth_preset = pnh.param<std::string>("depth_preset", "");
  if (!depth_preset.empty()) {
    const std::string why = selectEffectsPreset(&s.config, timing.depth_camera, depth_preset);
    if (!why.empty()) throw ConfigError("ROS parameter server", pnh.resolveName("depth_preset"), why + " in " + s.config_path);
  }
  // ~sun_time: the sun of the config's place (renderer.sun) at another time, e.g. for a dataset
  // over a day (the missions' sun_time:= argument); "" keeps what the file says.
  const std::string sun_time = pnh.param<std::string>("sun_time", "");
  if (!sun_time.empty()) {
    if (!s.config.sun)
      throw ConfigError("ROS parameter server", pnh.resolveName("sun_time"),
                        "needs a place for the sun: " + s.config_path + " gives renderer.sun_direction, not renderer.sun");
    s.config.sun->time = sun_time;
    try {
      s.config.renderer.sun_direction = sunDirection(*s.config.sun);
    } catch (const std::invalid_argument& e) {
      throw ConfigError("ROS parameter server", pnh.resolveName("sun_time"), e.what());
    }
  }
  pnh.param<std::string>("scene", s.scene, "almond_orchard");
  s.scenes_dir = packageDataPath("scenes", pnh.param<std::string>("scenes_dir", ""));
  s.models_dir = packageDataPath("models", pnh.param<std::string>("models_dir", ""));
  pnh.param("scene_seed", s.scene_seed, -1);
  pnh.param<std::string>("world_frame", s.world_frame, "world");
  s.dataset_dir = ros_conversions::runRootParam(pnh, "dataset_dir", /*required=*/false);
  pnh.param("on_demand_cameras", s.on_demand, std::vector<std::string>{"chase"});
  pnh.param("capture_from_mission", s.capture_from_mission, false);
  s.air = loadRunWind(pnh, pnh.param<std::string>("sim_config", ""), "run_seed");
  // ~cameras: serve only these (e.g. [front] for navigation-only missions); default all.
  std::vector<std::string> only;
  pnh.getParam("cameras", only);
  std::vector<CameraConfig> served;
  for (std::size_t i = 0; i < s.config.cameras.size(); ++i) {
    const std::string& name = s.config.cameras[i].intrinsics.name;
    if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
    served.push_back(s.config.cameras[i]);
    s.config_index.push_back(i);
  }
  for (const std::string& name : only) {
    if (!s.config.find(name)) {
      throw ConfigError("ROS parameter server", pnh.resolveName("cameras"),
                        "unknown camera '" + name + "' (" + s.config_path + " has: " + cameraNames(s.config) + ")");
    }
  }
  s.config.cameras = std::move(served);
  return s;
}

CapturePolicy capturePolicy(const NodeSettings& s) {
  std::vector<CaptureCamera> cameras;
  for (const CameraConfig& c : s.config.cameras) {
    const std::string& name = c.intrinsics.name;
    cameras.push_back({name, c.dataset, std::find(s.on_demand.begin(), s.on_demand.end(), name) != s.on_demand.end()});
  }
  CapturePolicyParams params;
  params.dataset = !s.dataset_dir.empty();
  params.capture_from_mission = s.capture_from_mission;
  return CapturePolicy(std::move(cameras), params);
}

sensor_msgs::CameraInfo cameraInfo(const PinholeCameraParams& k, const ros::Time& stamp, const std::string& frame) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = stamp;
  info.header.frame_id = frame;
  info.width = static_cast<std::uint32_t>(k.width_px);
  info.height = static_cast<std::uint32_t>(k.height_px);
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {k.fx_px, 0.0, k.cx_px, 0.0, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

template <typename T>
sensor_msgs::ImagePtr image(const std::vector<T>& data, int w, int h, int channels, const std::string& encoding,
                            const ros::Time& stamp, const std::string& frame) {
  sensor_msgs::ImagePtr msg(new sensor_msgs::Image);
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->width = static_cast<std::uint32_t>(w);
  msg->height = static_cast<std::uint32_t>(h);
  msg->encoding = encoding;
  msg->is_bigendian = 0;
  msg->step = static_cast<std::uint32_t>(w * channels * sizeof(T));
  msg->data.resize(data.size() * sizeof(T));
  std::memcpy(msg->data.data(), data.data(), msg->data.size());
  return msg;
}

class RendererNode {
 public:
  RendererNode(ros::NodeHandle nh, NodeSettings settings, std::unique_ptr<Scene> scene)
      : nh_(nh), s_(std::move(settings)), policy_(capturePolicy(s_)), scene_(std::move(scene)), clock_(s_.config.tick_s),
        tick_ns_(static_cast<std::int64_t>(std::llround(s_.config.tick_s * 1e9))), renderer_(s_.config.renderer),
        it_(nh) {
    const std::size_t triangles = uploadScene(*scene_, &renderer_);
    ROS_INFO("renderer: %s; scene '%s': %zu plants, %zu chunks, %zu full-detail triangles", renderer_.glDescription().c_str(),
             scene_->params().name.c_str(), scene_->plants().size(), scene_->chunks().size(), triangles);
    if (!s_.air.wind.off()) {
      canopy_ = std::make_unique<SceneInWind>(*scene_, s_.air.wind, s_.air.sway, s_.air.run_seed);
      renderer_.setPartRig(swayRig(canopy_->sway()));
      sway_views_ = std::make_unique<SwayMotionForViews>(canopy_->sway(), scene_->parts(), drawnPlantBounds(*scene_, renderer_));
      ROS_INFO("renderer: the canopy sways in a %.1f m/s wind (%zu modes, parts move up to %.2f m; no sun shadows)",
               canopy_->wind().speed_mps, canopy_->sway().modes().size(), canopy_->maxDisplacementM());
    }
    for (const CameraConfig& c : s_.config.cameras) {
      const std::string& name = c.intrinsics.name;
      CameraTopics t;
      // Deep queues: in lockstep the simulator only waits for the planner, so a slower subscriber
      // (a recorder, a test, rviz) would otherwise lose frames; two seconds of frames are kept.
      const std::uint32_t queue = static_cast<std::uint32_t>(std::max(5.0, 2.0 * c.rate_hz));
      if (c.rgb) t.rgb = it_.advertiseCamera(name + "/image", queue);
      if (c.depth) t.depth = it_.advertiseCamera(name + "/depth/image", queue);
      if (c.instance) t.instance = it_.advertise(name + "/instance", queue);
      topics_.push_back(t);
      exposure_.emplace_back(c.exposure);
      rates_.push_back(c.rate_hz);
      ROS_INFO("renderer: camera '%s' %dx%d, %.1f deg HFOV, %.3f Hz, frame %s%s", name.c_str(), c.intrinsics.width_px,
               c.intrinsics.height_px, c.intrinsics.horizontalFovDeg(), c.rate_hz, c.opticalFrame().c_str(),
               c.effects.any() ? (", sensor effects " + (c.effects_preset.empty() ? std::string("on") : c.effects_preset)).c_str()
                               : "");
    }
    if (!s_.dataset_dir.empty()) {
      DatasetWriterParams params;
      params.annotate = s_.config.dataset_annotate;
      dataset_ = std::make_unique<DatasetWriter>(s_.dataset_dir, sceneCategoryResolver(*scene_, s_.models_dir), params);
      ROS_INFO("renderer: writing a COCO dataset to %s", s_.dataset_dir.c_str());
      // Latched once the dataset is complete: the mission manager waits for it before it ends
      // the launch, so that no shutdown cuts a write short.
      dataset_closed_pub_ = nh_.advertise<std_msgs::UInt32>("dataset/closed", 1, /*latch=*/true);
    }
    ack_pub_ = nh_.advertise<agri_fly::LockstepAck>("lockstep/ack", 100);
    fruits_pub_ = nh_.advertise<std_msgs::UInt32>("dataset/fruits_imaged", 1, /*latch=*/true);
    if (s_.capture_from_mission) {
      ros::NodeHandle status_nh(nh_);
      status_nh.setCallbackQueue(&status_queue_);
      status_sub_ = status_nh.subscribe("mission/status", 1000, &RendererNode::onMissionStatus, this);
      // Statuses are otherwise read only when a dataset frame is due; the final one must close
      // the dataset although no frame follows it.
      if (dataset_) {
        final_status_timer_ = nh_.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) {
          status_queue_.callAvailable();
          if (policy_.missionOver()) closeDataset();
        });
      }
    }
    odom_sub_ = nh_.subscribe("ground_truth/odometry", 1000, &RendererNode::onOdometry, this,
                              ros::TransportHints().tcpNoDelay());
    visibility_srv_ = nh_.advertiseService("fruit_visibility", &RendererNode::onVisibility, this);
    // Until the first odometry arrives, announce readiness (source "renderer", stamp 0) so a
    // simulator with "renderer" in its lockstep start gate does not step before we subscribe.
    ready_timer_ = nh_.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) {
      if (last_.tick >= 0) {
        ready_timer_.stop();
        return;
      }
      agri_fly::LockstepAck ack;
      ack.header.frame_id = s_.world_frame;
      ack.source = "renderer";
      ack_pub_.publish(ack);
    });
  }

 private:
  struct CameraTopics {
    image_transport::CameraPublisher rgb, depth;
    image_transport::Publisher instance;
  };
  struct Pose {
    std::int64_t tick = -1;
    Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  };

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    Pose now;
    now.tick = stampToTick(msg->header.stamp, tick_ns_);
    now.world_T_base.linear() = ros_conversions::fromQuaternion(msg->pose.pose.orientation).normalized().toRotationMatrix();
    now.world_T_base.translation() = ros_conversions::fromPoint(msg->pose.pose.position);
    if (last_.tick >= 0 && now.tick <= last_.tick) {
      if (now.tick < last_.tick) ROS_WARN_THROTTLE(5.0, "renderer: odometry went back in time; restarting the schedule");
      if (now.tick == last_.tick) return;  // a re-sent tick: its frames are done
      last_ = Pose();
    }
    for (const DueFrame& due : framesDue(clock_, rates_, last_.tick, now.tick)) {
      const double s = last_.tick < 0 ? 1.0 : static_cast<double>(due.tick - last_.tick) / (now.tick - last_.tick);
      const Eigen::Isometry3d world_T_base =
          last_.tick < 0 ? now.world_T_base : interpolatePose(last_.world_T_base, now.world_T_base, s);
      renderFrame(due, world_T_base);
    }
    last_ = now;
  }

  void renderFrame(const DueFrame& due, const Eigen::Isometry3d& world_T_base) {
    const ros::Time stamp = tickToStamp(due.tick, tick_ns_);
    // What each camera draws this tick: only the images someone takes (a subscriber, or the
    // dataset while capturing; colour with shadows is the costliest, so a navigation camera whose
    // colour nobody watches renders depth).
    struct Shot {
      std::size_t index;
      bool capture;
      RenderRequest request;
      Eigen::Isometry3d world_T_optical;
    };
    std::vector<Shot> shots;
    for (std::size_t index : due.cameras) {
      const CameraConfig& c = s_.config.cameras[index];
      const bool capture = policy_.mayCapture(index) && capturing(index, due.tick);
      if (!policy_.renders(index, capture, watched(index))) continue;
      const CameraTopics& t = topics_[index];
      const bool dataset_frame = capture && c.dataset && dataset_;
      RenderRequest request;
      request.rgb = (c.rgb && t.rgb.getNumSubscribers() > 0) || dataset_frame;
      request.depth = (c.depth && t.depth.getNumSubscribers() > 0) || dataset_frame;
      request.instance = (c.instance && t.instance.getNumSubscribers() > 0) || dataset_frame;
      request.full_detail = c.full_detail;
      request.exposure = exposure_[index].gain();
      if (!request.rgb && !request.depth && !request.instance) continue;  // nobody takes this camera now
      shots.push_back({index, capture, request, world_T_base * c.baseToOptical()});
    }
    // The canopy at this tick, for the plants these views can show.
    if (sway_views_ && !shots.empty()) {
      std::vector<SwayMotionForViews::View> views;
      for (const Shot& shot : shots) views.push_back({s_.config.cameras[shot.index].intrinsics, shot.world_T_optical});
      sway_views_->apply(stamp.toSec(), views, &renderer_);
    }
    for (const Shot& shot : shots) {
      const std::size_t index = shot.index;
      const CameraConfig& c = s_.config.cameras[index];
      const bool capture = shot.capture;
      const RenderRequest& request = shot.request;
      const Eigen::Isometry3d& world_T_optical = shot.world_T_optical;
      const CameraTopics& t = topics_[index];
      RenderedFrame frame;
      try {
        frame = renderer_.render(c.intrinsics, world_T_optical, request);
        // The camera's loop meters what it drew (before the sensor's noise) for its next frame.
        if (request.rgb) exposure_[index].update(frame.rgb, frame.width_px, frame.height_px);
        applySensorEffects(c.effects, c.intrinsics, frameNoiseSeed(s_.config.seed, s_.config_index[index], due.tick), &frame);
      } catch (const std::exception& e) {
        ROS_FATAL("renderer: camera '%s' at %.3f s: %s", c.intrinsics.name.c_str(), stamp.toSec(), e.what());
        ros::shutdown();
        return;
      }
      const std::string frame_id = c.opticalFrame();
      const int w = frame.width_px, h = frame.height_px;
      const sensor_msgs::CameraInfo info = cameraInfo(c.intrinsics, stamp, frame_id);
      if (c.rgb && request.rgb) {
        t.rgb.publish(image(frame.rgb, w, h, 3, sensor_msgs::image_encodings::RGB8, stamp, frame_id),
                    sensor_msgs::CameraInfoPtr(new sensor_msgs::CameraInfo(info)));
      }
      if (c.depth && request.depth) {
        t.depth.publish(
            image(frame.depth_m, w, h, 1, sensor_msgs::image_encodings::TYPE_32FC1, stamp, frame_id),
            sensor_msgs::CameraInfoPtr(new sensor_msgs::CameraInfo(info)));
      }
      if (c.instance && request.instance) {
        t.instance.publish(
            image(frame.instance, w, h, 1, sensor_msgs::image_encodings::TYPE_32SC1, stamp, frame_id));
      }
      if (capture) writeDataset(c, stamp, world_T_optical, std::move(frame));
    }
    agri_fly::LockstepAck ack;
    ack.header.stamp = stamp;
    ack.header.frame_id = s_.world_frame;
    ack.source = "renderer";
    ack_pub_.publish(ack);
    latest_world_T_base_ = world_T_base;
    latest_stamp_ = stamp;
  }

  bool watched(std::size_t index) const {
    const CameraConfig& c = s_.config.cameras[index];
    const CameraTopics& t = topics_[index];
    return (c.rgb && t.rgb.getNumSubscribers() > 0) || (c.depth && t.depth.getNumSubscribers() > 0) ||
           (c.instance && t.instance.getNumSubscribers() > 0);
  }

  void onMissionStatus(const agri_fly::MissionStatus::ConstPtr& msg) {
    policy_.addMissionStatus(msg->header.stamp.toNSec(), msg->capture, msg->capture_cameras,
                             msg->phase == "landed" || msg->phase == "aborted");
  }

  // Does the mission want camera `index` to record at `tick`? The policy decides from the
  // mission's statuses by stamp; this waits (2 s at most) until the status that decides has come.
  bool capturing(std::size_t index, std::int64_t tick) {
    const std::uint64_t frame_ns = static_cast<std::uint64_t>(tick * tick_ns_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!policy_.decisionSettled(frame_ns) && ros::ok() && std::chrono::steady_clock::now() < deadline)
      status_queue_.callAvailable(ros::WallDuration(0.01));
    if (!policy_.decisionSettled(frame_ns) && status_sub_.getNumPublishers() > 0)
      ROS_WARN_THROTTLE(5.0, "renderer: no mission/status near %.3f s; not capturing", std::max(0.0, frame_ns * 1e-9 - 0.1));
    return policy_.captures(index, frame_ns);
  }

  // The frame is handed to the writer's background thread (PNG encoding does not hold up the
  // lockstep); a failed write is reported by a later call, hence the throttled error here.
  void writeDataset(const CameraConfig& c, const ros::Time& stamp, const Eigen::Isometry3d& world_T_optical,
                    RenderedFrame&& frame) {
    try {
      const std::uint32_t fruit = RenderRequest::maskOf(PartType::kFruit);
      // A full-detail frame is the visibility's "everything" pass: only the fruit-only pass is extra.
      const std::vector<PartVisibility> vis =
          c.full_detail ? computeVisibility(&renderer_, c.intrinsics, world_T_optical, fruit, frame)
                        : computeVisibility(&renderer_, c.intrinsics, world_T_optical, fruit);
      std::unordered_map<PartId, double> fractions;
      for (const auto& v : vis) fractions[v.part_id] = v.visible_fraction;
      // Fruits annotated: what the writer annotates, fruit parts with enough pixels in the frame.
      // Counted per run of equal ids, so the part's type is looked up once per run, not per pixel.
      std::unordered_map<PartId, int> fruit_px;
      const std::vector<PartId>& ids = frame.instance;
      for (std::size_t i = 0, run = 0; i < ids.size(); i += run) {
        for (run = 1; i + run < ids.size() && ids[i + run] == ids[i];) ++run;
        if (ids[i] != kNoPart && scene_->part(ids[i]).type == PartType::kFruit) fruit_px[ids[i]] += static_cast<int>(run);
      }
      dataset_->addFrame(c.intrinsics.name, static_cast<std::int64_t>(stamp.toNSec()), c.intrinsics, world_T_optical,
                         std::move(frame), std::move(fractions));
      for (const auto& [id, px] : fruit_px) {
        if (px >= DatasetWriterParams().min_visible_px) fruits_imaged_.insert(id);
      }
      std_msgs::UInt32 count;
      count.data = static_cast<std::uint32_t>(fruits_imaged_.size());
      fruits_pub_.publish(count);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "renderer: dataset: %s", e.what());
    }
  }

  bool onVisibility(agri_fly::FruitVisibility::Request& req, agri_fly::FruitVisibility::Response& res) {
    const CameraConfig* c = s_.config.find(req.camera);
    res.header.frame_id = s_.world_frame;
    if (!c) {
      res.success = false;
      res.message = "unknown camera '" + req.camera + "' (configured: " + cameraNames(s_.config) + ")";
      return true;
    }
    Eigen::Isometry3d world_T_optical;
    if (req.use_pose) {
      world_T_optical = Eigen::Isometry3d::Identity();
      world_T_optical.linear() = ros_conversions::fromQuaternion(req.pose.orientation).normalized().toRotationMatrix();
      world_T_optical.translation() = ros_conversions::fromPoint(req.pose.position);
      res.header.stamp = latest_stamp_ ? *latest_stamp_ : ros::Time();
    } else {
      if (!latest_stamp_) {
        res.success = false;
        res.message = "no ground-truth pose rendered yet; pass use_pose = true";
        return true;
      }
      world_T_optical = *latest_world_T_base_ * c->baseToOptical();
      res.header.stamp = *latest_stamp_;
    }
    if (!world_T_optical.matrix().allFinite()) {
      res.success = false;
      res.message = "pose is not finite";
      return true;
    }
    if (canopy_ && req.raycast_samples > 0) {
      res.success = false;
      res.message = "raycast_samples needs still air: the ray caster holds the plants at rest, the images do not";
      return true;
    }
    try {
      // In a wind: every plant as it is at the stamp the answer carries (the last frame's).
      const double t_s = res.header.stamp.toSec();
      if (canopy_) setSwayMotion(canopy_->sway(), t_s, &renderer_, &sway_scratch_);
      for (FruitInView f : visibleFruits(&renderer_, *scene_, c->intrinsics, world_T_optical, req.include_occluded,
                                         std::max(0, req.raycast_samples))) {
        if (canopy_) {
          f.position_m = canopy_->partAt(f.visibility.part_id, t_s).position_m;
          f.distance_m = (f.position_m.cast<double>() - world_T_optical.translation()).norm();
        }
        agri_fly::VisibleFruit m;
        m.part_id = f.visibility.part_id;
        m.plant_id = f.plant_id;
        m.visible_pixels = static_cast<std::uint32_t>(f.visibility.visible_px);
        m.unoccluded_pixels = static_cast<std::uint32_t>(f.visibility.unoccluded_px);
        m.visible_fraction = static_cast<float>(f.visibility.visible_fraction);
        m.raycast_visible_fraction = static_cast<float>(f.raycast_visible_fraction);
        m.bbox.x_offset = static_cast<std::uint32_t>(f.visibility.bbox_min_u);
        m.bbox.y_offset = static_cast<std::uint32_t>(f.visibility.bbox_min_v);
        m.bbox.width = static_cast<std::uint32_t>(f.visibility.bbox_max_u - f.visibility.bbox_min_u + 1);
        m.bbox.height = static_cast<std::uint32_t>(f.visibility.bbox_max_v - f.visibility.bbox_min_v + 1);
        m.distance_m = static_cast<float>(f.distance_m);
        m.mean_depth_m = static_cast<float>(f.visibility.mean_depth_m);
        m.radius_m = static_cast<float>(f.radius_m);
        m.position = ros_conversions::toPoint(f.position_m.cast<double>());
        res.fruits.push_back(m);
      }
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      return true;
    }
    res.success = true;
    return true;
  }

 public:
  /// Writes what the dataset writer still holds and merges annotations.json, then publishes
  /// dataset/closed (frames written). Idempotent; a failure is logged.
  void closeDataset() {
    if (!dataset_ || dataset_closed_) return;
    dataset_closed_ = true;
    policy_.closeDataset();
    final_status_timer_.stop();
    try {
      dataset_->close();
      ROS_INFO("renderer: dataset complete: %zu frames in %s", dataset_->frameCount(), s_.dataset_dir.c_str());
    } catch (const std::exception& e) {
      ROS_ERROR("renderer: dataset: %s", e.what());
    }
    std_msgs::UInt32 frames;
    frames.data = static_cast<std::uint32_t>(dataset_->frameCount());
    dataset_closed_pub_.publish(frames);
  }

 private:
  ros::NodeHandle nh_;
  NodeSettings s_;
  CapturePolicy policy_;
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<SceneInWind> canopy_;               // null in still air
  std::unique_ptr<SwayMotionForViews> sway_views_;     // the canopy's state for each tick's views
  std::vector<Eigen::Isometry3f> sway_scratch_;        // the service's full update
  TickClock clock_;
  std::int64_t tick_ns_;
  OsmesaRenderer renderer_;
  image_transport::ImageTransport it_;
  std::vector<CameraTopics> topics_;
  std::vector<AutoExposure> exposure_;  ///< per camera: the exposure its next colour frame takes
  std::vector<double> rates_;
  std::unique_ptr<DatasetWriter> dataset_;
  bool dataset_closed_ = false;
  ros::WallTimer final_status_timer_;
  ros::Publisher ack_pub_, fruits_pub_, dataset_closed_pub_;
  ros::CallbackQueue status_queue_;
  ros::Subscriber status_sub_;
  std::unordered_set<PartId> fruits_imaged_;  // distinct fruits annotated so far
  ros::Subscriber odom_sub_;
  ros::ServiceServer visibility_srv_;
  ros::WallTimer ready_timer_;
  Pose last_;
  std::optional<Eigen::Isometry3d> latest_world_T_base_;
  std::optional<ros::Time> latest_stamp_;
};

}  // namespace
}  // namespace agri_fly

int main(int argc, char** argv) {
  ros::init(argc, argv, "renderer");
  // roslaunch escalates to SIGTERM when a node outlives its SIGINT timeout: shut down the same
  // way (the dataset is closed below) instead of dying on the default action.
  std::signal(SIGTERM, [](int) { ros::requestShutdown(); });
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<agri_fly::RendererNode> node;
  try {
    agri_fly::NodeSettings settings = agri_fly::loadSettings(pnh);
    std::optional<std::uint64_t> seed;
    if (settings.scene_seed >= 0) seed = static_cast<std::uint64_t>(settings.scene_seed);
    std::unique_ptr<agri_fly::Scene> scene = agri_fly::loadSceneLogged(pnh, "renderer", settings.scene, seed);
    node = std::make_unique<agri_fly::RendererNode>(nh, std::move(settings), std::move(scene));
  } catch (const agri_fly::ConfigError& e) {
    ROS_FATAL("renderer: %s", e.what());
    return agri_fly::startupFailure();
  } catch (const std::exception& e) {
    ROS_FATAL("renderer: %s", e.what());
    return agri_fly::startupFailure();
  }
  ros::spin();
  node->closeDataset();
  return 0;
}
