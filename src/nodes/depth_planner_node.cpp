// depth_planner: the pyramid planner (planning/depth_pyramid_planner.h) on the depth camera.
// One plan per depth frame, matched by exact stamp with the odometry of that tick (never "latest"),
// published with header.stamp = the frame's stamp so the lockstep simulator can wait for it. Once
// a goal exists every frame gets exactly one trajectory (the braking fallback when nothing is
// collision-free or the input is unusable); before that, only an empty diagnostics message.
#include <agri_fly/LockstepAck.h>
#include <agri_fly/PlannerDiagnostics.h>
#include <agri_fly/Trajectory.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_loader.hpp>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <memory>

#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/random.h"
#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/planning/depth_pyramid_planner.h"
#include "agri_fly/planning/planner_config.h"
#include "agri_fly/planning/replanner.h"
#include "agri_fly/visualization/planner_markers.h"
#include "lockstep_ready.h"
#include "marker_msgs.h"
#include "agri_fly/mission/mission_spec.h"
#include "ros_conversions.h"
#include "startup_failure.h"

namespace agri_fly {
namespace {

struct NodeSettings {
  std::uint64_t seed = 1;
  double wall_clock_cap_s = 0.0;
  std::string planner_class;  ///< "" = the built-in Replanner; else a pluginlib class of base agri_fly::Planner
  std::string world_frame = "world", base_frame = "base_link", camera_frame = "camera_depth_optical_frame";
  std::vector<double> camera_extrinsic = {0.1, 0, 0, 0.5, -0.5, 0.5, -0.5};
  double tf_timeout_s = 2.0;
  int marker_trajectory_samples = 30;
};

NodeSettings loadSettings(const YamlReader& r) {
  NodeSettings s;
  s.seed = static_cast<std::uint64_t>(r.getInt("seed", 1));
  s.wall_clock_cap_s = r.getDouble("wall_clock_cap_s", s.wall_clock_cap_s);
  if (!(s.wall_clock_cap_s >= 0)) r.fail("wall_clock_cap_s", "must be >= 0 (0 = off)");
  s.planner_class = r.getString("planner_class", s.planner_class);
  s.world_frame = r.getString("world_frame", s.world_frame);
  s.base_frame = r.getString("base_frame", s.base_frame);
  s.camera_frame = r.getString("camera_frame", s.camera_frame);
  if (r.has("camera_extrinsic")) {
    s.camera_extrinsic = r.getDoubleList("camera_extrinsic");
    if (s.camera_extrinsic.size() != 7) r.fail("camera_extrinsic", "expected [x, y, z, qw, qx, qy, qz]");
    const double n = std::sqrt(s.camera_extrinsic[3] * s.camera_extrinsic[3] + s.camera_extrinsic[4] * s.camera_extrinsic[4] +
                               s.camera_extrinsic[5] * s.camera_extrinsic[5] + s.camera_extrinsic[6] * s.camera_extrinsic[6]);
    if (!(n > 1e-6)) r.fail("camera_extrinsic", "quaternion has zero norm");
  }
  s.tf_timeout_s = r.getDouble("tf_timeout_s", s.tf_timeout_s);
  s.marker_trajectory_samples = r.getInt("marker_trajectory_samples", s.marker_trajectory_samples);
  if (s.marker_trajectory_samples < 2) r.fail("marker_trajectory_samples", "must be >= 2");
  return s;
}

class DepthPlannerNode {
 public:
  DepthPlannerNode(ros::NodeHandle nh, Planner& planner, const NodeSettings& settings)
      : name_(nodeBaseName()), ready_(nh, name_), planner_(planner), settings_(settings) {
    const auto hints = ros::TransportHints().tcpNoDelay();
    trajectory_pub_ = nh.advertise<agri_fly::Trajectory>("trajectory", 10);
    diagnostics_pub_ = nh.advertise<agri_fly::PlannerDiagnostics>("planner/diagnostics", 10);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("planner/markers", 2);
    depth_sub_ = nh.subscribe("camera/depth/image", 10, &DepthPlannerNode::onDepth, this, hints);
    info_sub_ = nh.subscribe("camera/depth/camera_info", 10, &DepthPlannerNode::onCameraInfo, this, hints);
    odometry_sub_ = nh.subscribe("odometry", 200, &DepthPlannerNode::onOdometry, this, hints);
    goal_sub_ = nh.subscribe("mission/goal", 10, &DepthPlannerNode::onGoal, this, hints);
    ack_pub_ = nh.advertise<agri_fly::LockstepAck>("lockstep/ack", 10);
  }

