// Structure generators (structures.h): the meshes, parts and capsules of trellises, greenhouse
// frames, benches, strawberry tables and vertical-farm racks, and the plant sites they offer. Their
// params, loaders and the dispatch by type are in structures.cpp.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agri_fly/plants/mesh_builders.h"
#include "agri_fly/plants/structures.h"
#include "structural_builder.h"

namespace agri_fly {

using structural::GeometryBuild;
using structural::PartTableBuilder;
using structural::requireValid;
using Eigen::Vector3f;

namespace {

constexpr double kPi = 3.14159265358979323846;

int roundFacets(const PlantDetailParams& d) { return std::max(3, d.branch_facets); }

/// A straight member of square section: a box mesh, a part at its start with +z along it, one capsule.
PartId addBoxMember(PartTableBuilder* table, TriangleMesh* mesh, const Vector3f& a, const Vector3f& b,
                    float width_m, float depth_m, const Vector3f& x_hint, Rgb8 color) {
  const Vector3f axis = b - a;
  const float len = axis.norm();
  const Eigen::Matrix3f frame = structural::frameZX(axis, x_hint);
  const PartId id = table->add(PartType::kStructure, 0, kNoPart, a, Eigen::Quaternionf(frame),
                               Vector3f(width_m, depth_m, len));
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() = frame;
  pose.translation() = 0.5f * (a + b);
  structural::growFor(mesh, 1024, 2048);
  appendBox(mesh, pose, Vector3f(width_m, depth_m, len), id, color);
  if (std::abs(width_m - depth_m) < 1e-6f) {
    table->capsule(a, b, 0.5f * width_m, id);
  } else {
    const float thin = std::min(width_m, depth_m);
    const Vector3f across = width_m > depth_m ? frame.col(0) : frame.col(1);
    table->capsuleSlab(pose.translation(), axis / len, across, len, std::max(width_m, depth_m), thin, id);
  }
  return id;
}

/// A round member (post, wire): a cylinder mesh, a part at its start, one capsule.
PartId addRoundMember(PartTableBuilder* table, TriangleMesh* mesh, const Vector3f& a, const Vector3f& b,
                      float radius_m, int facets, bool caps, Rgb8 color) {
  const float len = (b - a).norm();
  const PartId id = table->add(PartType::kStructure, 0, kNoPart, a, structural::alongZ(b - a),
                               Vector3f(2 * radius_m, 2 * radius_m, len));
  structural::growFor(mesh, 1024, 2048);
  appendCylinder(mesh, a, b, radius_m, facets, caps, id, color);
  table->capsule(a, b, radius_m, id);
  return id;
}

/// An axis-aligned slab centred at `center` (x length, y width, z thickness): part at its centre.
PartId addSlab(PartTableBuilder* table, TriangleMesh* mesh, const Vector3f& center, const Vector3f& size, Rgb8 color) {
  const PartId id = table->add(PartType::kStructure, 0, kNoPart, center, Eigen::Quaternionf::Identity(), size);
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.translation() = center;
  structural::growFor(mesh, 1024, 2048);
  appendBox(mesh, pose, size, id, color);
  // Capsules along the longest horizontal axis, across the other, radius = half the thinnest extent.
  const bool along_x = size.x() >= size.y();
  const Vector3f along = along_x ? Vector3f::UnitX() : Vector3f::UnitY();
  const float length = along_x ? size.x() : size.y();
  const float width = along_x ? size.y() : size.x();
  if (size.z() <= width) {
    table->capsuleSlab(center, along, along_x ? Vector3f::UnitY() : Vector3f::UnitX(), length, width, size.z(), id);
  } else {  // a wall: thin across, tall in z
    table->capsuleSlab(center, along, Vector3f::UnitZ(), length, size.z(), width, id);
  }
  return id;
}

/// Leg pairs under a top of `length` x `width`, legs of `leg_w` reaching `height`, centred on y0.
void addLegs(PartTableBuilder* table, TriangleMesh* mesh, float length, float width, float leg_w, float height,
             int pairs, float y0, Rgb8 color) {
  for (int i = 0; i < pairs; ++i) {
    const float x = -0.5f * length + 0.5f * leg_w + (length - leg_w) * i / (pairs - 1);
    for (int side = -1; side <= 1; side += 2) {
      const float y = y0 + side * (0.5f * width - 0.5f * leg_w);
      addBoxMember(table, mesh, Vector3f(x, y, 0), Vector3f(x, y, height), leg_w, leg_w, Vector3f::UnitX(), color);
    }
  }
}

float troughCenterY(const StrawberryTableParams& p, int k) {
  return static_cast<float>((k - 0.5 * (p.troughs - 1)) * p.trough_spacing_m);
}

}  // namespace

// ================================================================================================
// Trellis

PlantGeometry generateTrellis(const TrellisParams& p, const PlantDetailParams& detail) {
  requireValid(p.validate(), "TrellisParams");
  GeometryBuild b("trellis");
  const int n = p.postCount();
  const float half = 0.5f * static_cast<float>(p.row_length_m);
  const int facets = roundFacets(detail);
  std::vector<float> xs(n);
  for (int i = 0; i < n; ++i) xs[i] = -half + static_cast<float>(p.row_length_m) * i / (n - 1);
  for (int i = 0; i < n; ++i) {
    const bool end = i == 0 || i == n - 1;
    const float r = static_cast<float>(end ? p.end_post_radius_m : p.post_radius_m);
    addRoundMember(b.table(), b.mesh(), Vector3f(xs[i], 0, 0), Vector3f(xs[i], 0, p.post_height_m), r, facets, true,
                   p.post_color);
  }
  // Cross-arms carry the off-centre wires: one per post per wire height, as wide as its widest wire pair.
  std::vector<std::pair<double, double>> arms;  // (height, half width)
  for (const auto& w : p.wires) {
    if (std::abs(w.lateral_offset_m) < 1e-6) continue;
    auto it = std::find_if(arms.begin(), arms.end(), [&](const auto& a) { return std::abs(a.first - w.height_m) < 1e-6; });
    if (it == arms.end()) arms.push_back({w.height_m, std::abs(w.lateral_offset_m)});
    else it->second = std::max(it->second, std::abs(w.lateral_offset_m));
  }
  const float cw = static_cast<float>(p.crossarm_width_m);
  for (int i = 0; i < n; ++i) {
    for (const auto& [h, hw] : arms) {
      const float z = static_cast<float>(h - p.wire_radius_m) - 0.5f * cw;
      const float w = static_cast<float>(hw) + cw;
      addBoxMember(b.table(), b.mesh(), Vector3f(xs[i], -w, z), Vector3f(xs[i], w, z), cw, cw, Vector3f::UnitZ(),
                   p.post_color);
    }
  }
  for (const auto& w : p.wires) {
    const float y = static_cast<float>(w.lateral_offset_m), z = static_cast<float>(w.height_m);
    addRoundMember(b.table(), b.mesh(), Vector3f(-half, y, z), Vector3f(half, y, z), static_cast<float>(p.wire_radius_m), 3,
                   false, p.wire_color);
  }
  return b.take();
}

// ================================================================================================
// Greenhouse frame

PlantGeometry generateGreenhouseFrame(const GreenhouseFrameParams& p, const PlantDetailParams& detail) {
  requireValid(p.validate(), "GreenhouseFrameParams");
  GeometryBuild b("greenhouse_frame");
  const int nx = p.postLineCount();
  const float L = static_cast<float>(p.length_m), W = static_cast<float>(p.widthM());
  const float gh = static_cast<float>(p.gutter_height_m), rh = static_cast<float>(p.ridge_height_m);
  const float pw = static_cast<float>(p.post_width_m), mw = static_cast<float>(p.member_width_m);
  const float span = static_cast<float>(p.span_width_m);
  std::vector<float> xs(nx), ys(p.spans + 1);
  for (int i = 0; i < nx; ++i) xs[i] = -0.5f * L + L * i / (nx - 1);
  for (int j = 0; j <= p.spans; ++j) ys[j] = -0.5f * W + span * j;

  // Posts stop under the gutters.
  const float gd = static_cast<float>(p.gutter_depth_m), gw = static_cast<float>(p.gutter_width_m);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j <= p.spans; ++j)
      addBoxMember(b.table(), b.mesh(), Vector3f(xs[i], ys[j], 0), Vector3f(xs[i], ys[j], gh - gd), pw, pw, Vector3f::UnitX(),
                   p.color);
  // Gutters: top at gutter height; local x = up (depth), local y = across (width).
  for (int j = 0; j <= p.spans; ++j)
    addBoxMember(b.table(), b.mesh(), Vector3f(-0.5f * L, ys[j], gh - 0.5f * gd), Vector3f(0.5f * L, ys[j], gh - 0.5f * gd), gd,
                 gw, Vector3f::UnitZ(), p.color);
  // Roof members across each span at every post line.
  TubeStyle style;
  style.facets = 4;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < p.spans; ++j) {
      std::vector<Vector3f> pts;
      for (int k = 0; k <= p.roof_segments; ++k) {
        const double t = static_cast<double>(k) / p.roof_segments;
        pts.push_back(Vector3f(xs[i], ys[j] + span * static_cast<float>(t),
                               static_cast<float>(gh + (rh - gh) * std::sin(kPi * t))));
      }
      const std::vector<float> radii(pts.size(), 0.5f * mw);
      const PartId id = b.table()->add(PartType::kStructure, 0, kNoPart, pts.front(), structural::alongZ(pts.back() - pts.front()),
                                  Vector3f(mw, mw, structural::polylineLength(pts)));
      structural::growFor(b.mesh(), 1024, 2048);
      appendTube(b.mesh(), pts, radii, style, id, p.color);
      b.table()->capsulePolyline(pts, radii, id);
    }
  }
  // Ridge beams.
  if (rh > gh) {
    for (int j = 0; j < p.spans; ++j) {
      const float y = ys[j] + 0.5f * span;
      addBoxMember(b.table(), b.mesh(), Vector3f(-0.5f * L, y, rh), Vector3f(0.5f * L, y, rh), mw, mw, Vector3f::UnitZ(), p.color);
    }
  }
  return b.take();
}

