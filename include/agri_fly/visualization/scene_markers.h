#pragma once
// The scene's markers (scene/markers, rviz/scene.rviz and mission.rviz): one triangle list per
// chunk of the scene, namespace `plants` or `fixtures`, ids counting up, every vertex coloured by
// its part's type.
#include <vector>

#include "agri_fly/common/part.h"
#include "agri_fly/visualization/marker_geometry.h"

namespace agri_fly {

class Scene;

/// The colour a part type is drawn in.
Rgba partTypeColor(PartType type);

struct SceneMarkerParams {
  int lod = -1;                   ///< level of detail drawn; -1 (or beyond a chunk's last): its lightest
  bool leaves = true;             ///< false: leave leaves out
  long max_triangles = 4000000;   ///< stop before the chunk that would pass this many triangles; 0: no limit
};

struct SceneMarkers {
  std::vector<MarkerGeometry> markers;  ///< chunks with no triangle drawn are left out
  long triangles = 0;                   ///< drawn
  bool truncated = false;               ///< max_triangles stopped it
};

SceneMarkers sceneMarkers(const Scene& scene, const SceneMarkerParams& params);

}  // namespace agri_fly
