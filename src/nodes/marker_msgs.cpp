#include "marker_msgs.h"

#include "ros_conversions.h"

namespace agri_fly {
namespace ros_conversions {
namespace {

std_msgs::ColorRGBA toColor(const Rgba& c) {
  std_msgs::ColorRGBA m;
  m.r = c.r;
  m.g = c.g;
  m.b = c.b;
  m.a = c.a;
  return m;
}

}  // namespace

visualization_msgs::Marker toMarkerMsg(const MarkerGeometry& g, const std_msgs::Header& header) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = g.ns;
  m.id = g.id;
  switch (g.shape) {
    case MarkerShape::kLineList: m.type = visualization_msgs::Marker::LINE_LIST; break;
    case MarkerShape::kLineStrip: m.type = visualization_msgs::Marker::LINE_STRIP; break;
    case MarkerShape::kTriangleList: m.type = visualization_msgs::Marker::TRIANGLE_LIST; break;
  }
  m.action = g.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  if (g.shape == MarkerShape::kTriangleList) {
    m.scale.x = m.scale.y = m.scale.z = 1.0;
  } else {
    m.scale.x = g.line_width_m;
  }
  m.color = toColor(g.color);
  m.points.reserve(g.points.size());
  for (const Eigen::Vector3d& p : g.points) m.points.push_back(toPoint(p));
  m.colors.reserve(g.colors.size());
  for (const Rgba& c : g.colors) m.colors.push_back(toColor(c));
  return m;
}

visualization_msgs::MarkerArray toMarkerArray(const std::vector<MarkerGeometry>& markers, const std_msgs::Header& header) {
  visualization_msgs::MarkerArray array;
  array.markers.reserve(markers.size());
  for (const MarkerGeometry& g : markers) array.markers.push_back(toMarkerMsg(g, header));
  return array;
}

}  // namespace ros_conversions
}  // namespace agri_fly
