// Weber-Penn output: collision capsules and the triangle mesh at a detail level.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "agri_fly/plants/mesh_builders.h"
#include "weber_penn_builder.h"

namespace agri_fly {
namespace weber_penn_detail {

void TreeBuilder::mesh(const PlantDetailParams& d) {
  TriangleMesh& m = out_->mesh;
  LeafStyle leaf_style;
  if (!d.leaf_single_quad) {
    leaf_style.segments_along = 4;
    leaf_style.segments_across = 2;
    leaf_style.outline = static_cast<LeafOutline>(p_.leaf_shape);
    leaf_style.fold_rad = 0.25f;
  }
  auto styleFor = [&](const Polyline& pl) {
    TubeStyle s;
    s.facets = pl.level == 0 ? d.trunk_facets : d.branch_facets;
    s.cap_end = true;
    if (pl.level == 0) {
      s.lobes = p_.lobes;
      s.lobe_depth = static_cast<float>(p_.lobe_depth);
    }
    return s;
  };
  std::size_t tris = 0, verts = 0;
  for (const Polyline& pl : polylines_) {
    if (pl.level > d.max_meshed_level || pl.points_m.size() < 2) continue;
    const TubeStyle s = styleFor(pl);
    tris += tubeTriangleCount(pl.points_m.size(), s, pl.radii_m.front() < 1e-6f, pl.radii_m.back() < 1e-6f);
    verts += pl.points_m.size() * static_cast<std::size_t>(s.facets) + s.facets + 2;
  }
  if (d.leaves) {
    tris += leaves_.size() * leafTriangleCount(leaf_style);
    verts += leaves_.size() * (leaf_style.segments_along > 0 ? 4 + 3 * leaf_style.segments_along : 4);
  }
  tris += fruit_.size() * icosphereTriangleCount(d.fruit_subdivisions);
  verts += fruit_.size() * icosphereTriangleCount(d.fruit_subdivisions) / 2 + 2 * fruit_.size();
  reserveMore(&m, verts, tris);

  for (const Polyline& pl : polylines_) {
    if (pl.level > d.max_meshed_level || pl.points_m.size() < 2) continue;
    appendTube(&m, pl.points_m, pl.radii_m, styleFor(pl), pl.part, jitter(p_.wood_color, pl.part, 0.08));
  }
  if (d.leaves) {
    for (const LeafRecord& l : leaves_) {
      LeafStyle s = leaf_style;
      s.droop_m = static_cast<float>(p_.leaf_droop) * l.length_m;
      appendLeaf(&m, l.pose, l.length_m, l.width_m, s, l.part, jitter(p_.leaf_color, l.part, 0.12));
    }
  }
  const float elong = static_cast<float>(p_.fruit.elongation);
  for (const Part& f : fruit_) {
    const float r = 0.5f * f.size_m.x();
    appendIcosphere(&m, f.position_m, f.orientation, Eigen::Vector3f(r, r, r * elong), d.fruit_subdivisions, f.id,
                    jitter(p_.fruit.color, f.id, 0.06));
  }
}

void TreeBuilder::capsules() {
  std::size_t n = 0;
  for (const Polyline& pl : polylines_) n += pl.points_m.size() > 0 ? pl.points_m.size() - 1 : 0;
  out_->capsules.reserve(n);
  for (const Polyline& pl : polylines_) {
    for (std::size_t i = 0; i + 1 < pl.points_m.size(); ++i) {
      Capsule c;
      c.a_m = pl.points_m[i];
      c.b_m = pl.points_m[i + 1];
      c.radius_m = std::max(pl.radii_m[i], pl.radii_m[i + 1]);
      c.part_id = pl.part;
      out_->capsules.push_back(c);
    }
  }
}

}  // namespace weber_penn_detail
}  // namespace agri_fly
