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
#include "lockstep_ready.h"
#include "agri_fly/mission/mission_spec.h"
#include "ros_conversions.h"
#include "startup_failure.h"

namespace agri_fly {
namespace {

struct NodeSettings {
  std::uint64_t seed = 1;
  double plan_latency_s = 0.02;
  /// A goal stamped t applies to depth frames stamped >= t + goal_latency_s. In lockstep the
  /// simulator waits for this node's acknowledgement of each goal before that time, so which frame
  /// first uses a goal never depends on message timing.
  double goal_latency_s = 0.05;
  double divergence_threshold_m = 0.5;
  double wall_clock_cap_s = 0.0;
  std::string world_frame = "world", base_frame = "base_link", camera_frame = "camera_depth_optical_frame";
  std::vector<double> camera_extrinsic = {0.1, 0, 0, 0.5, -0.5, 0.5, -0.5};
  double tf_timeout_s = 2.0;
  int marker_trajectory_samples = 30;
  bool yaw_toward_goal = true;      ///< yaw_mode "goal": turn the camera toward the goal; "keep": no yaw
  double max_yaw_rate_radps = 1.0;  ///< peak yaw rate of one plan's yaw quintic [rad/s]
  double yaw_goal_min_distance_m = 0.5;  ///< nearer (horizontally) than this: keep the yaw [m]
};

NodeSettings loadSettings(const YamlReader& r) {
  NodeSettings s;
  s.seed = static_cast<std::uint64_t>(r.getInt("seed", 1));
  s.plan_latency_s = r.getDouble("plan_latency_s", s.plan_latency_s);
  if (!(s.plan_latency_s >= 0)) r.fail("plan_latency_s", "must be >= 0");
  s.goal_latency_s = r.getDouble("goal_latency_s", s.goal_latency_s);
  if (!(s.goal_latency_s >= 0)) r.fail("goal_latency_s", "must be >= 0");
  s.divergence_threshold_m = r.getDouble("divergence_threshold_m", s.divergence_threshold_m);
  if (!(s.divergence_threshold_m > 0)) r.fail("divergence_threshold_m", "must be > 0");
  s.wall_clock_cap_s = r.getDouble("wall_clock_cap_s", s.wall_clock_cap_s);
  if (!(s.wall_clock_cap_s >= 0)) r.fail("wall_clock_cap_s", "must be >= 0 (0 = off)");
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
  const std::string yaw_mode = r.getString("yaw_mode", "goal");
  if (yaw_mode != "goal" && yaw_mode != "keep") r.fail("yaw_mode", "expected 'goal' or 'keep', got '" + yaw_mode + "'");
  s.yaw_toward_goal = yaw_mode == "goal";
  s.max_yaw_rate_radps = r.getDouble("max_yaw_rate_radps", s.max_yaw_rate_radps);
  if (!(s.max_yaw_rate_radps > 0)) r.fail("max_yaw_rate_radps", "must be > 0");
  s.yaw_goal_min_distance_m = r.getDouble("yaw_goal_min_distance_m", s.yaw_goal_min_distance_m);
  return s;
}

class DepthPlannerNode {
 public:
  /// The mission the goals come from: its speeds bound the plans (a waypoint's own `speed`, else
  /// the mission's max_speed_mps), per camera axis. Read from the same file as the mission
  /// manager's, so the bound is known before any goal and the flight stays deterministic.
  void setMission(const MissionSpec& mission) {
    mission_ = mission;
    planner_.setMaxSpeedPerAxis(mission.max_speed_mps);
  }

  DepthPlannerNode(ros::NodeHandle nh, const DepthPyramidPlannerParams& params, const NodeSettings& settings,
                   const Eigen::Isometry3d& base_from_camera)
      : name_(nodeBaseName()), ready_(nh, name_), planner_(params), settings_(settings), base_from_camera_(base_from_camera) {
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
    intrinsics_.fx = msg->K[0];
    intrinsics_.cx = msg->K[2];
    intrinsics_.fy = msg->K[4];
    intrinsics_.cy = msg->K[5];
    intrinsics_.width = static_cast<int>(msg->width);
    intrinsics_.height = static_cast<int>(msg->height);
    has_info_ = true;
  }

