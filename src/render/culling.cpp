#include "culling.h"

namespace agri_fly {
namespace render_cull {

std::vector<Eigen::Vector4d> frustumPlanes(const PinholeCameraParams& camera,
                                           const Eigen::Isometry3d& world_T_optical) {
  const int w = camera.width_px, h = camera.height_px;
  std::vector<Eigen::Vector4d> planes;
  const double l = (-0.5 - camera.cx_px) / camera.fx_px, r = (w - 0.5 - camera.cx_px) / camera.fx_px;
  const double t = (-0.5 - camera.cy_px) / camera.fy_px, b = (h - 0.5 - camera.cy_px) / camera.fy_px;
  const Eigen::Vector3d corners[4] = {{l, t, 1}, {r, t, 1}, {r, b, 1}, {l, b, 1}};
  const Eigen::Matrix3d rot = world_T_optical.linear();
  const Eigen::Vector3d origin = world_T_optical.translation();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d n = rot * corners[i].cross(corners[(i + 1) % 4]).normalized();
    planes.emplace_back(n.x(), n.y(), n.z(), -n.dot(origin));
  }
  const Eigen::Vector3d z = rot.col(2);
  planes.emplace_back(z.x(), z.y(), z.z(), -z.dot(origin) - camera.clip_near_m);
  planes.emplace_back(-z.x(), -z.y(), -z.z(), z.dot(origin) + camera.view_distance_m);
  return planes;
}

bool boxOutside(const std::vector<Eigen::Vector4d>& planes, const Eigen::AlignedBox3f& box) {
  const Eigen::Vector3d lo = box.min().cast<double>(), hi = box.max().cast<double>();
  for (const auto& p : planes) {
    // The box corner farthest along the plane normal: if even it is outside, the box is.
    const Eigen::Vector3d corner((p.x() >= 0) ? hi.x() : lo.x(), (p.y() >= 0) ? hi.y() : lo.y(),
                                 (p.z() >= 0) ? hi.z() : lo.z());
    if (p.head<3>().dot(corner) + p.w() < 0.0) return true;
  }
  return false;
}

}  // namespace render_cull
}  // namespace agri_fly