 private:
  // The node's name (e.g. "depth_planner"): the source of its trajectories and lockstep acks, which
  // the launch's lockstep requirements name (`$(arg planner)`, `$(arg planner)/goal`).
  static std::string nodeBaseName() {
    const std::string full = ros::this_node::getName();
    return full.substr(full.find_last_of('/') + 1);
  }

  std::string name_;
  LockstepReadyAnnouncer ready_;  // the simulator's start gate waits for name_
  void onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& msg) {
    intrinsics_.fx_px = msg->K[0];
    intrinsics_.cx_px = msg->K[2];
    intrinsics_.fy_px = msg->K[4];
    intrinsics_.cy_px = msg->K[5];
    intrinsics_.width_px = static_cast<int>(msg->width);
    intrinsics_.height_px = static_cast<int>(msg->height);
    has_info_ = true;
  }

  // A goal with a non-finite position clears the goal (the planner then answers frames with empty
  // trajectories: "no change"). The planner applies it from stamp + goal latency on.
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    if (!msg->header.frame_id.empty() && msg->header.frame_id != settings_.world_frame)
      ROS_WARN_THROTTLE(10, "%s: goal in frame '%s', treated as '%s'", name_.c_str(), msg->header.frame_id.c_str(),
                        settings_.world_frame.c_str());
    const Eigen::Vector3d goal = ros_conversions::fromPoint(msg->pose.position);
    planner_.addGoal(msg->header.stamp.toNSec(), goal.allFinite() ? std::optional<Eigen::Vector3d>(goal) : std::nullopt);
    agri_fly::LockstepAck ack;
    ack.header.stamp = msg->header.stamp;
    ack.source = name_ + "/goal";
    ack_pub_.publish(ack);
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    ready_.stop();
    const std::uint64_t stamp = msg->header.stamp.toNSec();
    odometry_[stamp] = msg;
    // Keep about two seconds of 500 Hz odometry; frames never wait longer than that.
    while (odometry_.size() > 1000) odometry_.erase(odometry_.begin());
    tryPlan(stamp);
  }

  void onDepth(const sensor_msgs::Image::ConstPtr& msg) {
    const std::uint64_t stamp = msg->header.stamp.toNSec();
    if (has_processed_ && stamp <= last_processed_) {
      // The simulator re-sends a frame whose answer it has not seen: answer it again.
      if (stamp == last_processed_ && has_last_trajectory_msg_) trajectory_pub_.publish(last_trajectory_msg_);
      return;
    }
    depth_[stamp] = msg;
    while (depth_.size() > 30) depth_.erase(depth_.begin());
    tryPlan(stamp);
  }

  void tryPlan(std::uint64_t stamp) {
    auto d = depth_.find(stamp);
    if (d == depth_.end()) return;
    auto o = odometry_.find(stamp);
    if (o == odometry_.end()) {
      if (planner_.hasGoal(stamp)) return;  // its odometry will come (lockstep contract)
      answerWithoutGoal(d->second->header);  // nothing to plan: no estimate needed
    } else {
      plan(*d->second, *o->second);
    }
    has_processed_ = true;
    last_processed_ = stamp;
    depth_.erase(depth_.begin(), depth_.upper_bound(stamp));
    odometry_.erase(odometry_.begin(), odometry_.upper_bound(stamp));
  }

  // No goal: the frame is answered with an empty trajectory ("no change"; the simulator waits for
  // an answer to every frame in lockstep) and an empty diagnostics message.
  void answerWithoutGoal(const std_msgs::Header& frame_header) {
    agri_fly::Trajectory none;
    none.header = frame_header;
    none.header.frame_id = settings_.world_frame;
    none.source = name_;
    last_trajectory_msg_ = none;
    has_last_trajectory_msg_ = true;
    trajectory_pub_.publish(none);
    agri_fly::PlannerDiagnostics diag;
    diag.header.stamp = frame_header.stamp;
    diag.header.frame_id = settings_.world_frame;
    diagnostics_pub_.publish(diag);
  }