  // A goal with a non-finite position clears the goal (the planner then answers frames with empty
  // trajectories: "no change").
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    if (!msg->header.frame_id.empty() && msg->header.frame_id != settings_.world_frame)
      ROS_WARN_THROTTLE(10, "depth_planner: goal in frame '%s', treated as '%s'", msg->header.frame_id.c_str(),
                        settings_.world_frame.c_str());
    const Eigen::Vector3d goal = ros_conversions::fromPoint(msg->pose.position);
    const std::uint64_t effective =
        msg->header.stamp.toNSec() + static_cast<std::uint64_t>(std::llround(settings_.goal_latency_s * 1e9));
    goals_[effective] = goal.allFinite() ? std::optional<Eigen::Vector3d>(goal) : std::nullopt;
    agri_fly::LockstepAck ack;
    ack.header.stamp = msg->header.stamp;
    ack.source = name_ + "/goal";
    ack_pub_.publish(ack);
  }

  void applyMissionSpeed() {
    if (!mission_) return;
    double speed = mission_->max_speed_mps;
    for (const MissionWaypoint& w : mission_->waypoints) {
      if ((w.position_m - goal_).norm() < 1e-6 && w.speed_mps > 0.0) speed = std::min(w.speed_mps, speed);
    }
    planner_.setMaxSpeedPerAxis(speed);
  }

  // The goal in force for a frame: the newest one whose effective time is not after the frame.
  void selectGoal(std::uint64_t frame_stamp) {
    auto it = goals_.upper_bound(frame_stamp);
    if (it == goals_.begin()) return;  // nothing in force yet: keep the current goal state
    --it;
    has_goal_ = it->second.has_value();
    if (has_goal_) {
      goal_ = *it->second;
      applyMissionSpeed();
    }
    goals_.erase(goals_.begin(), it);
    goals_.erase(goals_.begin());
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
    selectGoal(stamp);
    if (!has_goal_) {
      // No goal: answer the frame with an empty trajectory ("no change"; the simulator waits for
      // an answer to every frame in lockstep) and an empty diagnostics message.
      agri_fly::Trajectory none;
      none.header = d->second->header;
      none.header.frame_id = settings_.world_frame;
      none.source = name_;
      trajectory_pub_.publish(none);
      agri_fly::PlannerDiagnostics diag;
      diag.header = d->second->header;
      diagnostics_pub_.publish(diag);
      markProcessed(stamp);
      return;
    }
    auto o = odometry_.find(stamp);
    if (o == odometry_.end()) return;  // its odometry will come (lockstep contract)
    plan(*d->second, *o->second);
    markProcessed(stamp);
  }

