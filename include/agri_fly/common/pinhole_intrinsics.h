#pragma once
// Pinhole intrinsics shared by everything that maps between pixels and rays: the renderer's
// cameras, the visibility query, the dataset writer and the depth planner.
// Pixel convention (ROS camera_info / OpenCV): the centre of the top-left pixel is (u, v) = (0, 0),
// u grows right, v grows down; pixel (i, j) covers u in [i - 0.5, i + 0.5]. The optical frame has
// z forward, x right, y down: u = fx x / z + cx, v = fy y / z + cy.
#include <Eigen/Core>
#include <string>

namespace agri_fly {

/// Image size and pinhole intrinsics [px]. Defaults: a D455-like depth camera (640x480, 87 deg
/// horizontal field of view).
struct PinholeIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 337.2;  ///< focal length [px]; 320 / tan(87 deg / 2)
  double fy_px = 337.2;  ///< [px]
  double cx_px = 319.5;  ///< principal point [px], pixel-centre convention
  double cy_px = 239.5;  ///< [px]

  /// Fills fx, fy, cx, cy for a horizontal FOV [deg] (square pixels, centred principal point).
  /// Returns false (and leaves the intrinsics alone) if hfov_deg is not in (0, 180).
  bool setHorizontalFov(double hfov_deg);
  /// Horizontal field of view [deg] of the pixel extents (-0.5 .. width - 0.5).
  double horizontalFovDeg() const;
  /// Vertical field of view [deg] of the pixel extents (-0.5 .. height - 0.5).
  double verticalFovDeg() const;

  /// Pixel (u, v) of a point in the optical frame [m]; only meaningful for z > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_optical_m) const;
  /// The point in the optical frame at pixel (u, v) and depth z [m] (z along the optical axis).
  Eigen::Vector3d deproject(double u_px, double v_px, double depth_m) const;
  /// Unit ray direction (optical frame) through pixel (u, v).
  Eigen::Vector3d rayDirection(double u_px, double v_px) const;

  /// "" if usable (positive size, positive finite focal lengths, finite principal point), else the
  /// reason.
  std::string validate() const;
};

}  // namespace agri_fly
