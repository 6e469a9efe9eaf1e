#pragma once
// Kinematic ground truth for the estimator tests: a figure-8 built as a PolynomialTrajectory, with
// attitude and body rates from differential flatness (thrust along a - g, a smooth yaw profile),
// and a driver that feeds the seeded IMU and GPS models and an estimator in lockstep order.
#include <Eigen/Core>
#include <cstdint>
#include <functional>

#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/estimation/imu_gps_estimator.h"
#include "agri_fly/sensors/gps_model.h"
#include "agri_fly/sensors/imu_model.h"

namespace agri_fly {
namespace test {

struct Figure8Params {
  double start_s = 1.5;          ///< at rest (hovering) before this
  double entry_duration_s = 3.0; ///< quintic from rest onto the figure-8
  double period_s = 10.0;        ///< one figure-8 lap
  double laps = 4.0;
  Eigen::Vector3d centre_m{0.0, 0.0, 2.0};
  double half_length_m = 3.0;    ///< x amplitude
  double half_width_m = 1.5;     ///< y amplitude (y = w sin(2 w t))
  double height_swing_m = 0.3;   ///< z amplitude
  double yaw0_rad = 0.0;
  double yaw_swing_rad = 0.6;    ///< yaw = yaw0 + swing (1 - cos(2 pi t / yaw_period))
  double yaw_period_s = 7.0;
};

class Figure8Truth {
 public:
  explicit Figure8Truth(const Figure8Params& params);
  /// Full kinematic state at t_s (attitude from flatness, body rates by central differences).
  RigidBodyState at(double t_s) const;
  double endTime() const { return trajectory_.endTime(); }
  const PolynomialTrajectory& trajectory() const { return trajectory_; }

 private:
  Eigen::Quaterniond attitudeAt(double t_s) const;
  double yawAt(double t_s) const;
  Figure8Params params_;
  PolynomialTrajectory trajectory_;
};

struct SimulationSetup {
  Figure8Params trajectory;
  ImuParams imu;
  GpsParams gps;
  SkyOcclusionQuery sky;  ///< the canopy the GPS model sees when gps.canopy.enabled (none: open sky)
  std::uint64_t seed = 1;
  double duration_s = 30.0;
};

/// Everything a test may look at on one IMU tick (after the estimator has processed it).
struct TickView {
  double t_s;
  const RigidBodyState& truth;
  const StateEstimate& estimate;
  const ImuModel& imu;  ///< for the true biases
};

/// Runs the figure-8 through the sensor models into `estimator` at the IMU rate: on each tick the
/// IMU sample first, then the GPS fix of the same stamp (the node's order). `before_tick` may
/// tamper with the samples (fault injection); `on_tick` observes.
void simulate(const SimulationSetup& setup, ImuGpsEstimator& estimator,
              const std::function<void(const TickView&)>& on_tick,
              const std::function<void(double, ImuSample&, std::optional<GpsFix>&)>& before_tick = nullptr);

/// Chi-square quantile (Wilson-Hilferty; within 0.1 % for dof >= 30) for probability p.
double chiSquareQuantile(double p, double dof);

}  // namespace test
}  // namespace agri_fly