  void markProcessed(std::uint64_t stamp) {
    has_processed_ = true;
    last_processed_ = stamp;
    depth_.erase(depth_.begin(), depth_.upper_bound(stamp));
    odometry_.erase(odometry_.begin(), odometry_.upper_bound(stamp));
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
    const double start_time = stamp.toSec() + settings_.plan_latency_s;
    const RigidBodyState body = ros_conversions::fromOdometry(odom);

    // Start from our own reference (continuity), unless there is none or it left the vehicle.
    PlannerStartState start_world;
    bool from_odometry = true;
    if (!previous_.empty()) {
      const TrajectoryPoint ref = previous_.evaluate(start_time);
      const Eigen::Vector3d predicted = body.position_m + body.velocity_mps * settings_.plan_latency_s;
      if ((ref.position_m - predicted).norm() <= settings_.divergence_threshold_m) {
        start_world.position_m = ref.position_m;
        start_world.velocity_mps = ref.velocity_mps;
        start_world.acceleration_mps2 = ref.acceleration_mps2;
        from_odometry = false;
      }
    }
    if (from_odometry) {
      start_world.position_m = body.position_m + body.velocity_mps * settings_.plan_latency_s;
      start_world.velocity_mps = body.velocity_mps;
      start_world.acceleration_mps2.setZero();
    }

    // The planning frame: the camera at the depth frame's pose.
    Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
    world_from_body.linear() = body.attitude.toRotationMatrix();
    world_from_body.translation() = body.position_m;
    const Eigen::Isometry3d world_from_camera = world_from_body * base_from_camera_;
    const Eigen::Matrix3d Rwc = world_from_camera.linear();
    const Eigen::Vector3d twc = world_from_camera.translation();
    PlannerStartState start;
    start.position_m = Rwc.transpose() * (start_world.position_m - twc);
    start.velocity_mps = Rwc.transpose() * start_world.velocity_mps;
    start.acceleration_mps2 = Rwc.transpose() * start_world.acceleration_mps2;
    const Eigen::Vector3d gravity = Rwc.transpose() * Eigen::Vector3d(0, 0, -kGravity);
    const Eigen::Vector3d goal = Rwc.transpose() * (goal_ - twc);

    std::string input_problem = convertDepth(img);
    if (input_problem.empty() && !has_info_) input_problem = "no camera_info received on camera/depth/camera_info";
    DepthImageView view;
    if (input_problem.empty()) {
      view.data = depth_m_.data();
      view.width = static_cast<int>(img.width);
      view.height = static_cast<int>(img.height);
    }
    std::function<bool()> stop;
    if (settings_.wall_clock_cap_s > 0) {
      const auto deadline = wall_start + std::chrono::duration<double>(settings_.wall_clock_cap_s);
      stop = [deadline] { return std::chrono::steady_clock::now() >= deadline; };
    }
    // An unusable image still goes through plan(), which answers with the braking fallback.
    PlanResult result = planner_.plan(view, intrinsics_, start, gravity, goal,
                                      Random::deriveSeed(settings_.seed, stamp.toNSec()), nullptr, stop);
    if (!input_problem.empty()) result.fallback_reason = input_problem;
    if (result.fallback)
      ROS_WARN_THROTTLE(2, "depth_planner: braking fallback at %.3f s: %s", stamp.toSec(), result.fallback_reason.c_str());

    PolynomialSegment segment = transformedSegment(result.trajectory, Rwc, twc);
    if (settings_.yaw_toward_goal) segment.yaw_coefficients = yawTowardGoal(body, from_odometry, start_time, start_world, segment.duration_s);
    previous_ = PolynomialTrajectory(start_time, {segment});
    last_trajectory_msg_ =
        ros_conversions::toTrajectoryMsg(previous_, stamp, settings_.world_frame, name_, result.fallback);
    has_last_trajectory_msg_ = true;
    trajectory_pub_.publish(last_trajectory_msg_);

    agri_fly::PlannerDiagnostics diag;
    diag.header.stamp = stamp;
    diag.header.frame_id = settings_.world_frame;
    diag.has_goal = true;
    diag.planned = true;
    diag.is_fallback = result.fallback;
    diag.fallback_reason = result.fallback_reason;
    diag.started_from_odometry = from_odometry;
    diag.candidates = result.stats.candidates;
    diag.rejected_cost = result.stats.rejected_cost;
    diag.rejected_input = result.stats.rejected_input;
    diag.collision_checked = result.stats.collision_checked;
    diag.rejected_collision = result.stats.rejected_collision;
    diag.improved = result.stats.improved;
    diag.pyramids = result.stats.pyramids;
    diag.valid_pixels = result.stats.valid_pixels;
    diag.chosen_cost = result.cost;
    diag.compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    diagnostics_pub_.publish(diag);

    if (marker_pub_.getNumSubscribers() > 0) publishMarkers(stamp, world_from_camera, start, result);
  }

  // A yaw quintic from the current reference yaw (rate continuous) toward the goal's bearing, its
  // turn limited so the peak rate (1.875 turn / T for a rest-ended quintic) stays below the bound.
  std::vector<double> yawTowardGoal(const RigidBodyState& body, bool from_odometry, double start_time,
                                    const PlannerStartState& start_world, double T) const {
    const Eigen::Matrix3d R = body.attitude.toRotationMatrix();
    double yaw0 = std::atan2(R(1, 0), R(0, 0)), rate0 = 0.0;
    if (!from_odometry && !previous_.empty() && !previous_.segments().front().yaw_coefficients.empty()) {
      const TrajectoryPoint ref = previous_.evaluate(start_time);
      yaw0 = ref.yaw_rad;
      rate0 = ref.yaw_rate_radps;
    }
    const Eigen::Vector2d to_goal = (goal_ - start_world.position_m).head<2>();
    double turn = 0.0;
    if (to_goal.norm() > settings_.yaw_goal_min_distance_m) {
      turn = std::remainder(std::atan2(to_goal.y(), to_goal.x()) - yaw0, 2.0 * M_PI);
      const double max_turn = settings_.max_yaw_rate_radps * T / 1.875;
      turn = std::clamp(turn, -max_turn, max_turn);
    }
    return quinticCoefficients(yaw0, rate0, 0.0, yaw0 + turn, 0.0, 0.0, T);
  }

