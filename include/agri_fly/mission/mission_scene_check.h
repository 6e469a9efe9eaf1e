#pragma once
// Checks a mission against the scene it is flown in, before anything moves: every waypoint must lie
// over the scene's ground, below a ceiling tied to the scene's height, and keep clear of its woody
// parts, or the mission does not start.
#include <string>

#include "agri_fly/mission/mission_spec.h"

namespace agri_fly {

class Scene;

struct MissionSceneCheckParams {
  double min_waypoint_clearance_m = 0.5;  ///< waypoint centre to the nearest trunk/branch/structure [m]
  double ground_margin_m = 0.0;           ///< waypoints at least this far inside the ground's extent [m]
  /// Waypoints at most this far above the scene's highest part [m]: above it the cameras see only
  /// the tops of the rows, and a typo (80 m for 8 m) flies a mission nobody meant.
  double max_height_above_scene_m = 30.0;
};

/// "" when every waypoint of `mission` is inside the scene's ground extent and at least
/// `min_waypoint_clearance_m` from its woody surfaces; else the first problem, naming the key
/// ("waypoints[2].position: 0.05 m from trunk part 1234 of plant 7 (almond); needs 0.50 m").
/// A mission made for another scene (`mission.scene` set and not the scene's name) is rejected too.
std::string checkMissionInScene(const MissionSpec& mission, const Scene& scene,
                                const MissionSceneCheckParams& params = MissionSceneCheckParams());

}  // namespace agri_fly
