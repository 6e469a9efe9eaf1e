#pragma once
// The pose the vehicle starts from, as the simulator and the estimator both read it: the launch's
// ~initial_position_m / ~initial_yaw_rad where set, else the start of the mission file in
// ~mission, else the fallback (the node's config file).
#include <ros/ros.h>

#include <optional>
#include <string>
#include <vector>

#include "agri_fly/common/config_error.h"
#include "agri_fly/mission/mission_spec.h"

namespace agri_fly {

/// Throws ConfigError naming the parameter; an unreadable mission file leaves the start to the
/// overrides and the fallback (the mission manager reports the file).
inline MissionStart loadStartPoseParams(const ros::NodeHandle& pnh, const MissionStart& fallback) {
  std::optional<Eigen::Vector3d> position;
  std::optional<double> yaw;
  std::vector<double> p;
  if (pnh.getParam("initial_position_m", p)) {
    if (p.size() != 3) throw ConfigError("ROS parameter server", pnh.resolveName("initial_position_m"), "expected 3 numbers");
    position = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  double y = 0.0;
  if (pnh.getParam("initial_yaw_rad", y)) yaw = y;
  std::string mission_path;
  std::optional<MissionSpec> mission;
  if (pnh.getParam("mission", mission_path) && !mission_path.empty()) {
    try {
      mission = loadMissionFile(mission_path);
    } catch (const ConfigError& e) {
      // The mission manager refuses the file with this reason and ends the launch; failing here
      // too would only take the vehicle's nodelet manager down with it.
      ROS_WARN("%s: cannot take the start pose from the mission (%s); using the configured one",
               ros::this_node::getName().c_str(), e.what());
    }
  }
  return resolveStartPose(mission ? &*mission : nullptr, position, yaw, fallback);
}

}  // namespace agri_fly
