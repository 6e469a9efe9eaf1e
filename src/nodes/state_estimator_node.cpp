// state_estimator node: see state_estimator_node.h and docs/estimator.md.
#include <ros/ros.h>

#include "agri_fly/common/config_error.h"
#include "state_estimator_node.h"
#include "startup_failure.h"

#include <memory>

int main(int argc, char** argv) {
  ros::init(argc, argv, "state_estimator");
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<agri_fly::estimator_node::StateEstimatorRos> node;
  try {
    node = std::make_unique<agri_fly::estimator_node::StateEstimatorRos>(nh, pnh);
  } catch (const agri_fly::ConfigError& e) {
    ROS_FATAL("state_estimator: %s", e.what());
    return agri_fly::startupFailure();
  }
  // One thread: IMU and GPS callbacks never interleave, and the core orders them by stamp.
  ros::spin();
  return 0;
}
