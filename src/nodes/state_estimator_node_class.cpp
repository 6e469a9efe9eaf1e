// StateEstimatorRos and its loadNodeConfig (state_estimator_node.h).
#include "state_estimator_node.h"

#include <agri_fly/EstimatorStatus.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_ros/transform_broadcaster.h>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>

#include "agri_fly/common/package_paths.h"
#include "agri_fly/common/tick_clock.h"
#include "agri_fly/estimation/estimator_config.h"
#include "agri_fly/sensors/sensor_config.h"
#include "ros_conversions.h"
#include "start_pose_param.h"

namespace agri_fly {
namespace estimator_node {

EstimatorNodeConfig loadNodeConfig(const ros::NodeHandle& pnh) {
  const std::string path = ros_conversions::requiredParam(pnh, "config");
  const YamlReader root = YamlReader::fromFile(path);
  EstimatorNodeConfig c;
  c.estimator = loadEstimatorParams(root);
  if (matchesSensors(root)) {
    // A filter matched to the simulated IMU, whichever preset the simulator's sensors file selects.
    std::string sensors_path;
    pnh.param<std::string>("sensors_config", sensors_path, packageDataDir() + "/config/sensors.yaml");
    matchImuNoise(loadSensorImu(YamlReader::fromFile(sensors_path)), c.estimator);
    throwIfInvalid(c.estimator.validate(), sensors_path, "imu");
    c.imu_source = sensors_path;
  }
  // The estimate starts where the vehicle stands, whatever its heading (yaw is unobservable at rest).
  if (pnh.hasParam("mission") || pnh.hasParam("initial_position_m") || pnh.hasParam("initial_yaw_rad")) {
    const MissionStart start =
        loadStartPoseParams(pnh, MissionStart{c.estimator.initial_position_m, c.estimator.initial_yaw_rad});
    c.estimator.initial_position_m = start.position_m;
    c.estimator.initial_yaw_rad = start.yaw_rad;
  }
  if (root.has("node")) {
    const YamlReader n = root.child("node");
    // loadEstimatorParams has checked the section's keys, types and ranges.
    c.world_frame = n.getString("world_frame", c.world_frame);
    c.body_frame = n.getString("body_frame", c.body_frame);
    c.publish_tf = n.getBool("publish_tf", c.publish_tf);
    c.status_rate_hz = n.getDouble("status_rate_hz", c.status_rate_hz);
    c.gps_every_tick = n.getBool("gps_every_tick", c.gps_every_tick);
    c.gps_rate_hz = n.getDouble("gps_rate_hz", c.gps_rate_hz);
    c.hold_timeout_wall_s = n.getDouble("hold_timeout_wall_s", c.hold_timeout_wall_s);
    if (c.world_frame.empty()) n.fail("world_frame", "must not be empty");
    if (c.body_frame.empty()) n.fail("body_frame", "must not be empty");
  }
  return c;
}

class StateEstimatorRos::Impl {
 public:
  Impl(ros::NodeHandle nh, ros::NodeHandle pnh)
      : config_(loadNodeConfig(pnh)), estimator_(config_.estimator) {
    odometry_pub_ = nh.advertise<nav_msgs::Odometry>("odometry", 100);
    status_pub_ = nh.advertise<agri_fly::EstimatorStatus>("estimator/status", 10);
    imu_sub_ = nh.subscribe("imu", 1000, &Impl::onImu, this, ros::TransportHints().tcpNoDelay());
    fix_sub_ = nh.subscribe("gps/fix", 100, &Impl::onFix, this, ros::TransportHints().tcpNoDelay());
    velocity_sub_ = nh.subscribe("gps/velocity", 100, &Impl::onVelocity, this, ros::TransportHints().tcpNoDelay());
    gps_period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / config_.gps_rate_hz));
    if (config_.gps_every_tick)
      hold_timer_ = nh.createWallTimer(ros::WallDuration(0.05), &Impl::onHoldTimer, this);
    const auto& o = config_.estimator.origin;
    ROS_INFO("state_estimator: origin %.7f, %.7f, %.2f m; gate %.1f sigma; GPS velocity %s", o.latitude_deg,
             o.longitude_deg, o.altitude_m, config_.estimator.gate_sigma,
             config_.estimator.use_gps_velocity ? "used" : "ignored");
    const auto& f = config_.estimator.filter;
    ROS_INFO("state_estimator: IMU model %s: %.4g m/s^2, %.4g rad/s per sample at %.0f Hz",
             config_.imu_source.empty() ? "from the estimator file" : ("matched to " + config_.imu_source).c_str(),
             f.accel_noise_stddev_mps2, f.gyro_noise_stddev_radps, f.imu_rate_hz);
  }

