#pragma once
// Routes between mission waypoints from the prior layout a grower has: where the plants stand and
// how wide their canopies are, where the rows, benches and racks are. Not leaves or branches: the
// depth planner stays the only thing that avoids obstacles. The route layer only says where to
// turn at a row end, or which gap to cross to the next alley, by inserting intermediate goals
// where the straight line between two waypoints would run through a row.
//
// A 2-D grid over the scene at the leg's flight band: plants are disks of their canopy half-width
// (capped so that alleys stay open), structures their footprints; A* over the clearance map
// (preferring the middle of an alley), then the fewest straight pieces that keep the clearance.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace agri_fly {

class Scene;
struct MissionSpec;

struct RoutePlannerParams {
  double cell_m = 0.2;               ///< grid resolution [m]
  double clearance_m = 0.6;          ///< route centre to any footprint: vehicle radius + margin [m]
  double preferred_clearance_m = 1.5;  ///< nearer than this a step costs more (keeps to mid-alley) [m]
  double clearance_weight = 2.0;     ///< how much more [per unit of missing clearance / preferred]
  double band_margin_m = 0.5;        ///< a footprint counts when its height range meets the leg's +- this [m]
  double intermediate_acceptance_m = 1.0;  ///< an inserted goal is passed within this [m]
  std::string validate() const;
};

/// A footprint of the layout: an axis-aligned rectangle or a disk, over a height range.
struct LayoutFootprint {
  enum class Shape { kDisk, kBox } shape = Shape::kDisk;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double radius_m = 0;                          ///< kDisk
  Eigen::Vector2d half_size_m = Eigen::Vector2d::Zero();  ///< kBox
  double z_min_m = 0, z_max_m = 0;
  std::string what;                             ///< e.g. "plant 12 (almond)", "vertical_farm_rack"
};

/// The layout of a built scene: one disk per plant (its canopy's half-width, capped at
/// `max_plant_radius_m`), one box per structure that does not enclose any of `inside_points_m`
/// (a greenhouse frame around the mission is not an obstacle to route around).
std::vector<LayoutFootprint> sceneLayout(const Scene& scene, double max_plant_radius_m,
                                         const std::vector<Eigen::Vector3d>& inside_points_m);

/// The result of routing a mission.
struct MissionRoute {
  /// legs[i]: the goals inserted before waypoint i (leg from the start, or waypoint i - 1).
  std::vector<std::vector<Eigen::Vector3d>> legs;
  std::string problem;  ///< "" when every leg has a route; else names the waypoint and why
};

class RoutePlanner {
 public:
  /// Throws std::invalid_argument for invalid params.
  RoutePlanner(std::vector<LayoutFootprint> layout, const RoutePlannerParams& params);

  /// The inserted goals between a and b (world, m); nullopt when no route keeps the clearance.
  /// Empty when the straight line already does.
  std::optional<std::vector<Eigen::Vector3d>> route(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m,
                                                    std::string* why = nullptr) const;
  /// Every leg of a mission from `start_m` (the take-off point, at take-off altitude).
  MissionRoute routeMission(const MissionSpec& mission, const Eigen::Vector3d& start_m) const;
  /// Clearance of a point at height z from the layout [m] (distance to the nearest footprint whose
  /// height range meets z +- band_margin_m; +inf without any).
  double clearance(const Eigen::Vector2d& point_m, double z_m) const;

  const RoutePlannerParams& params() const { return params_; }

 private:
  std::vector<LayoutFootprint> layout_;
  RoutePlannerParams params_;
};

}  // namespace agri_fly
