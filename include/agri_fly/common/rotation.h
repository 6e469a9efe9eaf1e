#pragma once
// Small rotation helpers shared by the estimator, the simulator and the mission logic.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace agri_fly {

/// The cross-product matrix [v]x: skew(v) * w == v.cross(w).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// Heading [rad] in (-pi, pi] of the body x axis seen from above: 0 along world x (east in ENU),
/// positive counter-clockwise. Well defined unless the body x axis is vertical.
inline double yawOf(const Eigen::Quaterniond& attitude) {
  const Eigen::Vector3d forward = attitude * Eigen::Vector3d::UnitX();
  return std::atan2(forward.y(), forward.x());
}

}  // namespace agri_fly
