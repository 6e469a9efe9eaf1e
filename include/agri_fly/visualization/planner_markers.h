#pragma once
// The depth planner's markers (planner/markers, rviz/mission.rviz): the free-space pyramids of the
// last frame (`pyramids`), the chosen trajectory (`chosen`: green, red for a fallback) and the
// sampled candidates (`sampled`: start -> end, grey when rejected by cost or input limits, red by
// the collision check, green when collision-free).
#include <Eigen/Geometry>
#include <vector>

#include "agri_fly/planning/depth_pyramid_planner.h"
#include "agri_fly/visualization/marker_geometry.h"

namespace agri_fly {

/// Line-list points of the pyramids' edges in the world frame: per pyramid, four apex -> base
/// corner segments and the four base edges (16 points). The apex is the camera centre; the base
/// corners are the outer pixel edges (u_min - 0.5 ... u_max + 0.5, likewise v) back-projected to
/// z = base_depth_m in the camera frame (x right, y down, z forward).
std::vector<Eigen::Vector3d> pyramidEdges(const Eigen::Isometry3d& world_from_camera, const PinholeIntrinsics& k,
                                          const std::vector<DepthPyramid>& pyramids);

/// The colour of a sampled candidate by the stage that decided it (RecordedCandidate::stage).
Rgba candidateColor(int stage);

struct PlannerMarkerInputs {
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  ///< of the depth frame
  PinholeIntrinsics intrinsics;
  std::vector<DepthPyramid> pyramids;
  std::vector<RecordedCandidate> candidates;  ///< camera frame
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();  ///< the plan's start, camera frame [m]
  const MinJerkPrimitive* trajectory = nullptr;  ///< the chosen plan, camera frame; must be set
  bool fallback = false;                      ///< the plan is the braking fallback
  int trajectory_samples = 30;                ///< points along the chosen plan, >= 2
};

/// The three markers, in the order `pyramids`, `chosen`, `sampled` (all id 0).
std::vector<MarkerGeometry> plannerMarkers(const PlannerMarkerInputs& in);

}  // namespace agri_fly