 private:
  void onImu(const sensor_msgs::Imu::ConstPtr& msg) {
    if (held_.empty()) held_since_ = ros::WallTime::now();
    held_.push_back(msg);
    releaseReady(false);
  }

  /// The stamp [ns] of the last GPS tick strictly before stamp_ns.
  std::int64_t gpsTickBefore(std::int64_t stamp_ns) const {
    return ((stamp_ns - 1) / gps_period_ns_) * gps_period_ns_;
  }

  /// Hands held IMU messages to the core, oldest first, as soon as the fix (or NO_FIX) of the GPS
  /// tick before each has arrived; `force` releases everything (wall-clock timeout).
  void releaseReady(bool force) {
    while (!held_.empty()) {
      const std::int64_t stamp_ns = static_cast<std::int64_t>(held_.front()->header.stamp.toNSec());
      const std::int64_t due_ns = gpsTickBefore(stamp_ns);
      // A fix with a position comes with a gps/velocity message of the same stamp: wait for it too.
      const bool velocity_due = config_.estimator.use_gps_velocity && last_position_fix_ns_ == due_ns &&
                                last_velocity_ns_ < due_ns;
      const bool waiting = config_.gps_every_tick && last_gps_ns_ >= 0 && (last_gps_ns_ < due_ns || velocity_due);
      if (waiting && !force) return;
      if (waiting) ++forced_releases_;
      const sensor_msgs::Imu::ConstPtr msg = held_.front();
      held_.pop_front();
      processImu(*msg);
      held_since_ = ros::WallTime::now();
    }
  }

  void onHoldTimer(const ros::WallTimerEvent&) {
    if (held_.empty() || (ros::WallTime::now() - held_since_).toSec() < config_.hold_timeout_wall_s) return;
    ROS_WARN_THROTTLE(5.0, "state_estimator: no gps/fix for the GPS tick before IMU stamp %.3f after %.2f s (wall): "
                      "processing without it (set node.gps_every_tick: false for a GPS that goes silent)",
                      held_.front()->header.stamp.toSec(), config_.hold_timeout_wall_s);
    releaseReady(true);
  }

  void processImu(const sensor_msgs::Imu& msg) {
    ImuSample sample;
    sample.stamp_s = msg.header.stamp.toSec();
    sample.specific_force_mps2 = ros_conversions::fromVector3(msg.linear_acceleration);
    sample.angular_velocity_radps = ros_conversions::fromVector3(msg.angular_velocity);
    const StateEstimate e = estimator_.addImu(sample);
    publishOdometry(e, msg.header.stamp);
    const EstimatorHealth health = estimator_.diagnostics().health;
    const bool changed = health != last_health_;
    if (changed) reportTransition(health);
    // The periodic reports fall on a fixed grid of stamps (the events of status_rate_hz on the
    // millisecond tick, the rule the mission manager's ticks follow), so a mission ticking at a
    // divisor of the rate finds a report stamped at each of its ticks (mission_manager waits for it).
    const std::int64_t tick = status_clock_.toTick(msg.header.stamp.toSec());
    if (changed || !status_published_ || tick >= next_status_tick_) {
      publishStatus(e, msg.header.stamp);
      status_published_ = true;
      next_status_tick_ = status_clock_.nextEventTick(config_.status_rate_hz, tick + 1);
    }
    last_health_ = health;
  }

