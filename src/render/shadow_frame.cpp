#include "shadow_frame.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace agri_fly {
namespace render_shadow {

ShadowFrame fitShadowFrame(const Eigen::Vector3f& towards_sun, const Eigen::AlignedBox3f& casters,
                           float lowest_receiver_z_m, int size_px) {
  // Light axes: e3 towards the sun, e1 and e2 across its rays (e1 horizontal unless the sun is
  // at the zenith). Computed in double: the map spans tens of metres at centimetre texels.
  const Eigen::Vector3d e3 = towards_sun.cast<double>().normalized();
  const Eigen::Vector3d up = std::abs(e3.z()) < 0.999 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e1 = up.cross(e3).normalized();
  const Eigen::Vector3d e2 = e3.cross(e1);
  Eigen::AlignedBox3d reach = casters.cast<double>();
  reach.extend(Eigen::Vector3d(reach.min().x(), reach.min().y(), std::min<double>(lowest_receiver_z_m, reach.min().z())));
  const double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, x1 = -inf, y0 = inf, y1 = -inf, d0 = inf, d1 = -inf;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d c = casters.cast<double>().corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
    x0 = std::min(x0, e1.dot(c));
    x1 = std::max(x1, e1.dot(c));
    y0 = std::min(y0, e2.dot(c));
    y1 = std::max(y1, e2.dot(c));
    const Eigen::Vector3d r = reach.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
    d0 = std::min(d0, -e3.dot(r));  // depth grows away from the sun
    d1 = std::max(d1, -e3.dot(r));
  }
  // Two texels of border on each side (the filter reaches one), and a depth range a hair wider
  // so that the farthest receiver still compares below the cleared 1.
  const int inner = std::max(1, size_px - 4);
  const double sx = std::max(x1 - x0, 1e-3) / inner, sy = std::max(y1 - y0, 1e-3) / inner;
  x0 -= 2 * sx;
  x1 += 2 * sx;
  y0 -= 2 * sy;
  y1 += 2 * sy;
  const double pad = 1e-3 * std::max(d1 - d0, 1e-3);
  d0 -= pad;
  d1 += pad;
  Eigen::Matrix4d clip = Eigen::Matrix4d::Zero();
  clip.row(0).head<3>() = 2.0 / (x1 - x0) * e1.transpose();
  clip(0, 3) = -(x1 + x0) / (x1 - x0);
  clip.row(1).head<3>() = 2.0 / (y1 - y0) * e2.transpose();
  clip(1, 3) = -(y1 + y0) / (y1 - y0);
  clip.row(2).head<3>() = -1.0 / (d1 - d0) * e3.transpose();
  clip(2, 3) = -d0 / (d1 - d0);
  clip(3, 3) = 1.0;
  Eigen::Matrix4d to_texture = Eigen::Matrix4d::Identity();
  to_texture(0, 0) = to_texture(1, 1) = 0.5;
  to_texture(0, 3) = to_texture(1, 3) = 0.5;
  ShadowFrame f;
  f.clip = clip.cast<float>();
  f.lookup = (to_texture * clip).cast<float>();
  f.texel_m = static_cast<float>(std::max(sx, sy));
  return f;
}

}  // namespace render_shadow
}  // namespace agri_fly
