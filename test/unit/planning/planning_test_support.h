#pragma once
// Shared fixtures of the planning tests: a pinhole depth camera, views of depth buffers.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "agri_fly/planning/depth_pyramid_planner.h"

namespace agri_fly {
namespace test {

/// A camera of w x h pixels with the given horizontal field of view [deg], square pixels.
inline CameraIntrinsics makeCamera(int w, int h, double hfov_deg = 87.0) {
  CameraIntrinsics k;
  k.width = w;
  k.height = h;
  k.fx = k.fy = 0.5 * w / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  k.cx = 0.5 * w - 0.5;
  k.cy = 0.5 * h - 0.5;
  return k;
}

inline DepthImageView view(const std::vector<float>& d, const CameraIntrinsics& k) {
  DepthImageView v;
  v.data = d.data();
  v.width = k.width;
  v.height = k.height;
  return v;
}

/// The camera-frame point seen at pixel (u, v) at depth z [m].
inline Eigen::Vector3d backProject(const CameraIntrinsics& k, int u, int v, double z) {
  return Eigen::Vector3d((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
}

/// Camera-frame gravity when the optical axis is horizontal (y points down) [m/s^2].
inline const Eigen::Vector3d kGravityCam(0, 9.80665, 0);

}  // namespace test
}  // namespace agri_fly
