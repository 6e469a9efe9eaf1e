#pragma once
// The mission state machine: wait for the estimator -> take off -> fly the waypoints (as goals for
// the planner) -> land, aborting on collision, timeout, estimator divergence or planner failure.
// It runs on a fixed tick schedule and decides only from stamped inputs, so a mission replays
// identically; the node publishes what each tick returns.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agri_fly/common/estimator_health.h"
#include "agri_fly/common/polynomial_trajectory.h"
#include "agri_fly/common/rigid_body_state.h"
#include "agri_fly/mission/mission_spec.h"
#include "agri_fly/mission/route_planner.h"

namespace agri_fly {

enum class MissionPhase { kWaitingForEstimator, kTakingOff, kFlying, kLanding, kLanded, kAborted };
const char* missionPhaseName(MissionPhase phase);

/// Why a mission ended (report.json `end_reason`; docs/mission.md).
enum class MissionEndCode {
  kNone,               ///< still running
  kCompleted,          ///< every waypoint reached, landed
  kCollision,          ///< touched the scene
  kEstimatorDiverged,
  kTimeLimit,
  kPlannerExhausted,   ///< the planner's recovery (brake, scan, back off) found no way on
  kPlannerFailure,     ///< too many frames in a row without a plan (a planner without recovery)
  kLandingTimeout,     ///< the landing did not finish within landing_timeout_s of its planned end
};
const char* missionEndCodeName(MissionEndCode code);

struct MissionManagerParams {
  double tick_rate_hz = 10.0;          ///< decisions per second (on TickClock's schedule)
  double estimator_settle_s = 1.0;     ///< the estimator must be ok this long before take-off
  double spool_up_s = 0.5;             ///< Agri-fly: spool-up 0.5 s (docs/references.md)
  double takeoff_speed_mps = 1.0;      ///< peak climb speed of the take-off quintic
  double hover_s = 3.0;                ///< Agri-fly: hover 3 s after take-off (docs/references.md)
  double plan_latency_s = 0.02;        ///< trajectories start this long after the tick that made them
  double ground_height_m = 0.0;
  double landing_gear_height_m = 0.0;  ///< base_link height above the ground at rest
  /// Slower than this after the landing, with the estimate within 0.1 m plus 3 of its vertical
  /// standard deviations of the ground (gear included) = landed [m/s].
  double landed_speed_mps = 0.15;
  int max_consecutive_fallbacks = 60;  ///< planner frames in a row without a plan before aborting (2 s at 30 Hz)
  double yaw_tolerance_rad = 0.26;     ///< a waypoint with a yaw is reached within this of it too (15 deg)
  /// A landing not finished this long after its trajectory's end [s] ends the mission (aborted,
  /// reason landing_timeout): a vehicle that cannot settle must not keep the run going for ever.
  double landing_timeout_s = 15.0;

  std::string validate() const;
};

/// What the mission sees at one of its ticks.
struct MissionInputs {
  double stamp_s = 0.0;
  RigidBodyState estimate;
  /// The estimate's vertical standard deviation [m] (0: exact): under a canopy GPS the height can
  /// be off by tens of centimetres, and a vehicle resting on the ground must still count as landed.
  double height_stddev_m = 0.0;
  EstimatorHealth health = EstimatorHealth::kInitialising;
  int collisions = 0;                 ///< total collisions reported so far
  std::string last_collision;         ///< what was hit, for the abort reason
  int consecutive_planner_fallbacks = 0;
  bool planner_exhausted = false;     ///< the planner says its recovery found no way on
};

/// What the mission does at one tick.
struct MissionCommand {
  MissionPhase phase = MissionPhase::kWaitingForEstimator;
  std::optional<Eigen::Vector3d> goal_m;        ///< the planner's goal (none: the planner idles)
  std::optional<double> goal_yaw_rad;
  std::optional<PolynomialTrajectory> trajectory;  ///< take-off or landing, published directly
  bool capture = false;                          ///< data cameras record now
  int waypoint_index = -1;                       ///< the waypoint being flown to (-1: none)
  std::string status;                            ///< one line for mission/status
};

class MissionManager {
 public:
  MissionManager(const MissionSpec& spec, const MissionManagerParams& params);

  /// Routes each leg round the rows (inserted goals) from the take-off point on; optional.
  void setRoutePlanner(std::shared_ptr<const RoutePlanner> planner) { route_planner_ = std::move(planner); }
  /// The goals inserted before each waypoint (empty until take-off, or without a route planner).
  const std::vector<std::vector<Eigen::Vector3d>>& routeLegs() const { return legs_; }
  /// Why the route could not be planned ("" when it was, or none was asked for).
  const std::string& routeProblem() const { return route_problem_; }
  /// Inserted goals passed so far.
  int intermediateGoalsPassed() const { return intermediate_passed_; }

  /// Advances the state machine; call once per mission tick in time order.
  MissionCommand tick(const MissionInputs& in);

  MissionPhase phase() const { return phase_; }
  bool finished() const { return phase_ == MissionPhase::kLanded || phase_ == MissionPhase::kAborted; }
  bool succeeded() const { return phase_ == MissionPhase::kLanded && abort_reason_.empty(); }
  int waypointsReached() const { return waypoints_reached_; }
  const std::string& abortReason() const { return abort_reason_; }
  /// Why the mission ended (kNone while it runs).
  MissionEndCode endCode() const { return succeeded() ? MissionEndCode::kCompleted : end_code_; }
  double startTime() const { return start_s_; }
  const MissionSpec& spec() const { return spec_; }

 private:
  MissionCommand landFrom(const MissionInputs& in, const std::string& why);
  PolynomialTrajectory landingTrajectory(const RigidBodyState& from, double start_s) const;

  MissionSpec spec_;
  MissionManagerParams params_;
  MissionPhase phase_ = MissionPhase::kWaitingForEstimator;
  double ok_since_s_ = -1.0;
  double start_s_ = -1.0;
  double takeoff_done_s_ = 0.0;
  double landing_end_s_ = 0.0;
  bool landing_planned_ = false;  ///< the landing trajectory has been sent (one tick after the goal went)
  double hold_until_s_ = -1.0;
  int current_ = 0;
  int waypoints_reached_ = 0;
  Eigen::Vector3d start_position_m_ = Eigen::Vector3d::Zero();
  std::string abort_reason_;
  std::shared_ptr<const RoutePlanner> route_planner_;
  std::vector<std::vector<Eigen::Vector3d>> legs_;
  std::string route_problem_;
  int intermediate_passed_ = 0;
  MissionEndCode end_code_ = MissionEndCode::kNone;
  bool landing_after_abort_ = false;
};

}  // namespace agri_fly
