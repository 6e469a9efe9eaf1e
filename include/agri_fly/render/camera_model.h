#pragma once
// Pinhole camera model shared by the renderer, the visibility query and the dataset writer.
// Pixel convention (ROS camera_info / OpenCV): the centre of the top-left pixel is (u, v) = (0, 0),
// u grows right, v grows down; the optical frame has z forward, x right, y down.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace agri_fly {

/// Intrinsics and ranges of one pinhole camera. Defaults: a D455-like depth camera (640x480,
/// 87 deg horizontal FOV, valid depth 0.3..10 m).
struct PinholeCameraParams {
  std::string name = "camera";
  int width_px = 640;
  int height_px = 480;
  double fx_px = 337.2;   ///< focal length [px]; 320 / tan(87 deg / 2)
  double fy_px = 337.2;   ///< [px]
  double cx_px = 319.5;   ///< principal point [px], pixel-centre convention
  double cy_px = 239.5;   ///< [px]
  double near_m = 0.3;    ///< depth closer than this is invalid (NaN), as a stereo sensor reports
  double far_m = 10.0;    ///< depth farther than this is invalid (NaN)
  /// Geometry closer than this is clipped; must be <= near_m so that close objects still hide what
  /// is behind them (they show as NaN depth, not as a hole through which the background is seen).
  double clip_near_m = 0.02;
  /// How far colour and instance images see, along the optical axis (the far clip and range-culling
  /// plane) [m]; >= far_m.
  double view_distance_m = 60.0;

  /// Fills fx, fy, cx, cy for a horizontal FOV [deg] (square pixels, centred principal point).
  /// Returns false (and leaves the intrinsics alone) if hfov_deg is not in (0, 180).
  bool setHorizontalFov(double hfov_deg);
  /// Horizontal field of view [deg] of the pixel extents (-0.5 .. width - 0.5).
  double horizontalFovDeg() const;
  double verticalFovDeg() const;

  /// Pixel (u, v) of a point in the optical frame [m]; only meaningful for z > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_optical_m) const;
  /// The point in the optical frame at pixel (u, v) and depth z [m] (z along the optical axis).
  Eigen::Vector3d deproject(double u_px, double v_px, double depth_m) const;
  /// Unit ray direction (optical frame) through pixel (u, v).
  Eigen::Vector3d rayDirection(double u_px, double v_px) const;

  /// "" if usable, else the reason (zero resolution, non-positive focal length, bad ranges, ...).
  std::string validate() const;
};

/// The fixed rotation from a camera body frame (REP 103: x forward, y left, z up) to its optical
/// frame (z forward, x right, y down), as URDF `<cam>_optical` links use: rpy = (-pi/2, 0, -pi/2).
Eigen::Matrix3d bodyToOpticalRotation();

/// base_T_optical for a camera mounted at `position_m` with body orientation `rpy_rad` (fixed-axis
/// roll, pitch, yaw as in URDF) in base_link.
Eigen::Isometry3d mountToOptical(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rpy_rad);

}  // namespace agri_fly
