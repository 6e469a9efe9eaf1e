#include "agri_fly/render/camera_model.h"

#include <cmath>
#include <sstream>

namespace agri_fly {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxResolutionPx = 8192;  // an llvmpipe framebuffer limit, and far beyond any sensor here
}  // namespace

bool PinholeCameraParams::setHorizontalFov(double hfov_deg) {
  if (!std::isfinite(hfov_deg) || hfov_deg <= 0.0 || hfov_deg >= 180.0) return false;
  const double f = 0.5 * width_px / std::tan(0.5 * hfov_deg * kPi / 180.0);
  fx_px = f;
  fy_px = f;
  cx_px = 0.5 * width_px - 0.5;
  cy_px = 0.5 * height_px - 0.5;
  return true;
}

double PinholeCameraParams::horizontalFovDeg() const {
  const double left = (cx_px + 0.5) / fx_px, right = (width_px - 0.5 - cx_px) / fx_px;
  return (std::atan(left) + std::atan(right)) * 180.0 / kPi;
}

double PinholeCameraParams::verticalFovDeg() const {
  const double top = (cy_px + 0.5) / fy_px, bottom = (height_px - 0.5 - cy_px) / fy_px;
  return (std::atan(top) + std::atan(bottom)) * 180.0 / kPi;
}

Eigen::Vector2d PinholeCameraParams::project(const Eigen::Vector3d& p) const {
  return Eigen::Vector2d(fx_px * p.x() / p.z() + cx_px, fy_px * p.y() / p.z() + cy_px);
}

Eigen::Vector3d PinholeCameraParams::deproject(double u, double v, double depth_m) const {
  return Eigen::Vector3d((u - cx_px) / fx_px * depth_m, (v - cy_px) / fy_px * depth_m, depth_m);
}

Eigen::Vector3d PinholeCameraParams::rayDirection(double u, double v) const {
  return deproject(u, v, 1.0).normalized();
}

std::string PinholeCameraParams::validate() const {
  std::ostringstream why;
  if (width_px <= 0 || height_px <= 0) {
    why << "resolution " << width_px << "x" << height_px << " must be positive";
  } else if (width_px > kMaxResolutionPx || height_px > kMaxResolutionPx) {
    why << "resolution " << width_px << "x" << height_px << " exceeds " << kMaxResolutionPx << " px";
  } else if (!(std::isfinite(fx_px) && fx_px > 0.0 && std::isfinite(fy_px) && fy_px > 0.0)) {
    why << "focal lengths fx=" << fx_px << " fy=" << fy_px << " px must be positive and finite";
  } else if (!(std::isfinite(cx_px) && std::isfinite(cy_px))) {
    why << "principal point must be finite";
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