  // Depth image -> float metres. Returns "" or why it cannot be used.
  std::string convertDepth(const sensor_msgs::Image& img) {
    namespace enc = sensor_msgs::image_encodings;
    if (img.width == 0 || img.height == 0 || img.data.empty()) return "depth image is empty";
    const std::size_t w = img.width, h = img.height;
    depth_m_.resize(w * h);
    if (img.encoding == enc::TYPE_32FC1) {
      if (img.step < w * 4 || img.data.size() < img.step * h) return "depth image 32FC1 data shorter than step x height";
      for (std::size_t v = 0; v < h; ++v) std::memcpy(&depth_m_[v * w], &img.data[v * img.step], w * 4);
    } else if (img.encoding == enc::TYPE_16UC1 || img.encoding == enc::MONO16) {
      if (img.step < w * 2 || img.data.size() < img.step * h) return "depth image 16UC1 data shorter than step x height";
      for (std::size_t v = 0; v < h; ++v)
        for (std::size_t u = 0; u < w; ++u) {
          std::uint16_t mm;
          std::memcpy(&mm, &img.data[v * img.step + 2 * u], 2);
          depth_m_[v * w + u] = mm == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.001f * mm;
        }
    } else {
      return "unsupported depth encoding '" + img.encoding + "' (expected 32FC1 metres or 16UC1 millimetres)";
    }
    return "";
  }

  void plan(const sensor_msgs::Image& img, const nav_msgs::Odometry& odom) {
    const auto wall_start = std::chrono::steady_clock::now();
    const ros::Time stamp = img.header.stamp;
    ReplannerFrame frame;
    frame.stamp_ns = stamp.toNSec();
    frame.body = ros_conversions::fromOdometry(odom);
    frame.input_problem = convertDepth(img);
    if (frame.input_problem.empty() && !has_info_) frame.input_problem = "no camera_info received on camera/depth/camera_info";
    if (frame.input_problem.empty()) {
      frame.depth.data = depth_m_.data();
      frame.depth.width = static_cast<int>(img.width);
      frame.depth.height = static_cast<int>(img.height);
    }
    frame.intrinsics = intrinsics_;
    if (settings_.wall_clock_cap_s > 0) {
      const auto deadline = wall_start + std::chrono::duration<double>(settings_.wall_clock_cap_s);
      frame.stop = [deadline] { return std::chrono::steady_clock::now() >= deadline; };
    }
    const ReplannerOutput out = planner_.plan(frame);

    if (!out.has_goal) {
      answerWithoutGoal(img.header);
      return;
    }
    agri_fly::PlannerDiagnostics diag;
    diag.header.stamp = stamp;
    diag.header.frame_id = settings_.world_frame;
    if (out.fallback) {
      // Expected under a canopy now and then; the mission counts them and the report says why.
      ++fallbacks_;
      ROS_DEBUG("%s: %s at %.3f s: %s", name_.c_str(), out.behaviour.c_str(), stamp.toSec(), out.reason.c_str());
    }
    last_trajectory_msg_ = ros_conversions::toTrajectoryMsg(out.trajectory, stamp, settings_.world_frame, name_, out.fallback);
    has_last_trajectory_msg_ = true;
    trajectory_pub_.publish(last_trajectory_msg_);

    const PlanStatistics& st = out.plan.stats;
    diag.has_goal = true;
    diag.planned = true;
    diag.is_fallback = out.fallback;
    diag.fallback_reason = out.reason;
    diag.behaviour = out.behaviour;
    diag.started_from_odometry = out.started_from_odometry;
    diag.candidates = st.candidates;
    diag.rejected_cost = st.rejected_cost;
    diag.rejected_input = st.rejected_input;
    diag.rejected_speed = st.rejected_speed;
    diag.collision_checked = st.collision_checked;
    diag.rejected_collision = st.rejected_collision;
    diag.improved = st.improved;
    diag.pyramids = st.pyramids;
    diag.valid_pixels = st.valid_pixels;
    diag.chosen_cost = out.plan.cost;
    diag.compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    diagnostics_pub_.publish(diag);

    if (marker_pub_.getNumSubscribers() > 0) publishMarkers(stamp, out.world_from_camera, out.start, out.plan);
  }

