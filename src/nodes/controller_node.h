#pragma once
// controller: the cascaded controller on the lockstep grid. For every control tick the simulator
// publishes odometry and imu with one stamp and waits for the rotor command carrying exactly that
// stamp, so inputs are matched by stamp (never by arrival order) and answered with it.
// Built into the library agri_fly_node_controller (controller_node_class.cpp), which the node
// (controller_node.cpp), the nodelets and the glue rostest link.
#include <memory>

#include "agri_fly/control/cascaded_controller.h"
#include "agri_fly/dynamics/airframe.h"

namespace ros {
class NodeHandle;
}

namespace agri_fly {
namespace controller_node {

struct ControllerNodeConfig {
  ControllerParams controller;
  AirframeParams airframe;
};

/// Reads the private params `config` (controller.yaml) and `airframe_urdf`; throws ConfigError
/// naming the file (or parameter) and key.
ControllerNodeConfig loadConfig(const ros::NodeHandle& pnh);

/// Topics (relative to nh): in `trajectory`, ~odometry_topic (default `odometry`), `imu`; out
/// `command/rotor_speeds` (one per control tick, stamped with it), `lockstep/ack` (one per
/// trajectory, source "controller/<its source>"; "controller" at stamp 0 until the first input).
/// Private params: exit_after_landing (false), body_frame ("base_link"), odometry_topic.
/// Callbacks run on nh's callback queue.
class ControllerNode {
 public:
  /// Throws std::invalid_argument if the controller cannot be built for the airframe.
  ControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh, const ControllerNodeConfig& config);
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  /// True once the vehicle has landed and `exit_after_landing` is set.
  bool finished() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace controller_node
}  // namespace agri_fly