  void onFix(const sensor_msgs::NavSatFix::ConstPtr& msg) {
    const std::int64_t stamp_ns = static_cast<std::int64_t>(msg->header.stamp.toNSec());
    last_gps_ns_ = std::max(last_gps_ns_, stamp_ns);
    if (msg->status.status >= sensor_msgs::NavSatStatus::STATUS_FIX)
      last_position_fix_ns_ = std::max(last_position_fix_ns_, stamp_ns);
    addFix(*msg);
    releaseReady(false);
  }

  void addFix(const sensor_msgs::NavSatFix& msg) {
    if (msg.status.status < sensor_msgs::NavSatStatus::STATUS_FIX) {
      ++no_fix_count_;
      return;
    }
    GpsFix fix;
    fix.stamp_s = msg.header.stamp.toSec();
    fix.position = {msg.latitude, msg.longitude, msg.altitude};
    if (msg.position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN) {
      // ENU covariance (REP 145 / NavSatFix): east, north, up on the diagonal.
      fix.horizontal_stddev_m = std::sqrt(std::max(msg.position_covariance[0], msg.position_covariance[4]));
      fix.vertical_stddev_m = std::sqrt(msg.position_covariance[8]);
    }
    estimator_.addGpsFix(fix);
  }

  void onVelocity(const geometry_msgs::TwistWithCovarianceStamped::ConstPtr& msg) {
    const auto& c = msg->twist.covariance;
    const double variance = (c[0] + c[7] + c[14]) / 3.0;
    estimator_.addGpsVelocity(msg->header.stamp.toSec(), ros_conversions::fromVector3(msg->twist.twist.linear),
                              variance > 0.0 ? std::sqrt(variance) : 0.0);
    last_velocity_ns_ = std::max(last_velocity_ns_, static_cast<std::int64_t>(msg->header.stamp.toNSec()));
    releaseReady(false);
  }

