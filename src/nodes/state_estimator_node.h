#pragma once
// state_estimator: wraps agri_fly::ImuGpsEstimator. In: imu, gps/fix, gps/velocity (optional).
// Out: odometry (one per IMU message, with its stamp), tf world->base_link, estimator/status.
// All logic runs on message stamps; the core orders IMU and GPS by stamp, so the output does not
// depend on which topic's message arrives first. Built into the library
// agri_fly_node_state_estimator (state_estimator_node_class.cpp), which the node
// (state_estimator_node.cpp), the nodelets and the glue rostest link.
#include <memory>
#include <string>

#include "agri_fly/estimation/imu_gps_estimator.h"

namespace ros {
class NodeHandle;
}

namespace agri_fly {
namespace estimator_node {

struct EstimatorNodeConfig {
  ImuGpsEstimatorParams estimator;
  std::string world_frame = "world";
  std::string body_frame = "base_link";
  bool publish_tf = true;
  double status_rate_hz = 10.0;
  /// The GPS publishes a NavSatFix (NO_FIX during outages) on every GPS tick, as quadcopter_sim
  /// does: an IMU message is then held until the fix of the last GPS tick before it has arrived,
  /// so the result never depends on which topic's message comes first.
  bool gps_every_tick = true;
  double gps_rate_hz = 10.0;         ///< GPS ticks are the multiples of 1 / gps_rate_hz [s]
  double hold_timeout_wall_s = 0.25; ///< wall-clock cap on holding IMU for a fix that never comes
  /// The sensors file the IMU model was matched to (estimator.yaml imu.match_sensors), else "".
  std::string imu_source;
};

/// Reads the YAML file named by the private `config` parameter; with `imu.match_sensors: true`
/// the IMU model comes from the private `sensors_config` (default: the package's
/// config/sensors.yaml). Throws ConfigError.
EstimatorNodeConfig loadNodeConfig(const ros::NodeHandle& pnh);

/// Private param `config` (estimator.yaml, its `node` section for frames and the GPS hold) and the
/// start pose params (start_pose_param.h). Callbacks run on nh's callback queue; the hold's
/// wall-clock timeout runs on a wall timer there too.
class StateEstimatorRos {
 public:
  /// Throws ConfigError on a bad configuration.
  StateEstimatorRos(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~StateEstimatorRos();
  StateEstimatorRos(const StateEstimatorRos&) = delete;
  StateEstimatorRos& operator=(const StateEstimatorRos&) = delete;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace estimator_node
}  // namespace agri_fly
