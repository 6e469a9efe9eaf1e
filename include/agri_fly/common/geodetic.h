#pragma once
// WGS-84 geodetic <-> local ENU conversion about a fixed origin (exact, through ECEF), shared by
// the GPS model and the estimator so the two agree to numerical precision.
#include <Eigen/Core>

namespace agri_fly {

struct GeodeticPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;  ///< above the WGS-84 ellipsoid
};

class LocalTangentPlane {
 public:
  explicit LocalTangentPlane(const GeodeticPoint& origin);

  const GeodeticPoint& origin() const { return origin_; }
  /// East-north-up metres from the origin -> geodetic.
  GeodeticPoint toGeodetic(const Eigen::Vector3d& enu_m) const;
  /// Geodetic -> east-north-up metres from the origin.
  Eigen::Vector3d toEnu(const GeodeticPoint& point) const;

  static Eigen::Vector3d geodeticToEcef(const GeodeticPoint& point);
  static GeodeticPoint ecefToGeodetic(const Eigen::Vector3d& ecef_m);

 private:
  GeodeticPoint origin_;
  Eigen::Vector3d origin_ecef_m_;
  Eigen::Matrix3d ecef_to_enu_;
};

}  // namespace agri_fly
