#include "agri_fly/planning/line_planner.h"

#include <algorithm>
#include <cmath>

namespace agri_fly {

void LinePlanner::configure(const DepthPyramidPlannerParams& planner, const ReplannerParams& replanner,
                            const Eigen::Isometry3d& base_from_camera, std::uint64_t /*seed: nothing is random*/) {
  checker_ = std::make_unique<DepthPyramidPlanner>(planner);
  params_ = replanner;
  base_from_camera_ = base_from_camera;
}

void LinePlanner::addGoal(std::uint64_t stamp_ns, const std::optional<Eigen::Vector3d>& goal_m) {
  goals_[stamp_ns + static_cast<std::uint64_t>(std::llround(params_.goal_latency_s * 1e9))] = goal_m;
}

ReplannerOutput LinePlanner::plan(const ReplannerFrame& frame) {
  ReplannerOutput out;
  // The goal in force: the newest whose effective stamp is not after the frame.
  for (auto it = goals_.begin(); it != goals_.end() && it->first <= frame.stamp_ns;) {
    goal_m_ = it->second;
    it = goals_.erase(it);
  }
  if (!goal_m_) {
    out.behaviour = "idle";
    return out;
  }
  out.has_goal = true;
  const double start_time = frame.stamp_ns * 1e-9 + params_.plan_latency_s;
  PlannerStartState start_world;
  if (!previous_.empty() && (previous_.evaluate(start_time).position_m - frame.body.position_m).norm() < 0.5) {
    const TrajectoryPoint ref = previous_.evaluate(start_time);
    start_world = {ref.position_m, ref.velocity_mps, ref.acceleration_mps2};
  } else {
    start_world = {frame.body.position_m, frame.body.velocity_mps, Eigen::Vector3d::Zero()};
  }
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
  world_from_body.linear() = frame.body.attitude.toRotationMatrix();
  world_from_body.translation() = frame.body.position_m;
  out.world_from_camera = world_from_body * base_from_camera_;
  const Eigen::Matrix3d R = out.world_from_camera.linear();
  const Eigen::Vector3d t = out.world_from_camera.translation();
  out.start = {R.transpose() * (start_world.position_m - t), R.transpose() * start_world.velocity_mps,
               R.transpose() * start_world.acceleration_mps2};
  const Eigen::Vector3d gravity = R.transpose() * Eigen::Vector3d(0, 0, -kGravity);

  // The line: at most step_m_ toward the goal, ending at rest, peaking at the mission's speed.
  const Eigen::Vector3d to_goal = *goal_m_ - start_world.position_m;
  const Eigen::Vector3d end_world = start_world.position_m + to_goal * std::min(1.0, step_m_ / std::max(to_goal.norm(), 1e-9));
  const double duration = std::max(1.0, 1.875 * (end_world - start_world.position_m).norm() / max_speed_mps_);
  MinJerkPrimitive line;
  line.reset(out.start.position_m, out.start.velocity_mps, out.start.acceleration_mps2, gravity);
  line.setGoalPosition(R.transpose() * (end_world - t));
  line.setGoalVelocity(Eigen::Vector3d::Zero());
  line.setGoalAcceleration(Eigen::Vector3d::Zero());
  line.generate(duration);
  const std::string unusable =
      frame.input_problem.empty() ? checker_->prepareFrame(frame.depth, frame.intrinsics) : frame.input_problem;
  const bool free = unusable.empty() && line.checkInputFeasibility(checker_->params().limits) == InputFeasibility::Feasible &&
                    checker_->checkCollision(line);
  out.fallback = !free;
  out.behaviour = free ? "plan" : "brake";
  out.reason = free ? "" : (unusable.empty() ? "the straight line is not proven free" : unusable);
  out.plan.fallback = !free;
  out.plan.trajectory = free ? line : checker_->brakingTrajectory(out.start, gravity);
  out.trajectory = PolynomialTrajectory(start_time, {transformedSegment(out.plan.trajectory, R, t)});
  previous_ = out.trajectory;
  return out;
}

}  // namespace agri_fly
