#include "agri_fly/visualization/planner_markers.h"

#include <stdexcept>

namespace agri_fly {

std::vector<Eigen::Vector3d> pyramidEdges(const Eigen::Isometry3d& world_from_camera, const PinholeIntrinsics& k,
                                          const std::vector<DepthPyramid>& pyramids) {
  const auto corner = [&](double u, double v, double z) {
    return Eigen::Vector3d(world_from_camera * Eigen::Vector3d((u - k.cx_px) * z / k.fx_px, (v - k.cy_px) * z / k.fy_px, z));
  };
  const Eigen::Vector3d apex = world_from_camera.translation();
  std::vector<Eigen::Vector3d> points;
  points.reserve(16 * pyramids.size());
  for (const DepthPyramid& p : pyramids) {
    const double z = p.base_depth_m;
    const Eigen::Vector3d c[4] = {corner(p.u_min - 0.5, p.v_min - 0.5, z), corner(p.u_max + 0.5, p.v_min - 0.5, z),
                                  corner(p.u_max + 0.5, p.v_max + 0.5, z), corner(p.u_min - 0.5, p.v_max + 0.5, z)};
    for (int i = 0; i < 4; ++i) {
      points.push_back(apex);
      points.push_back(c[i]);
      points.push_back(c[i]);
      points.push_back(c[(i + 1) % 4]);
    }
  }
  return points;
}

Rgba candidateColor(int stage) {
  if (stage < 2) return {0.6f, 0.6f, 0.6f, 0.5f};  // cost or input limits
  if (stage == 2) return {1.0f, 0.0f, 0.0f, 0.5f};  // collision
  return {0.0f, 1.0f, 0.0f, 0.5f};                  // collision-free
}

std::vector<MarkerGeometry> plannerMarkers(const PlannerMarkerInputs& in) {
  if (!in.trajectory) throw std::invalid_argument("plannerMarkers: no trajectory");
  if (in.trajectory_samples < 2) throw std::invalid_argument("plannerMarkers: trajectory_samples must be >= 2");
  const Eigen::Isometry3d& world_from_camera = in.world_from_camera;
  const Rgba pyramid_blue{0.2f, 0.6f, 1.0f, 0.6f};

  MarkerGeometry pyramids;
  pyramids.ns = "pyramids";
  pyramids.shape = MarkerShape::kLineList;
  pyramids.line_width_m = 0.01;
  pyramids.color = pyramid_blue;
  pyramids.points = pyramidEdges(world_from_camera, in.intrinsics, in.pyramids);

  MarkerGeometry chosen;
  chosen.ns = "chosen";
  chosen.shape = MarkerShape::kLineStrip;
  chosen.line_width_m = 0.04;
  chosen.color = in.fallback ? Rgba{1.0f, 0.2f, 0.1f, 1.0f} : Rgba{0.1f, 0.9f, 0.1f, 1.0f};
  const int n = in.trajectory_samples;
  for (int i = 0; i < n; ++i) {
    const double t = in.trajectory->duration() * i / (n - 1);
    chosen.points.push_back(world_from_camera * in.trajectory->position(t));
  }

  MarkerGeometry sampled;
  sampled.ns = "sampled";
  sampled.shape = MarkerShape::kLineList;
  sampled.line_width_m = 0.005;
  sampled.color = pyramid_blue;
  const Eigen::Vector3d from = world_from_camera * in.start_m;
  for (const RecordedCandidate& c : in.candidates) {
    const Rgba col = candidateColor(c.stage);
    sampled.points.push_back(from);
    sampled.points.push_back(world_from_camera * c.end_m);
    sampled.colors.push_back(col);
    sampled.colors.push_back(col);
  }
  return {pyramids, chosen, sampled};
}

}  // namespace agri_fly
