#include "agri_fly/common/geodetic.h"

#include <cmath>

namespace agri_fly {

namespace {
constexpr double kSemiMajor_m = 6378137.0;
constexpr double kFlattening = 1.0 / 298.257223563;
constexpr double kEccentricity2 = kFlattening * (2.0 - kFlattening);
constexpr double kDegToRad = M_PI / 180.0;
}  // namespace

Eigen::Vector3d LocalTangentPlane::geodeticToEcef(const GeodeticPoint& p) {
  const double lat = p.latitude_deg * kDegToRad, lon = p.longitude_deg * kDegToRad;
  const double n = kSemiMajor_m / std::sqrt(1.0 - kEccentricity2 * std::sin(lat) * std::sin(lat));
  return {(n + p.altitude_m) * std::cos(lat) * std::cos(lon), (n + p.altitude_m) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kEccentricity2) + p.altitude_m) * std::sin(lat)};
}

GeodeticPoint LocalTangentPlane::ecefToGeodetic(const Eigen::Vector3d& e) {
  // Fixed-point iteration on latitude; converges to below 1e-12 rad in a handful of steps
  // for any point near the surface.
  const double lon = std::atan2(e.y(), e.x());
  const double rho = std::hypot(e.x(), e.y());
  double lat = std::atan2(e.z(), rho * (1.0 - kEccentricity2));
  double alt = 0.0;
  for (int i = 0; i < 10; ++i) {
    const double s = std::sin(lat);
    const double n = kSemiMajor_m / std::sqrt(1.0 - kEccentricity2 * s * s);
    alt = rho / std::cos(lat) - n;
    lat = std::atan2(e.z(), rho * (1.0 - kEccentricity2 * n / (n + alt)));
  }
  return {lat / kDegToRad, lon / kDegToRad, alt};
}

LocalTangentPlane::LocalTangentPlane(const GeodeticPoint& origin)
    : origin_(origin), origin_ecef_m_(geodeticToEcef(origin)) {
  const double lat = origin.latitude_deg * kDegToRad, lon = origin.longitude_deg * kDegToRad;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  ecef_to_enu_ << -so, co, 0.0, -sl * co, -sl * so, cl, cl * co, cl * so, sl;
}

GeodeticPoint LocalTangentPlane::toGeodetic(const Eigen::Vector3d& enu_m) const {
  return ecefToGeodetic(origin_ecef_m_ + ecef_to_enu_.transpose() * enu_m);
}

Eigen::Vector3d LocalTangentPlane::toEnu(const GeodeticPoint& p) const {
  return ecef_to_enu_ * (geodeticToEcef(p) - origin_ecef_m_);
}

}  // namespace agri_fly
