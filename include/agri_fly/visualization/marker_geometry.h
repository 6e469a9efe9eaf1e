#pragma once
// What rviz draws, as plain geometry: line segments, line strips and triangles with their colours,
// in the world frame. The planner's and the scene's markers are built from the core's data here,
// without ROS; the nodes only turn them into visualization_msgs (src/nodes/marker_msgs.h).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace agri_fly {

/// A colour, components in [0, 1].
struct Rgba {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

enum class MarkerShape {
  kLineList,      ///< points pair up into segments
  kLineStrip,     ///< one polyline through the points
  kTriangleList,  ///< points triple up into triangles
};

/// One rviz marker: namespace and id address it (rviz configs and a replacement on the next
/// publication), `points` are in the world frame [m]. Published with no points it is deleted.
struct MarkerGeometry {
  std::string ns;
  int id = 0;
  MarkerShape shape = MarkerShape::kLineList;
  double line_width_m = 0.01;  ///< lines only [m]
  Rgba color;                  ///< of the whole marker (rviz uses `colors` when there are any)
  std::vector<Eigen::Vector3d> points;
  std::vector<Rgba> colors;    ///< one per point, or empty
};

}  // namespace agri_fly
