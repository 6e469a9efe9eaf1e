#pragma once
// Pinhole camera model shared by the renderer, the visibility query and the dataset writer; the
// pixel and optical-frame conventions are PinholeIntrinsics'.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "agri_fly/common/pinhole_intrinsics.h"

namespace agri_fly {

/// One pinhole camera: its intrinsics (PinholeIntrinsics, D455-like defaults) plus its name and
/// depth and view ranges (valid depth 0.3..10 m by default).
struct PinholeCameraParams : PinholeIntrinsics {
  std::string name = "camera";
  double near_m = 0.3;  ///< depth closer than this is invalid (NaN), as a stereo sensor reports
  double far_m = 10.0;  ///< depth farther than this is invalid (NaN)
  /// Geometry closer than this is clipped; must be <= near_m so that close objects still hide what
  /// is behind them (they show as NaN depth, not as a hole through which the background is seen).
  double clip_near_m = 0.02;
  /// How far colour and instance images see, along the optical axis (the far clip and range-culling
  /// plane) [m]; >= far_m.
  double view_distance_m = 60.0;

  /// The intrinsics alone (what the planner and camera_info need).
  const PinholeIntrinsics& intrinsics() const { return *this; }

  /// "" if usable, else the reason (PinholeIntrinsics::validate, a resolution beyond the
  /// rasteriser's limit, bad ranges, a field of view of 179 deg or more).
  std::string validate() const;
};

/// The fixed rotation from a camera body frame (REP 103: x forward, y left, z up) to its optical
/// frame (z forward, x right, y down), as URDF `<cam>_optical` links use: rpy = (-pi/2, 0, -pi/2).
Eigen::Matrix3d bodyToOpticalRotation();

/// base_T_optical for a camera mounted at `position_m` with body orientation `rpy_rad` (fixed-axis
/// roll, pitch, yaw as in URDF) in base_link.
Eigen::Isometry3d mountToOptical(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rpy_rad);

}  // namespace agri_fly
