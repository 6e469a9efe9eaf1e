#include "agri_fly/render/camera_model.h"

#include <cmath>
#include <sstream>

namespace agri_fly {

namespace {
constexpr int kMaxResolutionPx = 8192;  // an llvmpipe framebuffer limit, and far beyond any sensor here
}  // namespace

std::string PinholeCameraParams::validate() const {
  const std::string intrinsics_reason = PinholeIntrinsics::validate();
  if (!intrinsics_reason.empty()) return intrinsics_reason;
  std::ostringstream why;
  if (width_px > kMaxResolutionPx || height_px > kMaxResolutionPx) {
    why << "resolution " << width_px << "x" << height_px << " exceeds " << kMaxResolutionPx << " px";
  } else if (!(std::isfinite(clip_near_m) && clip_near_m > 0.0)) {
    why << "clip_near_m=" << clip_near_m << " must be > 0";
  } else if (!(std::isfinite(near_m) && near_m >= clip_near_m)) {
    why << "near_m=" << near_m << " must be >= clip_near_m=" << clip_near_m;
  } else if (!(std::isfinite(far_m) && far_m > near_m)) {
    why << "far_m=" << far_m << " must be > near_m=" << near_m;
  } else if (!(std::isfinite(view_distance_m) && view_distance_m >= far_m)) {
    why << "view_distance_m=" << view_distance_m << " must be >= far_m=" << far_m;
  } else if (horizontalFovDeg() >= 179.0 || verticalFovDeg() >= 179.0) {
    why << "field of view " << horizontalFovDeg() << "x" << verticalFovDeg() << " deg is not < 179 deg";
  }
  return why.str();
}

Eigen::Matrix3d bodyToOpticalRotation() {
  // Columns: the optical axes expressed in the body frame. x_opt = -y_body, y_opt = -z_body, z_opt = x_body.
  Eigen::Matrix3d r;
  r << 0, 0, 1,
      -1, 0, 0,
       0, -1, 0;
  return r;
}

Eigen::Isometry3d mountToOptical(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rpy_rad) {
  const Eigen::Matrix3d body = (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = body * bodyToOpticalRotation();
  t.translation() = position_m;
  return t;
}

}  // namespace agri_fly
