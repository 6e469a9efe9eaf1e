#include "ros_conversions.h"

namespace agri_fly {
namespace ros_conversions {

geometry_msgs::Point toPoint(const Eigen::Vector3d& v) {
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

geometry_msgs::Quaternion toQuaternion(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w();
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  return m;
}

Eigen::Vector3d fromPoint(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }
Eigen::Vector3d fromVector3(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }
Eigen::Quaterniond fromQuaternion(const geometry_msgs::Quaternion& q) { return {q.w, q.x, q.y, q.z}; }

nav_msgs::Odometry toOdometry(const RigidBodyState& state, const ros::Time& stamp, const std::string& world_frame,
                              const std::string& body_frame) {
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = world_frame;
  odom.child_frame_id = body_frame;
  odom.pose.pose.position = toPoint(state.position_m);
  odom.pose.pose.orientation = toQuaternion(state.attitude);
  // REP 105: twist is expressed in the child (body) frame.
  odom.twist.twist.linear = toVector3(state.attitude.conjugate() * state.velocity_mps);
  odom.twist.twist.angular = toVector3(state.angular_velocity_radps);
  return odom;
}

RigidBodyState fromOdometry(const nav_msgs::Odometry& msg) {
  RigidBodyState s;
  s.position_m = fromPoint(msg.pose.pose.position);
  s.attitude = fromQuaternion(msg.pose.pose.orientation).normalized();
  s.velocity_mps = s.attitude * fromVector3(msg.twist.twist.linear);
  s.angular_velocity_radps = fromVector3(msg.twist.twist.angular);
  return s;
}

agri_fly::Trajectory toTrajectoryMsg(const PolynomialTrajectory& trajectory, const ros::Time& stamp,
                                     const std::string& frame_id, const std::string& source, bool is_fallback) {
  agri_fly::Trajectory msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame_id;
  msg.start_time = ros::Time(trajectory.startTime());
  msg.source = source;
  msg.is_fallback = is_fallback;
  msg.segments.reserve(trajectory.segments().size());
  for (const auto& s : trajectory.segments()) {
    agri_fly::TrajectorySegment m;
    m.duration_s = s.duration_s;
    m.x = s.position_coefficients[0];
    m.y = s.position_coefficients[1];
    m.z = s.position_coefficients[2];
    m.yaw = s.yaw_coefficients;
    msg.segments.push_back(std::move(m));
  }
  return msg;
}

PolynomialTrajectory fromTrajectoryMsg(const agri_fly::Trajectory& msg) {
  std::vector<PolynomialSegment> segments;
  segments.reserve(msg.segments.size());
  for (const auto& m : msg.segments) {
    PolynomialSegment s;
    s.duration_s = m.duration_s;
    s.position_coefficients = {m.x, m.y, m.z};
    s.yaw_coefficients = m.yaw;
    segments.push_back(std::move(s));
  }
  return PolynomialTrajectory(msg.start_time.toSec(), std::move(segments));
}

}  // namespace ros_conversions
}  // namespace agri_fly

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/run_root.h"

namespace agri_fly {
namespace ros_conversions {

std::string requiredParam(const ros::NodeHandle& private_nh, const std::string& name) {
  std::string value;
  if (!private_nh.getParam(name, value) || value.empty())
    throw ConfigError("ROS parameter server", private_nh.resolveName(name), "missing (a string is required)");
  return value;
}

std::string runRootParam(const ros::NodeHandle& private_nh, const std::string& name, bool required) {
  std::string value;
  if (!required && (!private_nh.getParam(name, value) || value.empty())) return "";
  if (required) value = requiredParam(private_nh, name);
  return pathInRunRoot(value, runRoot(), "ROS parameter server", private_nh.resolveName(name));
}

TimingContract loadTimingContractParam() {
  std::string path;
  ros::NodeHandle().param<std::string>("timing_config", path, "");
  return loadTimingContractOrDefault(path);
}

}  // namespace ros_conversions
}  // namespace agri_fly
