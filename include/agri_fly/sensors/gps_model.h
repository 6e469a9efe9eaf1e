#pragma once
// A GNSS receiver reporting geodetic fixes of the true position, with seeded noise, dropouts
// (scheduled windows and random outages), optional injected jumps for fault testing, and, under a
// canopy, satellites hidden by the scene: fewer in view, noise growing like a DOP, a multipath
// bias, and no fix when too few remain.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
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

/// Sky occlusion from the scene (off unless `enabled`). The constellation is a sky grid: `rings`
/// rings of equal elevation steps above the mask, `satellites_per_ring` azimuths each (odd rings
/// turned by half a step); a satellite is in view when the ray from the antenna toward it hits
/// nothing within `max_ray_m`.
struct GpsCanopyParams {
  bool enabled = false;
  double elevation_mask_deg = 15.0;   ///< satellites below this elevation are never used
  int rings = 3;                      ///< sky grid: 3 x 4 = 12 satellites above the mask
  int satellites_per_ring = 4;
  int min_satellites = 4;             ///< fewer in view: no fix
  double antenna_height_m = 0.05;     ///< rays start this far above the body origin [m]
  double max_ray_m = 80.0;            ///< occluders farther than this along a ray are ignored [m]
  double multipath_stddev_m = 1.5;    ///< std of the multipath bias per axis at full obstruction [m]
  double multipath_time_s = 10.0;     ///< its correlation time (first-order Gauss-Markov) [s]

  int satellites() const { return rings * satellites_per_ring; }
  /// Unit ENU direction toward satellite i (0 <= i < satellites()).
  Eigen::Vector3d direction(int i) const;
};

/// True when the ray from `origin_m` along the unit `direction` is blocked (world ENU).
using SkyOcclusionQuery = std::function<bool(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction)>;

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
  GpsCanopyParams canopy;

  std::string validate() const;
};

struct GpsFix {
  double stamp_s = 0.0;
  GeodeticPoint position;
  Eigen::Vector3d velocity_enu_mps = Eigen::Vector3d::Zero();
  double horizontal_stddev_m = 0.0;  ///< the error's std as the model makes it (noise and multipath)
  double vertical_stddev_m = 0.0;
  int satellites_visible = 0;        ///< of the sky grid (canopy model), else 0
};

class GpsModel {
 public:
  GpsModel(const GpsParams& params, std::uint64_t seed);

  /// The fix for the true ENU position/velocity at stamp_s, or nothing during an outage.
  /// Call once per GPS tick, in time order.
  std::optional<GpsFix> measure(double stamp_s, const Eigen::Vector3d& position_enu_m,
                                const Eigen::Vector3d& velocity_enu_mps);

  /// Where the canopy model asks whether a satellite is hidden (the scene's ray cast). Without
  /// one, or with canopy.enabled false, every satellite is in view.
  void setSkyOcclusion(SkyOcclusionQuery query) { sky_ = std::move(query); }
  /// Satellites in view at the last measure() (canopy model), and the occluded fraction of the grid.
  int satellitesVisible() const { return satellites_visible_; }
  double occludedFraction() const { return occluded_fraction_; }

  const LocalTangentPlane& tangentPlane() const { return plane_; }
  const GpsParams& params() const { return params_; }

 private:
  GpsParams params_;
  LocalTangentPlane plane_;
  Random rng_;
  double random_outage_end_s_ = -1.0;
  double last_stamp_s_ = -1.0;
  SkyOcclusionQuery sky_;
  Eigen::Vector3d multipath_unit_ = Eigen::Vector3d::Zero();  ///< unit-variance Gauss-Markov state
  int satellites_visible_ = 0;
  double occluded_fraction_ = 0.0;
};

}  // namespace agri_fly
