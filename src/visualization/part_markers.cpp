#include "agri_fly/visualization/part_markers.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace agri_fly {

std::vector<MarkerGeometry> partMarkers(const std::vector<Part>& parts, const char* ns) {
  MarkerGeometry faces, lines;
  faces.ns = lines.ns = ns;
  faces.id = 0;
  faces.shape = MarkerShape::kTriangleList;
  lines.id = 1;
  lines.shape = MarkerShape::kLineList;
  lines.line_width_m = 0.01;
  auto add = [](MarkerGeometry& m, const Eigen::Vector3d& p, const Rgba& c) {
    m.points.push_back(p);
    m.colors.push_back(c);
  };
  for (const Part& part : parts) {
    const Rgba c = partTypeColor(part.type);
    const Eigen::Matrix3d R = part.orientation.cast<double>().normalized().toRotationMatrix();
    const Eigen::Vector3d p = part.position_m.cast<double>(), size = part.size_m.cast<double>();
    switch (part.type) {
      case PartType::kTrunk:
      case PartType::kBranch:
        // From the stem's base along its local +z, its length.
        add(lines, p, c);
        add(lines, p + size.z() * R.col(2), c);
        break;
      case PartType::kLeaf: {
        // The blade's rectangle: x across (width), y along (length) from the attachment point.
        const Eigen::Vector3d across = 0.5 * size.x() * R.col(0), along = size.y() * R.col(1);
        const Eigen::Vector3d a = p - across, b = p + across, d = a + along, e = b + along;
        for (const Eigen::Vector3d& v : {a, b, e, a, e, d}) add(faces, v, c);
        break;
      }
      default: {
        // An octahedron over the extent, centred on the pose (a fruit's centre).
        const Eigen::Vector3d h = 0.5 * size.cwiseMax(Eigen::Vector3d::Constant(0.005));
        const Eigen::Vector3d axis[3] = {h.x() * R.col(0), h.y() * R.col(1), h.z() * R.col(2)};
        for (int sx : {-1, 1})
          for (int sy : {-1, 1})
            for (int sz : {-1, 1}) {
              add(faces, p + sx * axis[0], c);
              add(faces, p + sy * axis[1], c);
              add(faces, p + sz * axis[2], c);
            }
        break;
      }
    }
  }
  return {std::move(faces), std::move(lines)};
}

}  // namespace agri_fly
