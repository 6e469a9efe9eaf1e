#pragma once
// A GNSS receiver reporting geodetic fixes of the true position, with seeded noise, dropouts
// (scheduled windows and random outages) and optional injected jumps for fault testing.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agri_fly/common/geodetic.h"
#include "agri_fly/common/random.h"

namespace agri_fly {

struct GpsDropoutWindow {
  double start_s = 0.0;
  double end_s = 0.0;
};

struct GpsJump {
  double start_s = 0.0;
  double end_s = 0.0;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< ENU offset added to fixes in [start, end)
};

struct GpsParams {
  double rate_hz = 10.0;
  GeodeticPoint origin{37.7596, -121.9477, 100.0};  ///< world (0,0,0); a Californian orchard by default
  double horizontal_noise_stddev_m = 0.25;
  double vertical_noise_stddev_m = 0.25;
  double velocity_noise_stddev_mps = 0.1;
  double dropout_probability_per_s = 0.0;  ///< random outages begin at this rate
  double dropout_mean_duration_s = 2.0;
  std::vector<GpsDropoutWindow> dropouts;  ///< scheduled outages
  std::vector<GpsJump> jumps;              ///< scheduled outliers

  std::string validate() const;
};

struct GpsFix {
  double stamp_s = 0.0;
  GeodeticPoint position;
  Eigen::Vector3d velocity_enu_mps = Eigen::Vector3d::Zero();
  double horizontal_stddev_m = 0.0;
  double vertical_stddev_m = 0.0;
};

class GpsModel {
 public:
  GpsModel(const GpsParams& params, std::uint64_t seed);

  /// The fix for the true ENU position/velocity at stamp_s, or nothing during an outage.
  /// Call once per GPS tick, in time order.
  std::optional<GpsFix> measure(double stamp_s, const Eigen::Vector3d& position_enu_m,
                                const Eigen::Vector3d& velocity_enu_mps);

  const LocalTangentPlane& tangentPlane() const { return plane_; }
  const GpsParams& params() const { return params_; }

 private:
  GpsParams params_;
  LocalTangentPlane plane_;
  Random rng_;
  double random_outage_end_s_ = -1.0;
  double last_stamp_s_ = -1.0;
};

}  // namespace agri_fly