  void publishMarkers(const ros::Time& stamp, const Eigen::Isometry3d& world_from_camera, const PlannerStartState& start,
                      const PlanResult& result) {
    visualization_msgs::MarkerArray array;
    visualization_msgs::Marker pyr;
    pyr.header.stamp = stamp;
    pyr.header.frame_id = settings_.world_frame;
    pyr.ns = "pyramids";
    pyr.type = visualization_msgs::Marker::LINE_LIST;
    pyr.pose.orientation.w = 1;
    pyr.scale.x = 0.01;
    pyr.color.r = 0.2f;
    pyr.color.g = 0.6f;
    pyr.color.b = 1.0f;
    pyr.color.a = 0.6f;
    const CameraIntrinsics& k = intrinsics_;
    auto corner = [&](double u, double v, double z) {
      return ros_conversions::toPoint(world_from_camera * Eigen::Vector3d((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z));
    };
    const geometry_msgs::Point apex = ros_conversions::toPoint(world_from_camera.translation());
    for (const DepthPyramid& p : planner_.pyramids()) {
      const double z = p.base_depth_m;
      const geometry_msgs::Point c[4] = {corner(p.u_min - 0.5, p.v_min - 0.5, z), corner(p.u_max + 0.5, p.v_min - 0.5, z),
                                         corner(p.u_max + 0.5, p.v_max + 0.5, z), corner(p.u_min - 0.5, p.v_max + 0.5, z)};
      for (int i = 0; i < 4; ++i) {
        pyr.points.push_back(apex);
        pyr.points.push_back(c[i]);
        pyr.points.push_back(c[i]);
        pyr.points.push_back(c[(i + 1) % 4]);
      }
    }
    pyr.action = pyr.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
    array.markers.push_back(pyr);

    visualization_msgs::Marker chosen = pyr;
    chosen.ns = "chosen";
    chosen.type = visualization_msgs::Marker::LINE_STRIP;
    chosen.action = visualization_msgs::Marker::ADD;
    chosen.points.clear();
    chosen.scale.x = 0.04;
    chosen.color.r = result.fallback ? 1.0f : 0.1f;
    chosen.color.g = result.fallback ? 0.2f : 0.9f;
    chosen.color.b = 0.1f;
    chosen.color.a = 1.0f;
    const int n = settings_.marker_trajectory_samples;
    for (int i = 0; i < n; ++i) {
      const double t = result.trajectory.duration() * i / (n - 1);
      chosen.points.push_back(ros_conversions::toPoint(world_from_camera * result.trajectory.position(t)));
    }
    array.markers.push_back(chosen);

    // Sampled candidates: start -> end segments coloured by the stage that rejected them.
    visualization_msgs::Marker sampled = pyr;
    sampled.ns = "sampled";
    sampled.points.clear();
    sampled.colors.clear();
    sampled.scale.x = 0.005;
    const geometry_msgs::Point from = ros_conversions::toPoint(world_from_camera * start.position_m);
    for (const RecordedCandidate& c : planner_.recordedCandidates()) {
      std_msgs::ColorRGBA col;
      col.a = 0.5f;
      col.r = c.stage < 2 ? 0.6f : (c.stage == 2 ? 1.0f : 0.0f);
      col.g = c.stage < 2 ? 0.6f : (c.stage == 2 ? 0.0f : 1.0f);
      col.b = c.stage < 2 ? 0.6f : 0.0f;
      sampled.points.push_back(from);
      sampled.points.push_back(ros_conversions::toPoint(world_from_camera * c.end_m));
      sampled.colors.push_back(col);
      sampled.colors.push_back(col);
    }
    sampled.action = sampled.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
    array.markers.push_back(sampled);
    marker_pub_.publish(array);
  }

  DepthPyramidPlanner planner_;
  NodeSettings settings_;
  Eigen::Isometry3d base_from_camera_;
  CameraIntrinsics intrinsics_;
  bool has_info_ = false;
  bool has_goal_ = false;
  std::optional<MissionSpec> mission_;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  std::map<std::uint64_t, std::optional<Eigen::Vector3d>> goals_;  // by effective stamp [ns]
  ros::Publisher ack_pub_;
  std::map<std::uint64_t, sensor_msgs::Image::ConstPtr> depth_;
  std::map<std::uint64_t, nav_msgs::Odometry::ConstPtr> odometry_;
  bool has_processed_ = false;
  std::uint64_t last_processed_ = 0;
  std::vector<float> depth_m_;
  PolynomialTrajectory previous_;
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
  std::string config;
  if (!pnh.getParam("config", config)) {
    ROS_FATAL("depth_planner: private parameter ~config (path to config/planner.yaml) is not set");
    return agri_fly::startupFailure();
  }
  agri_fly::DepthPyramidPlannerParams params;
  agri_fly::NodeSettings settings;
  try {
    const agri_fly::YamlReader file = agri_fly::YamlReader::fromFile(config);
    agri_fly::checkPlannerConfigFile(file);
    params = agri_fly::loadDepthPyramidPlannerParams(file.child("planner"));
    if (file.has("node")) settings = agri_fly::loadSettings(file.child("node"));
    // The latencies are the timing contract's; a planner file that gives them must agree.
    const agri_fly::TimingContract timing = agri_fly::ros_conversions::loadTimingContractParam();
    settings.plan_latency_s = timing.agreed("plan_latency_s", file, "node.plan_latency_s");
    settings.goal_latency_s = timing.agreed("goal_latency_s", file, "node.goal_latency_s");
    double latency_override = 0.0;
    if (pnh.getParam("plan_latency_s", latency_override))
      timing.require("plan_latency_s", latency_override, "ROS parameter server", pnh.resolveName("plan_latency_s"));
  } catch (const agri_fly::ConfigError& e) {
    ROS_FATAL("depth_planner: %s", e.what());
    return agri_fly::startupFailure();
  }
  // Per-launch overrides of the seed and frames, so a mission file can set them.
  int seed = static_cast<int>(settings.seed);
  if (pnh.getParam("seed", seed)) settings.seed = static_cast<std::uint64_t>(seed);
  pnh.param("base_frame", settings.base_frame, settings.base_frame);
  pnh.param("camera_frame", settings.camera_frame, settings.camera_frame);
  // The mission launches size the planning sphere to the airframe they fly (collision radius x margin).
  if (pnh.getParam("vehicle_radius_m", params.vehicle_radius_m) && !(params.vehicle_radius_m > 0.0)) {
    ROS_FATAL("depth_planner: ~vehicle_radius_m: must be positive, got %g", params.vehicle_radius_m);
    return agri_fly::startupFailure();
  }
  std::vector<double> extrinsic;
  if (pnh.getParam("camera_extrinsic", extrinsic)) {
    if (extrinsic.size() != 7) {
      ROS_FATAL("depth_planner: ~camera_extrinsic: expected [x, y, z, qw, qx, qy, qz], got %zu values", extrinsic.size());
      return agri_fly::startupFailure();
    }
    settings.camera_extrinsic = extrinsic;
  }
  const Eigen::Isometry3d base_from_camera = agri_fly::cameraExtrinsic(settings);
  agri_fly::DepthPlannerNode node(nh, params, settings, base_from_camera);
  std::string mission_path;
  if (pnh.getParam("mission", mission_path) && !mission_path.empty()) {
    try {
      node.setMission(agri_fly::loadMissionFile(mission_path));
    } catch (const std::exception& e) {
      ROS_FATAL("depth_planner: %s", e.what());
      return agri_fly::startupFailure();
    }
  }
  ROS_INFO("depth_planner: budget %d candidates, radius %.3f m, latency %.3f s, seed %llu", params.max_candidates,
           params.vehicle_radius_m, settings.plan_latency_s, static_cast<unsigned long long>(settings.seed));
  ros::spin();
  return 0;
}
