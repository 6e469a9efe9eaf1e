#include "agri_fly/mission/mission_manager.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "agri_fly/common/rotation.h"

namespace agri_fly {

const char* missionPhaseName(MissionPhase phase) {
  switch (phase) {
    case MissionPhase::kWaitingForEstimator: return "waiting_for_estimator";
    case MissionPhase::kTakingOff: return "taking_off";
    case MissionPhase::kFlying: return "flying";
    case MissionPhase::kLanding: return "landing";
    case MissionPhase::kLanded: return "landed";
    case MissionPhase::kAborted: return "aborted";
  }
  return "unknown";
}

const char* missionEndCodeName(MissionEndCode code) {
  switch (code) {
    case MissionEndCode::kNone: return "none";
    case MissionEndCode::kCompleted: return "completed";
    case MissionEndCode::kCollision: return "collision";
    case MissionEndCode::kEstimatorDiverged: return "estimator_diverged";
    case MissionEndCode::kTimeLimit: return "time_limit";
    case MissionEndCode::kLandingTimeout: return "landing_timeout";
    case MissionEndCode::kPlannerExhausted: return "planner_exhausted";
    case MissionEndCode::kPlannerFailure: return "planner_failure";
  }
  return "unknown";
}

std::string MissionManagerParams::validate() const {
  if (!(tick_rate_hz > 0.0)) return "tick_rate_hz: must be positive";
  if (!(estimator_settle_s >= 0.0) || !(spool_up_s >= 0.0) || !(hover_s >= 0.0)) return "durations must be >= 0";
  if (!(takeoff_speed_mps > 0.0)) return "takeoff_speed_mps: must be positive";
  if (!(plan_latency_s >= 0.0)) return "plan_latency_s: must be >= 0";
  if (!(landed_speed_mps > 0.0)) return "landed_speed_mps: must be positive";
  if (max_consecutive_fallbacks < 1) return "max_consecutive_fallbacks: must be >= 1";
  if (!(landing_timeout_s > 0.0)) return "landing_timeout_s: must be positive";
  if (!(yaw_tolerance_rad > 0.0 && yaw_tolerance_rad <= M_PI)) return "yaw_tolerance_deg: must be in (0, 180]";
  return "";
}

MissionManager::MissionManager(const MissionSpec& spec, const MissionManagerParams& params)
    : spec_(spec), params_(params) {
  const std::string a = spec_.validate(), b = params_.validate();
  if (!a.empty()) throw std::invalid_argument("mission: " + a);
  if (!b.empty()) throw std::invalid_argument("mission manager: " + b);
}

PolynomialTrajectory MissionManager::landingTrajectory(const RigidBodyState& from, double start_s) const {
  // Come to rest above where we are (Hermite from the current state), then descend at the
  // landing speed to slightly below the resting height so the vehicle settles on its gear.
  TrajectoryPoint a;
  a.position_m = from.position_m;
  a.velocity_mps = from.velocity_mps;
  a.yaw_rad = yawOf(from.attitude);
  const double speed = from.velocity_mps.norm();
  const double stop_s = std::max(1.0, 2.0 * speed);  // ~1 m/s^2 average deceleration
  TrajectoryPoint b;
  b.position_m = from.position_m + from.velocity_mps * (stop_s / 2.0);
  b.yaw_rad = a.yaw_rad;
  const Eigen::Vector3d bottom(b.position_m.x(), b.position_m.y(),
                               params_.ground_height_m + params_.landing_gear_height_m - 0.15);
  const double descent = std::max(0.0, b.position_m.z() - bottom.z());
  std::vector<PolynomialSegment> segments{PolynomialTrajectory::quinticHermite(a, b, stop_s)};
  segments.push_back(PolynomialTrajectory::quinticRestToRest(b.position_m, bottom, b.yaw_rad, b.yaw_rad,
                                                             std::max(1.0, 1.875 * descent / spec_.landing_speed_mps)));
  return PolynomialTrajectory(start_s, std::move(segments));
}

// Landing takes two ticks. This one withdraws the planner's goal; the planner may still answer
// frames taken before it learns that, and a plan it sends after our landing trajectory would
// replace it (the newest plan wins). The next tick sends the landing trajectory: by then every
// plan for the old goal has reached the controller (the lockstep contract: frames are answered
// within 20 ms, goals take effect within 50 ms, ticks are 100 ms apart).
MissionCommand MissionManager::landFrom(const MissionInputs& in, const std::string& why) {
  (void)in;
  MissionCommand c;
  landing_planned_ = false;
  landing_end_s_ = std::numeric_limits<double>::infinity();
  phase_ = MissionPhase::kLanding;
  c.status = why;
  return c;
}

MissionCommand MissionManager::tick(const MissionInputs& in) {
  MissionCommand c;
  if (finished()) {
    c.phase = phase_;
    c.status = succeeded() ? "landed" : "aborted: " + abort_reason_;
    return c;
  }
  const bool airborne = phase_ == MissionPhase::kTakingOff || phase_ == MissionPhase::kFlying;
  // Abort rules, in order of severity.
  std::string abort;
  MissionEndCode code = MissionEndCode::kNone;
  if (in.collisions > 0 && phase_ != MissionPhase::kWaitingForEstimator) {
    abort = "collision" + (in.last_collision.empty() ? std::string() : " with " + in.last_collision);
    code = MissionEndCode::kCollision;
  } else if (in.health == EstimatorHealth::kDiverged && phase_ != MissionPhase::kWaitingForEstimator) {
    abort = "estimator diverged";
    code = MissionEndCode::kEstimatorDiverged;
  } else if (start_s_ >= 0.0 && in.stamp_s - start_s_ > spec_.time_limit_s) {
    abort = "time limit of " + std::to_string(static_cast<int>(spec_.time_limit_s)) + " s reached";
    code = MissionEndCode::kTimeLimit;
  } else if (phase_ == MissionPhase::kFlying && in.planner_exhausted) {
    abort = "planner recovery exhausted: braked, scanned and backed off without finding a way on to waypoint " +
            std::to_string(current_ + 1);
    code = MissionEndCode::kPlannerExhausted;
  } else if (phase_ == MissionPhase::kFlying && in.consecutive_planner_fallbacks >= params_.max_consecutive_fallbacks) {
    abort = "planner failure: no collision-free plan for " + std::to_string(in.consecutive_planner_fallbacks) +
            " frames";
    code = MissionEndCode::kPlannerFailure;
  }
  if (!abort.empty() && abort_reason_.empty()) {
    abort_reason_ = abort;
    end_code_ = code;
    if (airborne && in.collisions == 0) {
      // A safe abort: stop and land where we are.
      landing_after_abort_ = true;
      MissionCommand land = landFrom(in, "aborting (" + abort + "): landing");
      land.phase = phase_;
      return land;
    }
    phase_ = MissionPhase::kAborted;
    c.phase = phase_;
    c.status = "aborted: " + abort;
    return c;
  }

  switch (phase_) {
    case MissionPhase::kWaitingForEstimator: {
      if (in.health != EstimatorHealth::kOk) {
        ok_since_s_ = -1.0;
        c.status = "waiting for the estimator";
        break;
      }
      if (ok_since_s_ < 0.0) ok_since_s_ = in.stamp_s;
      if (in.stamp_s - ok_since_s_ < params_.estimator_settle_s) {
        c.status = "estimator ok, settling";
        break;
      }
      start_s_ = in.stamp_s;
      start_position_m_ = in.estimate.position_m;
      const double yaw = yawOf(in.estimate.attitude);
      const Eigen::Vector3d top = start_position_m_ + Eigen::Vector3d(0, 0, spec_.takeoff_altitude_m);
      const double t0 = in.stamp_s + params_.plan_latency_s + params_.spool_up_s;
      const double climb = std::max(1.0, 1.875 * spec_.takeoff_altitude_m / params_.takeoff_speed_mps);
      std::vector<PolynomialSegment> segments{
          PolynomialTrajectory::quinticRestToRest(start_position_m_, top, yaw, yaw, climb)};
      if (params_.hover_s > 0.0)
        segments.push_back(PolynomialTrajectory::quinticRestToRest(top, top, yaw, yaw, params_.hover_s));
      PolynomialTrajectory takeoff(t0, std::move(segments));
      if (route_planner_) {
        MissionRoute route = route_planner_->routeMission(spec_, top);
        route_problem_ = route.problem;
        legs_ = std::move(route.legs);
      }
      takeoff_done_s_ = takeoff.endTime();
      c.trajectory = std::move(takeoff);
      phase_ = MissionPhase::kTakingOff;
      c.status = "taking off";
      break;
    }
    case MissionPhase::kTakingOff:
      if (in.stamp_s < takeoff_done_s_) {
        c.status = "taking off";
        break;
      }
      phase_ = MissionPhase::kFlying;
      [[fallthrough]];
    case MissionPhase::kFlying: {
      const MissionWaypoint& w = spec_.waypoints[current_];
      bool reached = (in.estimate.position_m - w.position_m).norm() < spec_.acceptance_radius_m;
      if (reached && w.yaw_rad)
        reached = std::abs(std::remainder(yawOf(in.estimate.attitude) - *w.yaw_rad, 2.0 * M_PI)) < params_.yaw_tolerance_rad;
      if (reached && hold_until_s_ < 0.0) hold_until_s_ = in.stamp_s + w.hold_s;
      if (reached && in.stamp_s >= hold_until_s_) {
        ++waypoints_reached_;
        ++current_;
        hold_until_s_ = -1.0;
        if (current_ == static_cast<int>(spec_.waypoints.size())) {
          MissionCommand land = landFrom(in, "all waypoints reached: landing");
          land.phase = phase_;
          return land;
        }
      }
      const MissionWaypoint& next = spec_.waypoints[current_];
      c.goal_m = next.position_m;
      // Goals the route inserted before this waypoint (round a row end, through a gap), passed
      // within their acceptance.
      if (current_ < static_cast<int>(legs_.size())) {
        std::vector<Eigen::Vector3d>& leg = legs_[current_];
        const double accept = route_planner_ ? route_planner_->params().intermediate_acceptance_m : 1.0;
        while (!leg.empty() && (in.estimate.position_m - leg.front()).norm() < accept) {
          leg.erase(leg.begin());
          ++intermediate_passed_;
        }
        if (!leg.empty()) c.goal_m = leg.front();
      }
      c.goal_yaw_rad = next.yaw_rad;
      c.capture = next.capture;
      c.waypoint_index = current_;
      c.status = "flying to waypoint " + std::to_string(current_ + 1) + " of " +
                 std::to_string(spec_.waypoints.size());
      break;
    }
    case MissionPhase::kLanding: {
      if (!landing_planned_) {
        PolynomialTrajectory land = landingTrajectory(in.estimate, in.stamp_s + params_.plan_latency_s);
        landing_end_s_ = land.endTime();
        c.trajectory = std::move(land);
        landing_planned_ = true;
        c.status = landing_after_abort_ ? "aborting: landing" : "landing";
        break;
      }
      // Near the ground as far as the estimate can tell: a vehicle at rest on the ground whose
      // height estimate is off (multipath under a canopy) has landed all the same.
      const double height_tolerance_m = 0.1 + 3.0 * std::max(0.0, in.height_stddev_m);
      const bool low =
          in.estimate.position_m.z() < params_.ground_height_m + params_.landing_gear_height_m + height_tolerance_m;
      if (in.stamp_s > landing_end_s_ - 0.5 && low && in.estimate.velocity_mps.norm() < params_.landed_speed_mps) {
        phase_ = landing_after_abort_ ? MissionPhase::kAborted : MissionPhase::kLanded;
        c.status = landing_after_abort_ ? "aborted: " + abort_reason_ + " (landed safely)" : "landed";
      } else if (in.stamp_s > landing_end_s_ + params_.landing_timeout_s) {
        // Ends an earlier abort too: its reason is kept, the landing's failure added.
        std::ostringstream why;
        why << "landing not finished " << params_.landing_timeout_s << " s after its planned end ("
            << in.estimate.position_m.z() - params_.ground_height_m << " m above the ground, "
            << in.estimate.velocity_mps.norm() << " m/s)";
        abort_reason_ = abort_reason_.empty() ? why.str() : abort_reason_ + "; " + why.str();
        if (end_code_ == MissionEndCode::kNone) end_code_ = MissionEndCode::kLandingTimeout;
        phase_ = MissionPhase::kAborted;
        c.status = "aborted: " + abort_reason_;
      } else {
        c.status = landing_after_abort_ ? "aborting: landing" : "landing";
      }
      break;
    }
    case MissionPhase::kLanded:
    case MissionPhase::kAborted:
      break;
  }
  c.phase = phase_;
  return c;
}

}  // namespace agri_fly