  void publishMarkers(const ros::Time& stamp, const Eigen::Isometry3d& world_from_camera, const PlannerStartState& start,
                      const PlanResult& result) {
    PlannerMarkerInputs in;
    in.world_from_camera = world_from_camera;
    in.intrinsics = intrinsics_;
    if (const DepthPyramidPlanner* depth_planner = planner_.depthPlanner()) {
      in.pyramids = depth_planner->pyramids();
      in.candidates = depth_planner->recordedCandidates();
    }
    in.start_m = start.position_m;
    in.trajectory = &result.trajectory;
    in.fallback = result.fallback;
    in.trajectory_samples = settings_.marker_trajectory_samples;
    std_msgs::Header header;
    header.stamp = stamp;
    header.frame_id = settings_.world_frame;
    marker_pub_.publish(ros_conversions::toMarkerArray(plannerMarkers(in), header));
  }

  Planner& planner_;
  NodeSettings settings_;
  PinholeIntrinsics intrinsics_;
  bool has_info_ = false;
  int fallbacks_ = 0;
  ros::Publisher ack_pub_;
  std::map<std::uint64_t, sensor_msgs::Image::ConstPtr> depth_;
  std::map<std::uint64_t, nav_msgs::Odometry::ConstPtr> odometry_;
  bool has_processed_ = false;
  std::uint64_t last_processed_ = 0;
  std::vector<float> depth_m_;
  agri_fly::Trajectory last_trajectory_msg_;
  bool has_last_trajectory_msg_ = false;
  ros::Publisher trajectory_pub_, diagnostics_pub_, marker_pub_;
  ros::Subscriber depth_sub_, info_sub_, odometry_sub_, goal_sub_;
};

// The camera extrinsic from tf (static, from the URDF), polled on the wall clock so a paused
// simulated clock cannot hang start-up; else the camera_extrinsic fallback.
Eigen::Isometry3d cameraExtrinsic(const NodeSettings& s) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(s.tf_timeout_s);
  while (ros::ok() && ros::WallTime::now() < give_up) {
    try {
      const geometry_msgs::TransformStamped t = buffer.lookupTransform(s.base_frame, s.camera_frame, ros::Time(0));
      ROS_INFO("depth_planner: camera extrinsic %s -> %s from tf", s.base_frame.c_str(), s.camera_frame.c_str());
      return tf2::transformToEigen(t);
    } catch (const tf2::TransformException&) {
      ros::WallDuration(0.05).sleep();
    }
  }
  const std::vector<double>& e = s.camera_extrinsic;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(e[3], e[4], e[5], e[6]).normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(e[0], e[1], e[2]);
  ROS_WARN("depth_planner: no tf %s -> %s within %.1f s; using camera_extrinsic [%.3f %.3f %.3f | %.3f %.3f %.3f %.3f]",
           s.base_frame.c_str(), s.camera_frame.c_str(), s.tf_timeout_s, e[0], e[1], e[2], e[3], e[4], e[5], e[6]);
  return out;
}

}  // namespace
}  // namespace agri_fly

