#pragma once
// Conversions between core types and ROS messages, shared by the nodes.
#include <agri_fly/Trajectory.h>
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Vector3.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/common/timing_contract.h"

namespace agri_fly {
namespace ros_conversions {

geometry_msgs::Point toPoint(const Eigen::Vector3d& v);
geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& v);
geometry_msgs::Quaternion toQuaternion(const Eigen::Quaterniond& q);
Eigen::Vector3d fromPoint(const geometry_msgs::Point& p);
Eigen::Vector3d fromVector3(const geometry_msgs::Vector3& v);
Eigen::Quaterniond fromQuaternion(const geometry_msgs::Quaternion& q);

/// Odometry in REP 105 convention: pose in header.frame_id (world), twist in child_frame_id (body).
nav_msgs::Odometry toOdometry(const RigidBodyState& state, const ros::Time& stamp, const std::string& world_frame,
                              const std::string& body_frame);
/// Inverse of toOdometry (acceleration is left zero).
RigidBodyState fromOdometry(const nav_msgs::Odometry& msg);

/// Core trajectory -> agri_fly/Trajectory. `stamp` is the time of the data it was planned from.
agri_fly::Trajectory toTrajectoryMsg(const PolynomialTrajectory& trajectory, const ros::Time& stamp,
                                     const std::string& frame_id, const std::string& source, bool is_fallback = false);
/// agri_fly/Trajectory -> core trajectory. Does not validate; call validate() on the result.
PolynomialTrajectory fromTrajectoryMsg(const agri_fly::Trajectory& msg);

}  // namespace ros_conversions
}  // namespace agri_fly

namespace agri_fly {
namespace ros_conversions {

/// Simulated time is an integer number of base ticks; stamps are built from integer nanoseconds
/// so that a stamp converts back to exactly the tick it came from.
inline ros::Time tickToStamp(std::int64_t tick, std::int64_t tick_ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(tick * tick_ns));
  return t;
}
inline std::int64_t stampToTick(const ros::Time& stamp, std::int64_t tick_ns) {
  return static_cast<std::int64_t>((stamp.toNSec() + static_cast<std::uint64_t>(tick_ns / 2)) / tick_ns);
}

/// Reads a required private string parameter or throws ConfigError naming it.
std::string requiredParam(const ros::NodeHandle& private_nh, const std::string& name);

/// The string parameter `name` as a path inside the run root (pathInRunRoot: relative to it, or
/// absolute inside it); ConfigError naming the parameter otherwise. "" when it is unset or empty
/// and not `required`.
std::string runRootParam(const ros::NodeHandle& private_nh, const std::string& name, bool required = true);

/// The timing contract of the node's namespace: the file named by the parameter `timing_config`
/// (namespace-relative, so one launch line serves every node), default the package's
/// config/timing.yaml. Throws ConfigError.
TimingContract loadTimingContractParam();

}  // namespace ros_conversions
}  // namespace agri_fly
