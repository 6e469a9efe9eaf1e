#pragma once
// The receding-horizon layer around a single-frame planner: one plan per depth frame, started
// from the previous reference (continuity), in the camera frame of the frame's pose, with the
// goal scheduled by stamp, the mission's speeds, a yaw policy (look where you fly, turn in place
// when the goal is out of view, honour a waypoint's yaw) and a recovery sequence when nothing is
// collision-free (brake, scan, back off along the flown path, then give up with a reason).
// ROS-free; the depth_planner node only converts messages. Deterministic for a seed.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/mission/mission_spec.h"
#include "agri_fly/planning/depth_pyramid_planner.h"

namespace agri_fly {

/// The yaw policy's settings.
struct YawPolicyParams {
  bool enabled = true;                  ///< false: publish no yaw (the controller keeps its own)
  double max_yaw_rate_radps = 1.0;      ///< peak yaw rate of a turn [rad/s]
  double min_turn_duration_s = 0.6;     ///< shortest yaw quintic (limits the yaw acceleration) [s]
  double goal_min_distance_m = 0.5;     ///< horizontally nearer than this: the waypoint's yaw, or keep [m]
  /// Goal bearing this far off the camera axis: stop and turn in place first [rad]. Default
  /// 35 deg, inside the depth camera's half field of view (43.5 deg for a D455).
  double turn_in_place_rad = 0.61;
  double turn_in_place_max_speed_mps = 0.3;  ///< faster than this: brake before turning [m/s]
  std::string validate() const;
};

/// What the replanner does when no collision-free plan is found.
struct RecoveryParams {
  int brake_frames = 10;            ///< frames braking before scanning
  int scan_frames = 45;             ///< frames turning to look around (each way half of it)
  double scan_angle_rad = 0.6;      ///< how far the scan turns either side of the goal bearing [rad]
  double back_off_distance_m = 1.5; ///< how far back along the flown path [m]
  double back_off_speed_mps = 0.5;  ///< mean speed of the back-off [m/s]
  int max_attempts = 3;             ///< brake-scan-back-off rounds before giving up
  std::string validate() const;
};

struct ReplannerParams {
  double plan_latency_s = 0.02;          ///< a plan starts this long after its frame [s]
  double goal_latency_s = 0.05;          ///< a goal stamped t applies to frames >= t + this [s]
  double divergence_threshold_m = 0.5;   ///< reference this far from the vehicle: restart from it [m]
  YawPolicyParams yaw;
  RecoveryParams recovery;
  std::string validate() const;
};

/// One depth frame and the estimate at its stamp.
struct ReplannerFrame {
  std::uint64_t stamp_ns = 0;
  RigidBodyState body;       ///< estimate at stamp (world)
  DepthImageView depth;      ///< may be empty: then the frame is answered with the fallback
  PinholeIntrinsics intrinsics;  ///< from the frame's camera_info (the default is a D455-like camera)
  std::string input_problem; ///< why the depth is unusable ("" when fine)
  std::function<bool()> stop;  ///< optional: polled by the search, true ends it early (wall-clock caps)
};

/// What the replanner answers one frame with.
struct ReplannerOutput {
  bool has_goal = false;              ///< false: no goal, nothing to fly (trajectory empty)
  PolynomialTrajectory trajectory;    ///< world frame, starts at stamp + plan latency
  bool fallback = false;              ///< nothing collision-free was found this frame
  std::string behaviour;              ///< plan, turn_in_place, brake, scan, back_off, exhausted
  std::string reason;                 ///< why the fallback (empty on a plan)
  bool started_from_odometry = false;
  PlanResult plan;                    ///< the single-frame planner's result (camera frame)
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  PlannerStartState start;            ///< in the camera frame
};

/// A C++ planner the depth_planner node can load instead of the built-in one (pluginlib class of
/// base agri_fly::Planner; docs/planner_interface.md). Called from one thread, frames in time order.
class Planner {
 public:
  virtual ~Planner() = default;
  /// Called once before the first frame. Throws std::invalid_argument for unusable settings.
  virtual void configure(const DepthPyramidPlannerParams& planner, const ReplannerParams& replanner,
                         const Eigen::Isometry3d& base_from_camera, std::uint64_t seed) = 0;
  /// The mission the goals come from (speeds, waypoint yaws); optional.
  virtual void setMission(const MissionSpec& mission) = 0;
  /// A goal stamped stamp_ns [world, m]; nullopt withdraws the goal.
  virtual void addGoal(std::uint64_t stamp_ns, const std::optional<Eigen::Vector3d>& goal_m) = 0;
  /// Whether a frame stamped frame_stamp_ns will have a goal (then it needs the estimate at its
  /// stamp; without one the node answers it at once, estimate or not).
  virtual bool hasGoal(std::uint64_t frame_stamp_ns) const = 0;
  /// Answers one frame.
  virtual ReplannerOutput plan(const ReplannerFrame& frame) = 0;
  /// The single-frame planner, for visualisation (may be null).
  virtual const DepthPyramidPlanner* depthPlanner() const { return nullptr; }
};

/// Whether a goal is in force at a frame: the newest scheduled goal effective by then, else `current`.
inline bool goalInForce(const std::map<std::uint64_t, std::optional<Eigen::Vector3d>>& scheduled, bool current,
                        std::uint64_t frame_stamp_ns) {
  auto it = scheduled.upper_bound(frame_stamp_ns);
  return it == scheduled.begin() ? current : std::prev(it)->second.has_value();
}

/// The built-in planner: DepthPyramidPlanner in the receding-horizon layer.
class Replanner : public Planner {
 public:
  Replanner() = default;
  /// Same as default-constructing and configure().
  Replanner(const DepthPyramidPlannerParams& planner, const ReplannerParams& params,
            const Eigen::Isometry3d& base_from_camera, std::uint64_t seed);
  void configure(const DepthPyramidPlannerParams& planner, const ReplannerParams& params,
                 const Eigen::Isometry3d& base_from_camera, std::uint64_t seed) override;
  void setMission(const MissionSpec& mission) override;
  void addGoal(std::uint64_t stamp_ns, const std::optional<Eigen::Vector3d>& goal_m) override;
  bool hasGoal(std::uint64_t frame_stamp_ns) const override { return goalInForce(goals_, has_goal_, frame_stamp_ns); }
  ReplannerOutput plan(const ReplannerFrame& frame) override;
  const DepthPyramidPlanner* depthPlanner() const override { return planner_.get(); }

