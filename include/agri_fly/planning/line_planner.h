#pragma once
// An example of a C++ planner behind the agri_fly::Planner interface (docs/planner_interface.md):
// fly straight at the goal, at most `step` metres per plan, when the depth image proves the line
// collision-free (the pyramid check of DepthPyramidPlanner); else brake. Small on purpose: it
// shows what a user's planner receives and must answer, and the test suite swaps it in.
#include <map>
#include <memory>
#include <optional>

#include "agri_fly/planning/replanner.h"

namespace agri_fly {

class LinePlanner : public Planner {
 public:
  void configure(const DepthPyramidPlannerParams& planner, const ReplannerParams& replanner,
                 const Eigen::Isometry3d& base_from_camera, std::uint64_t seed) override;
  void setMission(const MissionSpec& mission) override { max_speed_mps_ = mission.max_speed_mps; }
  void addGoal(std::uint64_t stamp_ns, const std::optional<Eigen::Vector3d>& goal_m) override;
  bool hasGoal(std::uint64_t frame_stamp_ns) const override {
    return goalInForce(goals_, goal_m_.has_value(), frame_stamp_ns);
  }
  ReplannerOutput plan(const ReplannerFrame& frame) override;
  const DepthPyramidPlanner* depthPlanner() const override { return checker_.get(); }

 private:
  std::unique_ptr<DepthPyramidPlanner> checker_;
  ReplannerParams params_;
  Eigen::Isometry3d base_from_camera_ = Eigen::Isometry3d::Identity();
  double max_speed_mps_ = 1.0;
  double step_m_ = 2.0;  ///< longest straight plan [m]
  std::map<std::uint64_t, std::optional<Eigen::Vector3d>> goals_;  ///< by effective stamp [ns]
  std::optional<Eigen::Vector3d> goal_m_;
  PolynomialTrajectory previous_;
};

}  // namespace agri_fly