// ================================================================================================
// Bench

PlantGeometry generateBench(const BenchParams& p, const PlantDetailParams&) {
  requireValid(p.validate(), "BenchParams");
  GeometryBuild b("bench");
  const float th = static_cast<float>(p.top_thickness_m), top = static_cast<float>(p.top_height_m);
  addSlab(b.table(), b.mesh(), Vector3f(0, 0, top - 0.5f * th), Vector3f(p.length_m, p.width_m, th), p.color);
  addLegs(b.table(), b.mesh(), static_cast<float>(p.length_m), static_cast<float>(p.width_m), static_cast<float>(p.leg_width_m),
          top - th, p.legPairCount(), 0.0f, p.color);
  return b.take();
}

// ================================================================================================
// Strawberry table

PlantGeometry generateStrawberryTable(const StrawberryTableParams& p, const PlantDetailParams&) {
  requireValid(p.validate(), "StrawberryTableParams");
  GeometryBuild b("strawberry_table");
  const float L = static_cast<float>(p.length_m), tw = static_cast<float>(p.trough_width_m);
  const float depth = static_cast<float>(p.trough_depth_m), rim = static_cast<float>(p.rim_height_m);
  const float wt = static_cast<float>(p.wall_thickness_m);
  const float bottom = rim - depth;
  for (int k = 0; k < p.troughs; ++k) {
    const float y = troughCenterY(p, k);
    addSlab(b.table(), b.mesh(), Vector3f(0, y, bottom + 0.5f * wt), Vector3f(L, tw, wt), p.color);
    for (int side = -1; side <= 1; side += 2)
      addSlab(b.table(), b.mesh(), Vector3f(0, y + side * 0.5f * (tw - wt), bottom + 0.5f * depth), Vector3f(L, wt, depth),
              p.color);
    const float fill_bottom = bottom + wt, fill_top = static_cast<float>(p.plantingHeightM());
    addSlab(b.table(), b.mesh(), Vector3f(0, y, 0.5f * (fill_bottom + fill_top)),
            Vector3f(L, tw - 2 * wt, fill_top - fill_bottom), p.substrate_color);
    addLegs(b.table(), b.mesh(), L, tw, static_cast<float>(p.leg_width_m), bottom, p.legPairCount(), y, p.color);
  }
  return b.take();
}

