#pragma once
// rviz markers of individual parts at their current poses (scene/moving_markers: the swaying
// canopy's fruit, flowers, leaves or stems where the scene manager says they are now), from the
// part table alone: a fruit or flower as an octahedron over its extent, a leaf as its blade's
// rectangle, a stem as the segment from its base along its length.
#include <vector>

#include "agri_fly/common/part.h"
#include "agri_fly/visualization/marker_geometry.h"
#include "agri_fly/visualization/scene_markers.h"  // partTypeColor

namespace agri_fly {

/// Two markers in namespace `ns`: id 0 the triangles (fruit, flowers, leaves, structures as
/// octahedra), id 1 the lines (trunks and branches), each coloured per part by partTypeColor. A
/// marker with no points is kept (publishing it empty deletes what it drew before).
std::vector<MarkerGeometry> partMarkers(const std::vector<Part>& parts, const char* ns = "moving_parts");

}  // namespace agri_fly
