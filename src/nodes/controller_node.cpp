// controller node: see controller_node.h.
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "agri_fly/common/config_error.h"
#include "controller_node.h"
#include "startup_failure.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "controller");
  ros::NodeHandle nh, pnh("~");
  agri_fly::controller_node::ControllerNodeConfig config;
  try {
    config = agri_fly::controller_node::loadConfig(pnh);
  } catch (const agri_fly::ConfigError& e) {
    ROS_FATAL("controller: %s", e.what());
    return agri_fly::startupFailure();
  }
  try {
    agri_fly::controller_node::ControllerNode node(nh, pnh, config);
    // Single-threaded: trajectory, odometry and imu callbacks never overlap.
    while (ros::ok() && !node.finished()) ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
    if (node.finished()) {
      ROS_INFO("controller: exiting after landing");
      ros::WallDuration(0.2).sleep();  // let the last command and log go out
    }
  } catch (const std::exception& e) {
    ROS_FATAL("controller: %s", e.what());
    return agri_fly::startupFailure();
  }
  return 0;
}