  /// The yaw [rad] a plan from `position_m` turns toward: the goal's bearing, or near the goal
  /// the waypoint's yaw (or `current_yaw_rad` when it has none).
  double desiredYaw(const Eigen::Vector3d& position_m, double current_yaw_rad) const;
  /// A yaw quintic over [0, T] [rad] from (yaw, rate, acceleration) to rest at target (unwrapped
  /// to the nearest turn), lasting long enough for the rate limit, at most max_duration_s.
  std::vector<double> yawTurn(double yaw0_rad, double rate0_radps, double accel0_radps2, double target_rad,
                              double& duration_s) const;

 private:
  void selectGoal(std::uint64_t frame_stamp_ns);
  void applyMissionSpeed();
  PolynomialTrajectory holdAndTurn(const PlannerStartState& start_world, double start_time_s, double yaw0,
                                   double rate0, double accel0, double target_yaw, bool brake) const;
  /// A rest-to-rest retrace of the flown path (drops the breadcrumbs beyond its end), or none.
  std::optional<PolynomialTrajectory> backOff(const PlannerStartState& start_world, double start_time_s, double yaw0);

  std::unique_ptr<DepthPyramidPlanner> planner_;
  ReplannerParams params_;
  Eigen::Isometry3d base_from_camera_ = Eigen::Isometry3d::Identity();
  std::uint64_t seed_ = 1;
  std::optional<MissionSpec> mission_;
  std::map<std::uint64_t, std::optional<Eigen::Vector3d>> goals_;  ///< by effective stamp [ns]
  bool has_goal_ = false;
  Eigen::Vector3d goal_m_ = Eigen::Vector3d::Zero();
  std::optional<double> goal_yaw_rad_;
  PolynomialTrajectory previous_;
  std::deque<Eigen::Vector3d> flown_;  ///< positions every ~0.1 m, newest last (world)
  int consecutive_fallbacks_ = 0;
  int attempts_ = 0;
  std::optional<PolynomialTrajectory> recovery_;  ///< a back-off under way
  bool turning_in_place_ = false;
};

}  // namespace agri_fly
