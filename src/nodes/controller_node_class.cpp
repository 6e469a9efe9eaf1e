// ControllerNode and its loadConfig (controller_node.h).
#include "controller_node.h"

#include <agri_fly/LockstepAck.h>
#include <agri_fly/RotorSpeeds.h>
#include <agri_fly/Trajectory.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>

#include <boost/make_shared.hpp>
#include <string>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/control/control_input_matcher.h"
#include "lockstep_ready.h"
#include "ros_conversions.h"

namespace agri_fly {
namespace controller_node {

ControllerNodeConfig loadConfig(const ros::NodeHandle& pnh) {
  ControllerNodeConfig c;
  c.controller = loadControllerParams(YamlReader::fromFile(ros_conversions::requiredParam(pnh, "config")));
  const std::string urdf = ros_conversions::requiredParam(pnh, "airframe_urdf");
  c.airframe = loadAirframeUrdf(urdf);
  throwIfInvalid(Mixer::check(c.airframe), urdf);
  return c;
}

class ControllerNode::Impl {
 public:
  Impl(ros::NodeHandle nh, ros::NodeHandle pnh, const ControllerNodeConfig& config)
      : ready_(nh, "controller"), controller_(config.controller, config.airframe) {
    pnh.param("exit_after_landing", exit_after_landing_, false);
    pnh.param<std::string>("body_frame", body_frame_, "base_link");
    const auto hints = ros::TransportHints().tcpNoDelay();
    // Deep queues: in lockstep nothing may be dropped, and a burst is at most a few ticks.
    command_pub_ = nh.advertise<agri_fly::RotorSpeeds>("command/rotor_speeds", 100);
    ack_pub_ = nh.advertise<agri_fly::LockstepAck>("lockstep/ack", 100);
    trajectory_sub_ = nh.subscribe("trajectory", 100, &Impl::onTrajectory, this, hints);
    std::string odometry_topic;
    pnh.param<std::string>("odometry_topic", odometry_topic, "odometry");  // ground_truth/odometry without an estimator
    odometry_sub_ = nh.subscribe(odometry_topic, 100, &Impl::onOdometry, this, hints);
    imu_sub_ = nh.subscribe("imu", 100, &Impl::onImu, this, hints);
    ROS_INFO("controller: %s, %zu rotors, position wn %.2f rad/s", config.airframe.name.c_str(),
             config.airframe.rotors.size(), config.controller.position_natural_frequency_radps);
  }

  bool finished() const { return finished_; }

 private:
  LockstepReadyAnnouncer ready_;  // until the simulator runs (its start gate waits for "controller")

  void onTrajectory(const agri_fly::Trajectory::ConstPtr& msg) {
    const PolynomialTrajectory trajectory = ros_conversions::fromTrajectoryMsg(*msg);
    // An empty trajectory is a lockstep answer that changes nothing (e.g. a planner without a goal).
    const std::string reason = msg->segments.empty() ? "" : controller_.setTrajectory(trajectory);
    if (msg->segments.empty()) {
      ROS_DEBUG("controller: empty trajectory from '%s': keeping the current one", msg->source.c_str());
    } else if (!reason.empty()) {
      ROS_ERROR("controller: ignoring trajectory from '%s' stamped %.3f s: %s (keeping the previous one)",
                msg->source.c_str(), msg->header.stamp.toSec(), reason.c_str());
    } else {
      ROS_DEBUG("controller: trajectory from '%s', %zu segments, %.3f..%.3f s", msg->source.c_str(),
                trajectory.segments().size(), trajectory.startTime(), trajectory.endTime());
    }
    // Acknowledged even when rejected: it has been handled, and the simulator must not stall.
    auto ack = boost::make_shared<agri_fly::LockstepAck>();
    ack->header.stamp = msg->header.stamp;
    ack->header.frame_id = msg->header.frame_id;
    // Named per producer, so the simulator can wait for each producer's answers separately.
    ack->source = "controller/" + (msg->source.empty() ? std::string("unnamed") : msg->source);
    ack_pub_.publish(ack);
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    ready_.stop();
    MatchedControlInput input;
    handle(matcher_.addState(msg->header.stamp.toNSec(), ros_conversions::fromOdometry(*msg), &input), input);
  }

  void onImu(const sensor_msgs::Imu::ConstPtr& msg) {
    ready_.stop();
    MatchedControlInput input;
    handle(matcher_.addGyro(msg->header.stamp.toNSec(), ros_conversions::fromVector3(msg->angular_velocity), &input),
           input);
  }

  void handle(ControlInputStatus status, const MatchedControlInput& input) {
    switch (status) {
      case ControlInputStatus::kPending:
        return;
      case ControlInputStatus::kRepeat:
        // The simulator re-publishes a tick whose command it has not seen: answer it again.
        if (last_command_) command_pub_.publish(last_command_);
        return;
      case ControlInputStatus::kStale:
        ROS_WARN_THROTTLE(5.0, "controller: ignoring data older than the last answered tick");
        return;
      case ControlInputStatus::kReady:
        break;
    }
    ros::Time stamp;
    stamp.fromNSec(input.stamp_ns);
    const bool was_armed = controller_.armed();
    const ControlOutput out = controller_.update(stamp.toSec(), input.state);

    // Published as a shared pointer (and never modified after) so a nodelet manager passes it zero-copy.
    auto cmd = boost::make_shared<agri_fly::RotorSpeeds>();
    cmd->header.stamp = stamp;
    cmd->header.frame_id = body_frame_;
    const Eigen::VectorXd& w = out.mixer.rotor_speeds_radps;
    cmd->angular_velocities_radps.assign(w.data(), w.data() + w.size());
    command_pub_.publish(cmd);
    last_command_ = cmd;

    if (was_armed && controller_.landed()) {
      ROS_INFO("controller: landed at %.3f s, motors idle", stamp.toSec());
      if (exit_after_landing_) finished_ = true;
    }
  }

  CascadedController controller_;
  ros::Publisher command_pub_, ack_pub_;
  ros::Subscriber trajectory_sub_, odometry_sub_, imu_sub_;
  ControlInputMatcher matcher_;
  agri_fly::RotorSpeeds::ConstPtr last_command_;
  bool exit_after_landing_ = false;
  bool finished_ = false;
  std::string body_frame_;
};

ControllerNode::ControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh, const ControllerNodeConfig& config)
    : impl_(std::make_unique<Impl>(nh, pnh, config)) {}

ControllerNode::~ControllerNode() = default;

bool ControllerNode::finished() const { return impl_->finished(); }

}  // namespace controller_node
}  // namespace agri_fly
