#pragma once
// The simulated vehicle on an integer tick grid: dynamics, IMU, GPS and contact events. The ROS
// node (quadcopter_sim) only moves data between this and topics; everything that decides what
// happens at which tick lives here, so it can be tested without a roscore.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "agri_fly/common/part.h"
#include "agri_fly/common/tick_clock.h"
#include "agri_fly/dynamics/quadcopter_dynamics.h"
#include "agri_fly/sensors/gps_model.h"
#include "agri_fly/sensors/imu_model.h"
#include "agri_fly/wind/wind_field.h"

namespace agri_fly {

struct SimulatorParams {
  double physics_step_s = 0.001;   ///< the base tick; <= 1 ms
  double control_rate_hz = 500.0;  ///< ground truth and rotor commands run at this rate
  std::uint64_t seed = 1;          ///< all sensor noise derives from it
  Eigen::Vector3d initial_position_m = Eigen::Vector3d::Zero();  ///< z is raised to the landing gear
  double initial_yaw_rad = 0.0;
  double hard_landing_speed_mps = 1.0;  ///< ground contacts faster than this are collisions

  std::string validate() const;
};

/// Something the vehicle touched.
struct ContactEvent {
  double stamp_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< vehicle position
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  double penetration_m = 0.0;
  PartId part_id = kNoPart;  ///< kNoPart for the ground
  std::uint32_t plant_id = 0;
  PartType part_type = PartType::kGround;
};

/// What the scene says about a vehicle sphere; supplied by whoever owns the scene.
struct ObstacleContact {
  PartId part_id = kNoPart;
  std::uint32_t plant_id = 0;
  PartType part_type = PartType::kTrunk;
  double penetration_m = 0.0;
};
using ObstacleQuery = std::function<std::optional<ObstacleContact>(const Eigen::Vector3d& center_m, double radius_m)>;

/// The measurements and events of one tick.
struct TickOutputs {
  std::int64_t tick = 0;
  double stamp_s = 0.0;
  bool control_tick = false;       ///< ground truth is published and a rotor command is due
  std::optional<ImuSample> imu;
  bool gps_tick = false;           ///< a fix was due (it may still be missing: dropout)
  std::optional<GpsFix> gps;
  std::vector<ContactEvent> contacts;
};

class VehicleSimulator {
 public:
  VehicleSimulator(const AirframeParams& airframe, const DynamicsParams& dynamics, const ImuParams& imu,
                   const GpsParams& gps, const SimulatorParams& params);

  /// The wind the vehicle flies in (docs/wind.md); params.off() (the default) is still air.
  /// Throws std::invalid_argument for invalid params.
  void setWind(const WindParams& params);
  /// The wind at the vehicle over the last tick (world) [m/s]; zero in still air.
  Eigen::Vector3d wind_mps() const { return dynamics_.windVelocity_mps(); }
  const std::optional<WindField>& wind() const { return wind_; }

  /// Reports obstacle contacts (e.g. the scene's sphere-vs-woody query). Optional.
  void setObstacleQuery(ObstacleQuery query) { obstacle_query_ = std::move(query); }
  /// Where the GPS model asks whether a satellite is hidden (gps.canopy; e.g. the scene's ray cast).
  void setGpsSkyOcclusion(SkyOcclusionQuery query) { gps_.setSkyOcclusion(std::move(query)); }

  /// The outputs of the current tick. Call exactly once per tick, before step().
  TickOutputs sample();
  /// Rotor speed commands [rad/s] held until the next command.
  void setRotorCommand(const Eigen::VectorXd& commands_radps) { dynamics_.setRotorSpeedCommands(commands_radps); }
  /// Advances the physics by one tick.
  void step();

  std::int64_t tick() const { return tick_; }
  double time_s() const { return clock_.toSeconds(tick_); }
  const TickClock& clock() const { return clock_; }
  const QuadcopterDynamics& dynamics() const { return dynamics_; }
  const RigidBodyState& state() const { return dynamics_.state(); }
  /// Total rotor spin angle since start [rad], for visualising the propellers.
  const Eigen::VectorXd& rotorAngles_rad() const { return rotor_angles_rad_; }
  const ImuModel& imu() const { return imu_; }
  const GpsModel& gps() const { return gps_; }
  const SimulatorParams& params() const { return params_; }

 private:
  SimulatorParams params_;
  TickClock clock_;
  QuadcopterDynamics dynamics_;
  ImuModel imu_;
  GpsModel gps_;
  ObstacleQuery obstacle_query_;
  std::optional<WindField> wind_;
  std::int64_t tick_ = 0;
  std::int64_t last_imu_tick_ = -1;
  double max_impact_since_sample_mps_ = 0.0;
  bool in_obstacle_contact_ = false;
  Eigen::VectorXd rotor_angles_rad_;
};

}  // namespace agri_fly