int main(int argc, char** argv) {
  ros::init(argc, argv, "depth_planner");
  ros::NodeHandle nh, pnh("~");
  const std::string me = ros::this_node::getName();
  std::string config;
  if (!pnh.getParam("config", config)) {
    ROS_FATAL("%s: private parameter ~config (path to config/planner.yaml) is not set", me.c_str());
    return agri_fly::startupFailure();
  }
  agri_fly::DepthPyramidPlannerParams params;
  agri_fly::ReplannerParams replanner;
  agri_fly::NodeSettings settings;
  try {
    const agri_fly::YamlReader file = agri_fly::YamlReader::fromFile(config);
    agri_fly::checkPlannerConfigFile(file);
    params = agri_fly::loadDepthPyramidPlannerParams(file.child("planner"));
    if (file.has("node")) {
      settings = agri_fly::loadSettings(file.child("node"));
      replanner = agri_fly::loadReplannerParams(file.child("node"));
    }
    // The latencies are the timing contract's; a planner file that gives them must agree.
    const agri_fly::TimingContract timing = agri_fly::ros_conversions::loadTimingContractParam();
    replanner.plan_latency_s = timing.agreed("plan_latency_s", file, "node.plan_latency_s");
    replanner.goal_latency_s = timing.agreed("goal_latency_s", file, "node.goal_latency_s");
    double latency_override = 0.0;
    if (pnh.getParam("plan_latency_s", latency_override))
      timing.require("plan_latency_s", latency_override, "ROS parameter server", pnh.resolveName("plan_latency_s"));
  } catch (const agri_fly::ConfigError& e) {
    ROS_FATAL("%s: %s", me.c_str(), e.what());
    return agri_fly::startupFailure();
  }
  // Per-launch overrides of the seed and frames, so a mission file can set them.
  int seed = static_cast<int>(settings.seed);
  if (pnh.getParam("seed", seed)) settings.seed = static_cast<std::uint64_t>(seed);
  pnh.param("base_frame", settings.base_frame, settings.base_frame);
  pnh.param("camera_frame", settings.camera_frame, settings.camera_frame);
  pnh.param("planner_class", settings.planner_class, settings.planner_class);
  // The mission launches size the planning sphere to the airframe they fly (collision radius x margin).
  if (pnh.getParam("vehicle_radius_m", params.vehicle_radius_m) && !(params.vehicle_radius_m > 0.0)) {
    ROS_FATAL("%s: ~vehicle_radius_m: must be positive, got %g", me.c_str(), params.vehicle_radius_m);
    return agri_fly::startupFailure();
  }
  // A planner launch (launch/planners/depth_planner_in_view.launch) may switch the rule on.
  pnh.getParam("near_field_sphere_in_fov", params.near_field_sphere_in_fov);
  std::vector<double> extrinsic;
  if (pnh.getParam("camera_extrinsic", extrinsic)) {
    if (extrinsic.size() != 7) {
      ROS_FATAL("%s: ~camera_extrinsic: expected [x, y, z, qw, qx, qy, qz], got %zu values", me.c_str(), extrinsic.size());
      return agri_fly::startupFailure();
    }
    settings.camera_extrinsic = extrinsic;
  }
  const Eigen::Isometry3d base_from_camera = agri_fly::cameraExtrinsic(settings);
  // The planner: the built-in one, or a user's C++ class through pluginlib.
  pluginlib::ClassLoader<agri_fly::Planner> loader("agri_fly", "agri_fly::Planner");
  boost::shared_ptr<agri_fly::Planner> planner;
  try {
    if (settings.planner_class.empty()) planner = boost::make_shared<agri_fly::Replanner>();
    else planner = loader.createInstance(settings.planner_class);
    planner->configure(params, replanner, base_from_camera, settings.seed);
  } catch (const pluginlib::PluginlibException& e) {
    ROS_FATAL("%s: %s: planner_class: cannot load '%s': %s", me.c_str(), config.c_str(), settings.planner_class.c_str(),
              e.what());
    return agri_fly::startupFailure();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s: %s", me.c_str(), config.c_str(), e.what());
    return agri_fly::startupFailure();
  }
  std::string mission_path;
  if (pnh.getParam("mission", mission_path) && !mission_path.empty()) {
    try {
      planner->setMission(agri_fly::loadMissionFile(mission_path));
    } catch (const std::exception& e) {
      ROS_FATAL("%s: %s", me.c_str(), e.what());
      return agri_fly::startupFailure();
    }
  }
  agri_fly::DepthPlannerNode node(nh, *planner, settings);
  ROS_INFO("%s: %s, budget %d candidates, radius %.3f m, latency %.3f s, seed %llu", me.c_str(),
           settings.planner_class.empty() ? "built-in replanner" : settings.planner_class.c_str(), params.max_candidates,
           params.vehicle_radius_m, replanner.plan_latency_s, static_cast<unsigned long long>(settings.seed));
  ros::spin();
  return 0;
}
