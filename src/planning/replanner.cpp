#include "agri_fly/planning/replanner.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "agri_fly/common/random.h"
#include "agri_fly/common/rotation.h"

namespace agri_fly {

namespace {

constexpr double kBreadcrumbSpacingM = 0.1;
constexpr std::size_t kMaxBreadcrumbs = 300;  // 30 m of flown path

// The yaw acceleration of a trajectory at t [rad/s^2] (0 outside it or without yaw).
double yawAcceleration(const PolynomialTrajectory& trajectory, double t_s) {
  double tau = t_s - trajectory.startTime();
  if (trajectory.empty() || tau < 0 || tau >= trajectory.duration()) return 0.0;
  for (const PolynomialSegment& s : trajectory.segments()) {
    if (tau <= s.duration_s) return s.yaw_coefficients.empty() ? 0.0 : evaluatePolynomial(s.yaw_coefficients, tau, 2);
    tau -= s.duration_s;
  }
  return 0.0;
}

// p(t + t0) as ascending coefficients, from those of p(t) (Taylor shift).
std::vector<double> shifted(const std::vector<double>& c, double t0) {
  std::vector<double> out(c.size(), 0.0);
  for (std::size_t k = 0; k < c.size(); ++k) {
    double binom = 1.0, power = 1.0;  // C(k, j) t0^(k - j), j from k down to 0
    for (std::size_t j = k + 1; j-- > 0;) {
      out[j] += c[k] * binom * power;
      binom = binom * static_cast<double>(j) / static_cast<double>(k - j + 1);
      power *= t0;
    }
  }
  return out;
}

// One segment with a yaw that settles before the position does: split into the turn and the
// rest (yaw held at the target).
std::vector<PolynomialSegment> withYaw(const PolynomialSegment& position, const std::vector<double>& yaw,
                                       double yaw_duration_s) {
  if (!(yaw_duration_s < position.duration_s - 1e-6)) {
    PolynomialSegment s = position;
    s.yaw_coefficients = yaw;
    return {s};
  }
  PolynomialSegment first = position, second = position;
  first.duration_s = yaw_duration_s;
  first.yaw_coefficients = yaw;
  second.duration_s = position.duration_s - yaw_duration_s;
  for (int axis = 0; axis < 3; ++axis)
    second.position_coefficients[axis] = shifted(position.position_coefficients[axis], yaw_duration_s);
  second.yaw_coefficients = {evaluatePolynomial(yaw, yaw_duration_s, 0)};
  return {first, second};
}

}  // namespace

std::string YawPolicyParams::validate() const {
  if (!(max_yaw_rate_radps > 0) || !std::isfinite(max_yaw_rate_radps)) return "max_yaw_rate_radps: must be finite and > 0";
  if (!(min_turn_duration_s > 0) || !std::isfinite(min_turn_duration_s)) return "min_turn_duration_s: must be finite and > 0";
  if (!(goal_min_distance_m >= 0) || !std::isfinite(goal_min_distance_m)) return "yaw_goal_min_distance_m: must be finite and >= 0";
  if (!(turn_in_place_rad > 0 && turn_in_place_rad <= M_PI)) return "turn_in_place_deg: must be in (0, 180]";
  if (!(turn_in_place_max_speed_mps > 0) || !std::isfinite(turn_in_place_max_speed_mps))
    return "turn_in_place_max_speed_mps: must be finite and > 0";
  return "";
}

std::string RecoveryParams::validate() const {
  if (brake_frames < 1) return "recovery_brake_frames: must be >= 1";
  if (scan_frames < 0) return "recovery_scan_frames: must be >= 0";
  if (!(scan_angle_rad >= 0 && scan_angle_rad <= M_PI)) return "recovery_scan_angle_deg: must be in [0, 180]";
  if (!(back_off_distance_m >= 0) || !std::isfinite(back_off_distance_m)) return "recovery_back_off_m: must be finite and >= 0";
  if (!(back_off_speed_mps > 0) || !std::isfinite(back_off_speed_mps)) return "recovery_back_off_speed_mps: must be finite and > 0";
  if (max_attempts < 1) return "recovery_max_attempts: must be >= 1";
  return "";
}

std::string ReplannerParams::validate() const {
  if (!(plan_latency_s >= 0) || !std::isfinite(plan_latency_s)) return "plan_latency_s: must be finite and >= 0";
  if (!(goal_latency_s >= 0) || !std::isfinite(goal_latency_s)) return "goal_latency_s: must be finite and >= 0";
  if (!(divergence_threshold_m > 0) || !std::isfinite(divergence_threshold_m)) return "divergence_threshold_m: must be finite and > 0";
  std::string why = yaw.validate();
  if (!why.empty()) return why;
  return recovery.validate();
}

Replanner::Replanner(const DepthPyramidPlannerParams& planner, const ReplannerParams& params,
                     const Eigen::Isometry3d& base_from_camera, std::uint64_t seed) {
  configure(planner, params, base_from_camera, seed);
}

void Replanner::configure(const DepthPyramidPlannerParams& planner, const ReplannerParams& params,
                          const Eigen::Isometry3d& base_from_camera, std::uint64_t seed) {
  const std::string why = params.validate();
  if (!why.empty()) throw std::invalid_argument("ReplannerParams: " + why);
  planner_ = std::make_unique<DepthPyramidPlanner>(planner);
  params_ = params;
  base_from_camera_ = base_from_camera;
  seed_ = seed;
}

void Replanner::setMission(const MissionSpec& mission) {
  mission_ = mission;
  applyMissionSpeed();
}

void Replanner::addGoal(std::uint64_t stamp_ns, const std::optional<Eigen::Vector3d>& goal_m) {
  const std::uint64_t effective = stamp_ns + static_cast<std::uint64_t>(std::llround(params_.goal_latency_s * 1e9));
  goals_[effective] = goal_m && goal_m->allFinite() ? goal_m : std::nullopt;
}

void Replanner::applyMissionSpeed() {
  if (!mission_ || !planner_) return;
  double speed = mission_->max_speed_mps;
  goal_yaw_rad_.reset();
  for (const MissionWaypoint& w : mission_->waypoints) {
    if ((w.position_m - goal_m_).norm() > 1e-6) continue;
    if (w.speed_mps > 0.0) speed = std::min(w.speed_mps, speed);
    goal_yaw_rad_ = w.yaw_rad;
  }
  planner_->setMaxSpeed(speed);
}

void Replanner::selectGoal(std::uint64_t frame_stamp) {
  auto it = goals_.upper_bound(frame_stamp);
  if (it == goals_.begin()) return;  // nothing in force yet: keep the current goal state
  --it;
  const bool had_goal = has_goal_;
  const Eigen::Vector3d old_goal = goal_m_;
  has_goal_ = it->second.has_value();
  if (has_goal_) {
    goal_m_ = *it->second;
    applyMissionSpeed();
    if (!had_goal || (goal_m_ - old_goal).norm() > 1e-6) {
      // A new goal is a fresh start for the recovery sequence.
      consecutive_fallbacks_ = 0;
      attempts_ = 0;
      recovery_.reset();
    }
  }
  goals_.erase(goals_.begin(), std::next(it));
}

double Replanner::desiredYaw(const Eigen::Vector3d& position_m, double current_yaw_rad) const {
  const Eigen::Vector2d to_goal = (goal_m_ - position_m).head<2>();
  if (to_goal.norm() > params_.yaw.goal_min_distance_m) return std::atan2(to_goal.y(), to_goal.x());
  return goal_yaw_rad_ ? *goal_yaw_rad_ : current_yaw_rad;
}

std::vector<double> Replanner::yawTurn(double yaw0, double rate0, double accel0, double target, double& T) const {
  const double turn = std::remainder(target - yaw0, 2.0 * M_PI);
  // A rest-ended quintic peaks at 1.875 turn / T (from rest); the initial rate carries on for a
  // while, so it counts as part of the turn.
  const double needed = 1.875 * std::abs(turn) / params_.yaw.max_yaw_rate_radps + 0.5 * std::abs(rate0) / params_.yaw.max_yaw_rate_radps;
  T = std::max(params_.yaw.min_turn_duration_s, needed);
  return quinticCoefficients(yaw0, rate0, accel0, yaw0 + turn, 0.0, 0.0, T);
}

PolynomialTrajectory Replanner::holdAndTurn(const PlannerStartState& s, double start_time_s, double yaw0, double rate0,
                                            double accel0, double target_yaw, bool brake) const {
  // Braking: the single-frame planner's rest-ending fallback, in the world frame.
  const MinJerkPrimitive stop = planner_->brakingTrajectory(s, Eigen::Vector3d(0, 0, -kGravity));
  PolynomialSegment position = transformedSegment(stop, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  double T_yaw = 0;
  const std::vector<double> yaw = brake ? quinticCoefficients(yaw0, rate0, accel0, yaw0 + 0.5 * rate0 * 0.5, 0, 0, 0.5)
                                        : yawTurn(yaw0, rate0, accel0, target_yaw, T_yaw);
  if (brake) T_yaw = 0.5;
  if (T_yaw > position.duration_s) {
    // Hold the final position while the turn completes.
    const Eigen::Vector3d end = stop.position(stop.duration());
    PolynomialSegment rest;
    rest.duration_s = T_yaw - position.duration_s;
    for (int axis = 0; axis < 3; ++axis) rest.position_coefficients[axis] = {end[axis]};
    std::vector<PolynomialSegment> segments = withYaw(position, yaw, position.duration_s);
    rest.yaw_coefficients = shifted(yaw, position.duration_s);
    segments.push_back(rest);
    PolynomialSegment settle;
    settle.duration_s = 0.1;
    for (int axis = 0; axis < 3; ++axis) settle.position_coefficients[axis] = {end[axis]};
    settle.yaw_coefficients = {evaluatePolynomial(yaw, T_yaw, 0)};
    segments.push_back(settle);
    return PolynomialTrajectory(start_time_s, std::move(segments));
  }
  return PolynomialTrajectory(start_time_s, withYaw(position, yaw, T_yaw));
}

std::optional<PolynomialTrajectory> Replanner::backOff(const PlannerStartState& s, double start_time_s, double yaw0) {
  if (flown_.size() < 2 || params_.recovery.back_off_distance_m <= 0) return std::nullopt;
  // The farthest breadcrumb back within the distance whose straight line stays on the flown
  // path (every crumb in between within 0.1 m of the line): space the vehicle has just flown.
  const Eigen::Vector3d here = s.position_m;
  std::optional<Eigen::Vector3d> target;
  std::size_t target_index = 0;
  double along = 0;
  Eigen::Vector3d previous = here;
  for (std::size_t i = flown_.size(); i-- > 0;) {
    along += (flown_[i] - previous).norm();
    previous = flown_[i];
    if (along > params_.recovery.back_off_distance_m) break;
    const Eigen::Vector3d line = flown_[i] - here;
    bool straight = line.norm() > 0.2;
    for (std::size_t j = i + 1; j < flown_.size() && straight; ++j) {
      const Eigen::Vector3d d = flown_[j] - here;
      const double t = std::clamp(d.dot(line) / line.squaredNorm(), 0.0, 1.0);
      straight = (d - t * line).norm() <= 0.1;
    }
    if (straight) {
      target = flown_[i];
      target_index = i;
    }
  }
  if (!target || s.velocity_mps.norm() > 0.3) return std::nullopt;
  // What lies beyond the target is where the vehicle is stuck: a later back-off goes further back.
  flown_.erase(flown_.begin() + static_cast<std::ptrdiff_t>(target_index) + 1, flown_.end());
  const double distance = (*target - here).norm();
  const double T = std::max(1.0, 1.875 * distance / params_.recovery.back_off_speed_mps);
  return PolynomialTrajectory(start_time_s, {PolynomialTrajectory::quinticRestToRest(here, *target, yaw0, yaw0, T)});
}

ReplannerOutput Replanner::plan(const ReplannerFrame& frame) {
  ReplannerOutput out;
  selectGoal(frame.stamp_ns);
  const RigidBodyState& body = frame.body;
  const bool backing_off = recovery_ && static_cast<double>(frame.stamp_ns) * 1e-9 < recovery_->endTime();
  if (!backing_off && (flown_.empty() || (flown_.back() - body.position_m).norm() >= kBreadcrumbSpacingM)) {
    flown_.push_back(body.position_m);
    if (flown_.size() > kMaxBreadcrumbs) flown_.pop_front();
  }
  if (!has_goal_) {
    out.behaviour = "idle";
    return out;
  }
  out.has_goal = true;
  const double stamp_s = static_cast<double>(frame.stamp_ns) * 1e-9;
  const double start_time = stamp_s + params_.plan_latency_s;

  // Start from our own reference (continuity), unless there is none or it left the vehicle.
  PlannerStartState start_world;
  double yaw0 = yawOf(body.attitude), rate0 = 0.0, accel0 = 0.0;
  out.started_from_odometry = true;
  if (!previous_.empty()) {
    const TrajectoryPoint ref = previous_.evaluate(start_time);
    const Eigen::Vector3d predicted = body.position_m + body.velocity_mps * params_.plan_latency_s;
    if ((ref.position_m - predicted).norm() <= params_.divergence_threshold_m) {
      start_world.position_m = ref.position_m;
      start_world.velocity_mps = ref.velocity_mps;
      start_world.acceleration_mps2 = ref.acceleration_mps2;
      out.started_from_odometry = false;
      if (params_.yaw.enabled && !previous_.segments().front().yaw_coefficients.empty()) {
        yaw0 = ref.yaw_rad;
        rate0 = ref.yaw_rate_radps;
        accel0 = yawAcceleration(previous_, start_time);
      }
    }
  }
  if (out.started_from_odometry) {
    start_world.position_m = body.position_m + body.velocity_mps * params_.plan_latency_s;
    start_world.velocity_mps = body.velocity_mps;
    start_world.acceleration_mps2.setZero();
    recovery_.reset();
  }

  // The planning frame: the camera at the depth frame's pose.
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
  world_from_body.linear() = body.attitude.toRotationMatrix();
  world_from_body.translation() = body.position_m;
  out.world_from_camera = world_from_body * base_from_camera_;
  const Eigen::Matrix3d Rwc = out.world_from_camera.linear();
  const Eigen::Vector3d twc = out.world_from_camera.translation();
  PlannerStartState& start = out.start;
  start.position_m = Rwc.transpose() * (start_world.position_m - twc);
  start.velocity_mps = Rwc.transpose() * start_world.velocity_mps;
  start.acceleration_mps2 = Rwc.transpose() * start_world.acceleration_mps2;
  const Eigen::Vector3d gravity = Rwc.transpose() * Eigen::Vector3d(0, 0, -kGravity);
  const Eigen::Vector3d goal = Rwc.transpose() * (goal_m_ - twc);

  const double target_yaw = desiredYaw(start_world.position_m, yaw0);
  const double yaw_error = std::abs(std::remainder(target_yaw - yaw0, 2.0 * M_PI));
  const double speed = start_world.velocity_mps.norm();

  // A back-off under way runs to its end (it retraces flown space, which the image cannot show).
  if (recovery_ && start_time < recovery_->endTime() - 0.05) {
    out.trajectory = *recovery_;
    out.fallback = true;
    out.behaviour = "back_off";
    out.reason = "backing off along the flown path";
    previous_ = out.trajectory;
    return out;
  }
  recovery_.reset();

  // Look before flying: a goal well outside the view is turned to first, at a hover.
  const double hysteresis = turning_in_place_ ? 0.5 : 1.0;
  if (params_.yaw.enabled && yaw_error > hysteresis * params_.yaw.turn_in_place_rad) {
    turning_in_place_ = true;
    const bool brake = speed > params_.yaw.turn_in_place_max_speed_mps;
    out.trajectory = holdAndTurn(start_world, start_time, yaw0, rate0, accel0, target_yaw, brake);
    out.behaviour = brake ? "brake" : "turn_in_place";
    out.plan.trajectory = planner_->brakingTrajectory(start, gravity);
    previous_ = out.trajectory;
    return out;
  }
  turning_in_place_ = false;

  DepthImageView view = frame.input_problem.empty() ? frame.depth : DepthImageView{};
  out.plan = planner_->plan(view, frame.intrinsics, start, gravity, goal, Random::deriveSeed(seed_, frame.stamp_ns),
                            nullptr, frame.stop);
  if (!frame.input_problem.empty()) out.plan.fallback_reason = frame.input_problem;

  if (!out.plan.fallback) {
    consecutive_fallbacks_ = 0;
    attempts_ = 0;
    PolynomialSegment segment = transformedSegment(out.plan.trajectory, Rwc, twc);
    std::vector<PolynomialSegment> segments{segment};
    if (params_.yaw.enabled) {
      double T_yaw = 0;
      const std::vector<double> yaw = yawTurn(yaw0, rate0, accel0, target_yaw, T_yaw);
      segments = withYaw(segment, yaw, T_yaw);
    }
    out.trajectory = PolynomialTrajectory(start_time, std::move(segments));
    out.behaviour = "plan";
    previous_ = out.trajectory;
    return out;
  }

  // Nothing collision-free: brake, then scan around the goal's bearing, then back off.
  out.fallback = true;
  out.reason = out.plan.fallback_reason;
  ++consecutive_fallbacks_;
  const RecoveryParams& rp = params_.recovery;
  const int phase = consecutive_fallbacks_;
  if (attempts_ >= rp.max_attempts) {
    out.behaviour = "exhausted";
    out.trajectory = holdAndTurn(start_world, start_time, yaw0, rate0, accel0, yaw0, true);
  } else if (phase <= rp.brake_frames || speed > params_.yaw.turn_in_place_max_speed_mps) {
    out.behaviour = "brake";
    out.trajectory = holdAndTurn(start_world, start_time, yaw0, rate0, accel0, yaw0, true);
  } else if (phase <= rp.brake_frames + rp.scan_frames) {
    out.behaviour = "scan";
    const int k = phase - rp.brake_frames;
    const double side = k <= rp.scan_frames / 2 ? 1.0 : -1.0;
    out.trajectory = holdAndTurn(start_world, start_time, yaw0, rate0, accel0,
                                 target_yaw + side * rp.scan_angle_rad, false);
  } else {
    ++attempts_;
    consecutive_fallbacks_ = 0;
    recovery_ = backOff(start_world, start_time, yaw0);
    if (recovery_) {
      out.behaviour = "back_off";
      out.trajectory = *recovery_;
    } else {
      out.behaviour = "brake";
      out.trajectory = holdAndTurn(start_world, start_time, yaw0, rate0, accel0, yaw0, true);
    }
    if (attempts_ >= rp.max_attempts && !recovery_) out.behaviour = "exhausted";
  }
  if (!params_.yaw.enabled) {
    std::vector<PolynomialSegment> segments = out.trajectory.segments();
    for (PolynomialSegment& s : segments) s.yaw_coefficients.clear();
    out.trajectory = PolynomialTrajectory(out.trajectory.startTime(), std::move(segments));
  }
  previous_ = out.trajectory;
  return out;
}

}  // namespace agri_fly