std::vector<Eigen::Vector3f> strawberryTablePlantSites(const StrawberryTableParams& p, double spacing) {
  requireValid(p.validate(), "StrawberryTableParams");
  if (!(spacing > 0.0)) throw std::invalid_argument("strawberryTablePlantSites: plant spacing must be > 0");
  std::vector<Eigen::Vector3f> sites;
  const int n = static_cast<int>(std::floor(p.length_m / spacing + 1e-9));
  for (int k = 0; k < p.troughs; ++k)
    for (int i = 0; i < n; ++i)
      sites.emplace_back(static_cast<float>((i - 0.5 * (n - 1)) * spacing), troughCenterY(p, k),
                         static_cast<float>(p.plantingHeightM()));
  return sites;
}

// ================================================================================================
// Vertical-farm rack

PlantGeometry generateVerticalFarmRack(const VerticalFarmRackParams& p, const PlantDetailParams&) {
  requireValid(p.validate(), "VerticalFarmRackParams");
  GeometryBuild b("vertical_farm_rack");
  const float L = static_cast<float>(p.length_m), D = static_cast<float>(p.depth_m);
  const float uw = static_cast<float>(p.upright_width_m), tt = static_cast<float>(p.tray_thickness_m);
  const float lt = static_cast<float>(p.light_thickness_m), lw = static_cast<float>(p.light_width_m);
  const float top = static_cast<float>(p.uprightHeightM());
  addLegs(b.table(), b.mesh(), L, D, uw, top, p.uprightsPerSide(), 0.0f, p.frame_color);
  // Trays sit between the uprights.
  const Vector3f tray_size(L - 2 * uw, D - 2 * uw, tt);
  for (int i = 0; i < p.tiers; ++i)
    addSlab(b.table(), b.mesh(), Vector3f(0, 0, static_cast<float>(p.tierHeightM(i)) - 0.5f * tt), tray_size, p.tray_color);
  // Light bars: under each tray above a tier, and on the top frame over the top tier.
  for (int i = 0; i < p.tiers; ++i) {
    const float z_top = i + 1 < p.tiers ? static_cast<float>(p.tierHeightM(i + 1)) - tt : top;
    for (int bar = 0; bar < p.lights_per_tier; ++bar) {
      const float y = (bar - 0.5f * (p.lights_per_tier - 1)) * (D / p.lights_per_tier);
      addSlab(b.table(), b.mesh(), Vector3f(0, y, z_top - 0.5f * lt), Vector3f(L - 2 * uw, lw, lt), p.light_color);
    }
  }
  return b.take();
}

std::vector<Eigen::Vector3f> verticalFarmRackPlantSites(const VerticalFarmRackParams& p, double sx, double sy) {
  requireValid(p.validate(), "VerticalFarmRackParams");
  if (!(sx > 0.0) || !(sy > 0.0)) throw std::invalid_argument("verticalFarmRackPlantSites: spacing must be > 0");
  const double tray_l = p.length_m - 2 * p.upright_width_m, tray_d = p.depth_m - 2 * p.upright_width_m;
  const int nx = static_cast<int>(std::floor(tray_l / sx + 1e-9)), ny = static_cast<int>(std::floor(tray_d / sy + 1e-9));
  std::vector<Eigen::Vector3f> sites;
  for (int t = 0; t < p.tiers; ++t)
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        sites.emplace_back(static_cast<float>((i - 0.5 * (nx - 1)) * sx), static_cast<float>((j - 0.5 * (ny - 1)) * sy),
                           static_cast<float>(p.tierHeightM(t)));
  return sites;
}
}  // namespace agri_fly
