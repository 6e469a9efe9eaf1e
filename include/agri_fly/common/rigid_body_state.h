#pragma once
// The kinematic state shared by the simulator, estimator, controller and planner.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "agri_fly/common/physical_constants.h"

namespace agri_fly {

/// Pose and twist of a rigid body. Frames follow REP 103: world is ENU, body is FLU.
struct RigidBodyState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();          ///< body origin in world
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();        ///< in world
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< rotates body vectors into world
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  ///< in body
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();   ///< in world (0 when unknown)
};

}  // namespace agri_fly
