#pragma once
// The one conversion of the ROS-free marker geometry (agri_fly/visualization/) to rviz messages.
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include <vector>

#include "agri_fly/visualization/marker_geometry.h"

namespace agri_fly {
namespace ros_conversions {

/// A marker with `header`; ADD with points, DELETE (of ns/id) without. Lines get scale.x =
/// line_width_m, triangle lists a unit scale.
visualization_msgs::Marker toMarkerMsg(const MarkerGeometry& geometry, const std_msgs::Header& header);
visualization_msgs::MarkerArray toMarkerArray(const std::vector<MarkerGeometry>& markers, const std_msgs::Header& header);

}  // namespace ros_conversions
}  // namespace agri_fly
