#include "agri_fly/mission/mission_scene_check.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "agri_fly/scene/scene.h"

namespace agri_fly {

std::string checkMissionInScene(const MissionSpec& mission, const Scene& scene, const MissionSceneCheckParams& params) {
  const SceneParams& sp = scene.params();
  if (!mission.scene.empty() && mission.scene != sp.name) {
    return "scene: the mission is made for scene '" + mission.scene + "', not '" + sp.name + "'";
  }
  std::ostringstream why;
  why << std::fixed << std::setprecision(2);
  // The top of what the scene holds: plants, fixtures and structures (the ground is at z = 0).
  double top_m = 0.0;
  for (const SceneChunk& chunk : scene.chunks())
    if (!chunk.bounds.isEmpty()) top_m = std::max(top_m, static_cast<double>(chunk.bounds.max().z()));
  const double ceiling_m = top_m + params.max_height_above_scene_m;
  for (std::size_t i = 0; i < mission.waypoints.size(); ++i) {
    const Eigen::Vector3d& p = mission.waypoints[i].position_m;
    const std::string key = "waypoints[" + std::to_string(i) + "].position";
    if (p.z() > ceiling_m) {
      why << key << ": z " << p.z() << " m is " << p.z() - top_m << " m above the top of scene '" << sp.name << "' ("
          << top_m << " m); waypoints stay within " << params.max_height_above_scene_m << " m of it";
      return why.str();
    }
    if (sp.ground.enabled) {
      const Eigen::Vector2d half = 0.5 * sp.ground.size_m - Eigen::Vector2d::Constant(params.ground_margin_m);
      const Eigen::Vector2d offset = (p.head<2>() - sp.ground.center_m).cwiseAbs();
      if (offset.x() > half.x() || offset.y() > half.y()) {
        why << key << ": (" << p.x() << ", " << p.y() << ") is outside the scene '" << sp.name << "' (ground "
            << sp.ground.size_m.x() << " x " << sp.ground.size_m.y() << " m around (" << sp.ground.center_m.x()
            << ", " << sp.ground.center_m.y() << "))";
        return why.str();
      }
    }
    PartId nearest = kNoPart;
    const float distance = scene.distanceToWoody(p.cast<float>(), &nearest);
    if (std::isfinite(distance) && distance < params.min_waypoint_clearance_m) {
      const Part& part = scene.part(nearest);
      why << key << ": (" << p.x() << ", " << p.y() << ", " << p.z() << ") is ";
      if (distance <= 0.0f) {
        why << "inside ";
      } else {
        why << distance << " m from ";
      }
      why << partTypeName(part.type) << " part " << nearest;
      if (part.plant_id != 0) why << " of plant " << part.plant_id << " (" << scene.plants().at(part.plant_id - 1).species << ")";
      why << "; waypoints need " << params.min_waypoint_clearance_m << " m of clearance";
      return why.str();
    }
  }
  return "";
}

}  // namespace agri_fly