  void publishOdometry(const StateEstimate& e, const ros::Time& stamp) {
    RigidBodyState s;
    s.position_m = e.state.position_m;
    s.velocity_mps = e.state.velocity_mps;
    s.attitude = e.state.attitude;
    s.angular_velocity_radps = e.angular_velocity_radps;
    auto odom = boost::make_shared<nav_msgs::Odometry>(
        ros_conversions::toOdometry(s, stamp, config_.world_frame, config_.body_frame));
    const Eigen::Matrix<double, 6, 6> pose = ImuGpsEstimator::poseCovarianceWorld(e);
    const Eigen::Matrix<double, 6, 6> twist = estimator_.twistCovarianceBody(e);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        odom->pose.covariance[6 * r + c] = pose(r, c);
        odom->twist.covariance[6 * r + c] = twist(r, c);
      }
    odometry_pub_.publish(odom);
    if (config_.publish_tf && stamp != last_tf_stamp_) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = config_.world_frame;
      t.child_frame_id = config_.body_frame;
      t.transform.translation = ros_conversions::toVector3(e.state.position_m);
      t.transform.rotation = ros_conversions::toQuaternion(e.state.attitude);
      tf_broadcaster_.sendTransform(t);
      last_tf_stamp_ = stamp;
    }
  }

  void publishStatus(const StateEstimate& e, const ros::Time& stamp) {
    const EstimatorDiagnostics& d = estimator_.diagnostics();
    auto m = boost::make_shared<agri_fly::EstimatorStatus>();
    m->header.stamp = stamp;
    m->header.frame_id = config_.world_frame;
    m->status = static_cast<std::uint8_t>(d.health);
    m->status_name = estimatorHealthName(d.health);
    m->reason = d.reason;
    m->position_innovation_m = ros_conversions::toVector3(d.last_position_innovation_m);
    m->position_nis = d.last_position_nis;
    m->velocity_innovation_mps = ros_conversions::toVector3(d.last_velocity_innovation_mps);
    m->velocity_nis = d.last_velocity_nis;
    m->gate_nis = config_.estimator.gate_sigma * config_.estimator.gate_sigma;
    m->time_since_fix_s = d.last_accepted_fix_s < 0.0 ? -1.0 : e.stamp_s - d.last_accepted_fix_s;
    const auto sd = [&](int block) {
      return ros_conversions::toVector3(e.covariance.block<3, 3>(block, block).diagonal().cwiseMax(0.0).cwiseSqrt());
    };
    m->position_stddev_m = sd(kErrPos);
    m->velocity_stddev_mps = sd(kErrVel);
    m->attitude_stddev_rad = sd(kErrAtt);
    m->accel_bias_mps2 = ros_conversions::toVector3(e.state.accel_bias_mps2);
    m->gyro_bias_radps = ros_conversions::toVector3(e.state.gyro_bias_radps);
    m->consecutive_rejections = static_cast<std::uint32_t>(d.consecutive_rejections);
    m->imu_count = d.imu_count;
    m->imu_nan_count = d.imu_nan_count;
    m->imu_out_of_order_count = d.imu_out_of_order_count;
    m->gps_count = d.gps_count;
    m->gps_no_fix_count = no_fix_count_;
    m->gps_nan_count = d.gps_nan_count;
    m->gps_accepted_count = d.gps_accepted_count;
    m->gps_rejected_count = d.gps_rejected_count;
    m->gps_late_count = d.gps_late_count;
    m->velocity_accepted_count = d.velocity_accepted_count;
    m->velocity_rejected_count = d.velocity_rejected_count;
    m->velocity_nan_count = d.velocity_nan_count;
    m->reset_count = d.reset_count;
    m->divergence_count = d.divergence_count;
    m->imu_released_without_fix_count = forced_releases_;
    status_pub_.publish(m);
  }

  void reportTransition(EstimatorHealth health) {
    const EstimatorDiagnostics& d = estimator_.diagnostics();
    const char* name = estimatorHealthName(health);
    switch (health) {
      case EstimatorHealth::kOk: ROS_INFO("state_estimator: ok"); break;
      case EstimatorHealth::kInitialising: ROS_INFO("state_estimator: initialising: %s", d.reason.c_str()); break;
      case EstimatorHealth::kDegraded: ROS_WARN("state_estimator: %s: %s", name, d.reason.c_str()); break;
      case EstimatorHealth::kDiverged: ROS_ERROR("state_estimator: %s: %s", name, d.reason.c_str()); break;
    }
  }

  EstimatorNodeConfig config_;
  ImuGpsEstimator estimator_;
  ros::Publisher odometry_pub_, status_pub_;
  ros::Subscriber imu_sub_, fix_sub_, velocity_sub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Time last_tf_stamp_;
  const TickClock status_clock_{0.001};
  bool status_published_ = false;
  std::int64_t next_status_tick_ = 0;  ///< the next periodic report is due at this tick
  EstimatorHealth last_health_ = EstimatorHealth::kInitialising;
  std::uint64_t no_fix_count_ = 0;
  std::deque<sensor_msgs::Imu::ConstPtr> held_;  ///< IMU messages waiting for the fix before them
  ros::WallTime held_since_;
  ros::WallTimer hold_timer_;
  std::int64_t gps_period_ns_ = 100000000;
  std::int64_t last_gps_ns_ = -1;  ///< newest GPS stamp seen (any status); -1: GPS not heard yet
  std::int64_t last_position_fix_ns_ = -1;  ///< newest stamp of a fix with a position
  std::int64_t last_velocity_ns_ = -1;      ///< newest gps/velocity stamp
  std::uint64_t forced_releases_ = 0;
};

StateEstimatorRos::StateEstimatorRos(ros::NodeHandle nh, ros::NodeHandle pnh)
    : impl_(std::make_unique<Impl>(nh, pnh)) {}

StateEstimatorRos::~StateEstimatorRos() = default;

}  // namespace estimator_node
}  // namespace agri_fly
