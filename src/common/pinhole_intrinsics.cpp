#include "agri_fly/common/pinhole_intrinsics.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

namespace agri_fly {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

bool PinholeIntrinsics::setHorizontalFov(double hfov_deg) {
  if (!std::isfinite(hfov_deg) || hfov_deg <= 0.0 || hfov_deg >= 180.0) return false;
  const double f = 0.5 * width_px / std::tan(0.5 * hfov_deg * kPi / 180.0);
  fx_px = f;
  fy_px = f;
  cx_px = 0.5 * width_px - 0.5;
  cy_px = 0.5 * height_px - 0.5;
  return true;
}

double PinholeIntrinsics::horizontalFovDeg() const {
  const double left = (cx_px + 0.5) / fx_px, right = (width_px - 0.5 - cx_px) / fx_px;
  return (std::atan(left) + std::atan(right)) * 180.0 / kPi;
}

double PinholeIntrinsics::verticalFovDeg() const {
  const double top = (cy_px + 0.5) / fy_px, bottom = (height_px - 0.5 - cy_px) / fy_px;
  return (std::atan(top) + std::atan(bottom)) * 180.0 / kPi;
}

Eigen::Vector2d PinholeIntrinsics::project(const Eigen::Vector3d& p) const {
  return Eigen::Vector2d(fx_px * p.x() / p.z() + cx_px, fy_px * p.y() / p.z() + cy_px);
}

Eigen::Vector3d PinholeIntrinsics::deproject(double u, double v, double depth_m) const {
  return Eigen::Vector3d((u - cx_px) / fx_px * depth_m, (v - cy_px) / fy_px * depth_m, depth_m);
}

Eigen::Vector3d PinholeIntrinsics::rayDirection(double u, double v) const { return deproject(u, v, 1.0).normalized(); }

std::string PinholeIntrinsics::validate() const {
  std::ostringstream why;
  if (width_px <= 0 || height_px <= 0) {
    why << "resolution " << width_px << "x" << height_px << " must be positive";
  } else if (!(std::isfinite(fx_px) && fx_px > 0.0 && std::isfinite(fy_px) && fy_px > 0.0)) {
    why << "focal lengths fx=" << fx_px << " fy=" << fy_px << " px must be positive and finite";
  } else if (!(std::isfinite(cx_px) && std::isfinite(cy_px))) {
    why << "principal point must be finite";
  }
  return why.str();
}

}  // namespace agri_fly
