#pragma once
// Shared fixtures of the planning tests: a pinhole depth camera, views of depth buffers.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "agri_fly/planning/depth_pyramid_planner.h"

namespace agri_fly {
namespace test {

/// A camera of w x h pixels with the given horizontal field of view [deg], square pixels.
inline PinholeIntrinsics makeCamera(int w, int h, double hfov_deg = 87.0) {
  PinholeIntrinsics k;
  k.width_px = w;
  k.height_px = h;
  k.fx_px = k.fy_px = 0.5 * w / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  k.cx_px = 0.5 * w - 0.5;
  k.cy_px = 0.5 * h - 0.5;
  return k;
}

inline DepthImageView view(const std::vector<float>& d, const PinholeIntrinsics& k) {
  DepthImageView v;
  v.data = d.data();
  v.width = k.width_px;
  v.height = k.height_px;
  return v;
}

/// The camera-frame point seen at pixel (u, v) at depth z [m].
inline Eigen::Vector3d backProject(const PinholeIntrinsics& k, int u, int v, double z) {
  return Eigen::Vector3d((u - k.cx_px) * z / k.fx_px, (v - k.cy_px) * z / k.fy_px, z);
}

/// Camera-frame gravity when the optical axis is horizontal (y points down) [m/s^2].
inline const Eigen::Vector3d kGravityCam(0, 9.80665, 0);

}  // namespace test
}  // namespace agri_fly
