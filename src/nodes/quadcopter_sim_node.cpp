// quadcopter_sim as a stand-alone process (see quadcopter_sim.h).
#include <ros/ros.h>

#include <exception>

#include "quadcopter_sim.h"
#include "startup_failure.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "quadcopter_sim");
  ros::NodeHandle nh, pnh("~");
  try {
    agri_fly::sim_node::QuadcopterSimNode node(nh, pnh, agri_fly::sim_node::loadConfig(pnh));
    return node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("quadcopter_sim: %s", e.what());
  }
  return agri_fly::startupFailure();
}
