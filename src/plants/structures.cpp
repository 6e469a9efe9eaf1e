#include "agri_fly/plants/structures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/mesh_builders.h"
#include "structural_builder.h"

namespace agri_fly {

using structural::Checker;
using structural::PartTableBuilder;
using structural::requireValid;
using Eigen::Vector3f;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Evenly spaced count >= 2 stations over `length` no further apart than `max_spacing`.
int stationCount(double length, double max_spacing) {
  if (!(length > 0.0) || !(max_spacing > 0.0)) return 2;
  return std::max(2, static_cast<int>(std::ceil(length / max_spacing - 1e-9)) + 1);
}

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

template <typename T>
void readOptional(const YamlReader& r, const char* key, T* value);
template <>
void readOptional<double>(const YamlReader& r, const char* key, double* value) {
  *value = r.getDouble(key, *value);
}
template <>
void readOptional<int>(const YamlReader& r, const char* key, int* value) {
  *value = r.getInt(key, *value);
}
void readOptionalColor(const YamlReader& r, const char* key, Rgb8* value) {
  if (r.has(key)) *value = structural::readColor(r, key);
}

/// validate() reasons start with the field name, which is also the YAML key here.
void throwIfBad(const YamlReader& r, const std::string& reason) {
  if (reason.empty()) return;
  r.fail(reason.substr(0, reason.find(' ')), reason);
}

}  // namespace

// ================================================================================================
// Trellis

std::string TrellisParams::validate() const {
  Checker c;
  c.positive("row_length_m", row_length_m)
      .positive("post_spacing_m", post_spacing_m)
      .positive("post_height_m", post_height_m)
      .positive("post_radius_m", post_radius_m)
      .positive("end_post_radius_m", end_post_radius_m)
      .positive("wire_radius_m", wire_radius_m)
      .positive("crossarm_width_m", crossarm_width_m)
      .check(row_length_m / std::max(post_spacing_m, 1e-9) <= 10000.0, "post_spacing_m",
             "gives more than 10000 posts", post_spacing_m);
  if (!c.reason().empty()) return c.reason();
  for (std::size_t i = 0; i < wires.size(); ++i) {
    const auto& w = wires[i];
    if (!(w.height_m > 0.0) || !(w.height_m <= post_height_m))
      return "wires[" + std::to_string(i) + "].height_m must be in (0, post_height_m]";
    if (!std::isfinite(w.lateral_offset_m) || std::abs(w.lateral_offset_m) > 2.0)
      return "wires[" + std::to_string(i) + "].lateral_offset_m must be finite and within +-2 m";
  }
  return "";
}

int TrellisParams::postCount() const { return stationCount(row_length_m, post_spacing_m); }

TrellisParams loadTrellisParams(const YamlReader& r) {
  TrellisParams p;
  readOptional(r, "row_length_m", &p.row_length_m);
  readOptional(r, "post_spacing_m", &p.post_spacing_m);
  readOptional(r, "post_height_m", &p.post_height_m);
  readOptional(r, "post_radius_m", &p.post_radius_m);
  readOptional(r, "end_post_radius_m", &p.end_post_radius_m);
  readOptional(r, "wire_radius_m", &p.wire_radius_m);
  readOptional(r, "crossarm_width_m", &p.crossarm_width_m);
  readOptionalColor(r, "post_color", &p.post_color);
  readOptionalColor(r, "wire_color", &p.wire_color);
  if (r.has("wire_heights_m")) {
    // Shorthand: centred wires at these heights (no catch-wire pairs).
    if (r.has("wires")) r.fail("wire_heights_m", "give either wires or wire_heights_m, not both");
    p.wires.clear();
    for (double h : r.getDoubleList("wire_heights_m")) p.wires.push_back(TrellisWire{h, 0.0});
    const std::string reason = p.validate();
    if (reason.rfind("wires[", 0) == 0) r.fail("wire_heights_m", reason);
  }
  if (r.has("wires")) {
    p.wires.clear();
    for (const YamlReader& w : r.sequence("wires")) {
      TrellisWire wire;
      wire.height_m = w.getDouble("height_m");
      wire.lateral_offset_m = w.getDouble("lateral_offset_m", 0.0);
      p.wires.push_back(wire);
    }
  }
  const std::string reason = p.validate();
  if (reason.rfind("wires[", 0) == 0 && !r.has("wires") && !r.has("wire_heights_m")) r.fail("post_height_m", reason);
  if (reason.rfind("wires[", 0) == 0) {
    const std::size_t close = reason.find(']');
    const std::size_t index = std::stoul(reason.substr(6, close - 6));
    const std::string sub = reason.substr(close + 2, reason.find(' ') - close - 2);
    r.sequence("wires")[index].fail(sub, reason);
  }
  throwIfBad(r, reason);
  return p;
}

PlantGeometry generateTrellis(const TrellisParams& p, const PlantDetailParams& detail) {
  requireValid(p.validate(), "TrellisParams");
  PlantGeometry g;
  g.species = "trellis";
  PartTableBuilder table(&g);
  const int n = p.postCount();
  const float half = 0.5f * static_cast<float>(p.row_length_m);
  const int facets = roundFacets(detail);
  std::vector<float> xs(n);
  for (int i = 0; i < n; ++i) xs[i] = -half + static_cast<float>(p.row_length_m) * i / (n - 1);
  for (int i = 0; i < n; ++i) {
    const bool end = i == 0 || i == n - 1;
    const float r = static_cast<float>(end ? p.end_post_radius_m : p.post_radius_m);
    addRoundMember(&table, &g.mesh, Vector3f(xs[i], 0, 0), Vector3f(xs[i], 0, p.post_height_m), r, facets, true,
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
      addBoxMember(&table, &g.mesh, Vector3f(xs[i], -w, z), Vector3f(xs[i], w, z), cw, cw, Vector3f::UnitZ(),
                   p.post_color);
    }
  }
  for (const auto& w : p.wires) {
    const float y = static_cast<float>(w.lateral_offset_m), z = static_cast<float>(w.height_m);
    addRoundMember(&table, &g.mesh, Vector3f(-half, y, z), Vector3f(half, y, z), static_cast<float>(p.wire_radius_m), 3,
                   false, p.wire_color);
  }
  return g;
}

// ================================================================================================
// Greenhouse frame

std::string GreenhouseFrameParams::validate() const {
  Checker c;
  c.positive("length_m", length_m)
      .atLeast("spans", spans, 1)
      .atMost("spans", spans, 1000)
      .positive("span_width_m", span_width_m)
      .positive("post_spacing_m", post_spacing_m)
      .check(length_m / std::max(post_spacing_m, 1e-9) <= 10000.0, "post_spacing_m", "gives more than 10000 post lines",
             post_spacing_m)
      .positive("gutter_height_m", gutter_height_m)
      .check(ridge_height_m >= gutter_height_m, "ridge_height_m", "must be >= gutter_height_m", ridge_height_m)
      .atLeast("roof_segments", roof_segments, 2)
      .atMost("roof_segments", roof_segments, 64)
      .positive("post_width_m", post_width_m)
      .positive("gutter_width_m", gutter_width_m)
      .positive("gutter_depth_m", gutter_depth_m)
      .check(gutter_depth_m < gutter_height_m, "gutter_depth_m", "must be < gutter_height_m", gutter_depth_m)
      .positive("member_width_m", member_width_m);
  return c.reason();
}

int GreenhouseFrameParams::postLineCount() const { return stationCount(length_m, post_spacing_m); }

double GreenhouseFrameParams::roofHeightAt(double y_m) const {
  const double w = widthM();
  const double local = y_m + 0.5 * w;
  if (local <= 0.0 || local >= w) return gutter_height_m;
  const double t = std::fmod(local, span_width_m) / span_width_m;
  // Piecewise linear between the arch samples, exactly as meshed.
  const double seg = t * roof_segments;
  const int k = std::min(roof_segments - 1, static_cast<int>(std::floor(seg)));
  const double f = seg - k;
  const double z0 = std::sin(kPi * k / roof_segments), z1 = std::sin(kPi * (k + 1) / roof_segments);
  return gutter_height_m + (ridge_height_m - gutter_height_m) * (z0 + f * (z1 - z0));
}

GreenhouseFrameParams loadGreenhouseFrameParams(const YamlReader& r) {
  GreenhouseFrameParams p;
  readOptional(r, "length_m", &p.length_m);
  readOptional(r, "spans", &p.spans);
  readOptional(r, "span_width_m", &p.span_width_m);
  readOptional(r, "post_spacing_m", &p.post_spacing_m);
  readOptional(r, "gutter_height_m", &p.gutter_height_m);
  readOptional(r, "ridge_height_m", &p.ridge_height_m);
  readOptional(r, "roof_segments", &p.roof_segments);
  readOptional(r, "post_width_m", &p.post_width_m);
  readOptional(r, "gutter_width_m", &p.gutter_width_m);
  readOptional(r, "gutter_depth_m", &p.gutter_depth_m);
  readOptional(r, "member_width_m", &p.member_width_m);
  readOptionalColor(r, "color", &p.color);
  throwIfBad(r, p.validate());
  return p;
}

PlantGeometry generateGreenhouseFrame(const GreenhouseFrameParams& p, const PlantDetailParams& detail) {
  requireValid(p.validate(), "GreenhouseFrameParams");
  PlantGeometry g;
  g.species = "greenhouse_frame";
  PartTableBuilder table(&g);
  TriangleMesh* mesh = &g.mesh;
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
      addBoxMember(&table, mesh, Vector3f(xs[i], ys[j], 0), Vector3f(xs[i], ys[j], gh - gd), pw, pw, Vector3f::UnitX(),
                   p.color);
  // Gutters: top at gutter height; local x = up (depth), local y = across (width).
  for (int j = 0; j <= p.spans; ++j)
    addBoxMember(&table, mesh, Vector3f(-0.5f * L, ys[j], gh - 0.5f * gd), Vector3f(0.5f * L, ys[j], gh - 0.5f * gd), gd,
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
      const PartId id = table.add(PartType::kStructure, 0, kNoPart, pts.front(), structural::alongZ(pts.back() - pts.front()),
                                  Vector3f(mw, mw, structural::polylineLength(pts)));
      structural::growFor(mesh, 1024, 2048);
      appendTube(mesh, pts, radii, style, id, p.color);
      table.capsulePolyline(pts, radii, id);
    }
  }
  // Ridge beams.
  if (rh > gh) {
    for (int j = 0; j < p.spans; ++j) {
      const float y = ys[j] + 0.5f * span;
      addBoxMember(&table, mesh, Vector3f(-0.5f * L, y, rh), Vector3f(0.5f * L, y, rh), mw, mw, Vector3f::UnitZ(), p.color);
    }
  }
  return g;
}

// ================================================================================================
// Bench

std::string BenchParams::validate() const {
  Checker c;
  c.positive("length_m", length_m)
      .positive("width_m", width_m)
      .positive("top_thickness_m", top_thickness_m)
      .check(top_height_m > top_thickness_m, "top_height_m", "must be > top_thickness_m", top_height_m)
      .positive("leg_spacing_m", leg_spacing_m)
      .check(length_m / std::max(leg_spacing_m, 1e-9) <= 10000.0, "leg_spacing_m", "gives more than 10000 legs",
             leg_spacing_m)
      .positive("leg_width_m", leg_width_m)
      .check(2.0 * leg_width_m <= std::min(length_m, width_m), "leg_width_m", "must fit twice under the top",
             leg_width_m);
  return c.reason();
}

int BenchParams::legPairCount() const { return stationCount(length_m - leg_width_m, leg_spacing_m); }

BenchParams loadBenchParams(const YamlReader& r) {
  BenchParams p;
  readOptional(r, "length_m", &p.length_m);
  readOptional(r, "width_m", &p.width_m);
  readOptional(r, "top_height_m", &p.top_height_m);
  readOptional(r, "top_thickness_m", &p.top_thickness_m);
  readOptional(r, "leg_spacing_m", &p.leg_spacing_m);
  readOptional(r, "leg_width_m", &p.leg_width_m);
  readOptionalColor(r, "color", &p.color);
  throwIfBad(r, p.validate());
  return p;
}

namespace {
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
}  // namespace

PlantGeometry generateBench(const BenchParams& p, const PlantDetailParams&) {
  requireValid(p.validate(), "BenchParams");
  PlantGeometry g;
  g.species = "bench";
  PartTableBuilder table(&g);
  const float th = static_cast<float>(p.top_thickness_m), top = static_cast<float>(p.top_height_m);
  addSlab(&table, &g.mesh, Vector3f(0, 0, top - 0.5f * th), Vector3f(p.length_m, p.width_m, th), p.color);
  addLegs(&table, &g.mesh, static_cast<float>(p.length_m), static_cast<float>(p.width_m), static_cast<float>(p.leg_width_m),
          top - th, p.legPairCount(), 0.0f, p.color);
  return g;
}

// ================================================================================================
// Strawberry table

std::string StrawberryTableParams::validate() const {
  Checker c;
  c.positive("length_m", length_m)
      .atLeast("troughs", troughs, 1)
      .atMost("troughs", troughs, 100)
      .positive("trough_width_m", trough_width_m)
      .check(troughs == 1 || trough_spacing_m >= trough_width_m, "trough_spacing_m", "must be >= trough_width_m",
             trough_spacing_m)
      .positive("trough_depth_m", trough_depth_m)
      .check(rim_height_m > trough_depth_m, "rim_height_m", "must be > trough_depth_m", rim_height_m)
      .positive("wall_thickness_m", wall_thickness_m)
      .check(2.0 * wall_thickness_m < trough_width_m && wall_thickness_m < trough_depth_m, "wall_thickness_m",
             "must leave room inside the trough", wall_thickness_m)
      .nonNegative("substrate_below_rim_m", substrate_below_rim_m)
      .check(substrate_below_rim_m < trough_depth_m - wall_thickness_m, "substrate_below_rim_m",
             "must be < trough_depth_m - wall_thickness_m", substrate_below_rim_m)
      .positive("leg_spacing_m", leg_spacing_m)
      .check(length_m / std::max(leg_spacing_m, 1e-9) <= 10000.0, "leg_spacing_m", "gives more than 10000 legs",
             leg_spacing_m)
      .positive("leg_width_m", leg_width_m)
      .check(leg_width_m <= 0.5 * trough_width_m, "leg_width_m", "must be <= trough_width_m / 2", leg_width_m);
  return c.reason();
}

int StrawberryTableParams::legPairCount() const { return stationCount(length_m - leg_width_m, leg_spacing_m); }

StrawberryTableParams loadStrawberryTableParams(const YamlReader& r) {
  StrawberryTableParams p;
  readOptional(r, "length_m", &p.length_m);
  readOptional(r, "troughs", &p.troughs);
  readOptional(r, "trough_spacing_m", &p.trough_spacing_m);
  readOptional(r, "trough_width_m", &p.trough_width_m);
  readOptional(r, "trough_depth_m", &p.trough_depth_m);
  readOptional(r, "rim_height_m", &p.rim_height_m);
  readOptional(r, "wall_thickness_m", &p.wall_thickness_m);
  readOptional(r, "substrate_below_rim_m", &p.substrate_below_rim_m);
  readOptional(r, "leg_spacing_m", &p.leg_spacing_m);
  readOptional(r, "leg_width_m", &p.leg_width_m);
  readOptionalColor(r, "color", &p.color);
  readOptionalColor(r, "substrate_color", &p.substrate_color);
  throwIfBad(r, p.validate());
  return p;
}

namespace {
float troughCenterY(const StrawberryTableParams& p, int k) {
  return static_cast<float>((k - 0.5 * (p.troughs - 1)) * p.trough_spacing_m);
}
}  // namespace

PlantGeometry generateStrawberryTable(const StrawberryTableParams& p, const PlantDetailParams&) {
  requireValid(p.validate(), "StrawberryTableParams");
  PlantGeometry g;
  g.species = "strawberry_table";
  PartTableBuilder table(&g);
  const float L = static_cast<float>(p.length_m), tw = static_cast<float>(p.trough_width_m);
  const float depth = static_cast<float>(p.trough_depth_m), rim = static_cast<float>(p.rim_height_m);
  const float wt = static_cast<float>(p.wall_thickness_m);
  const float bottom = rim - depth;
  for (int k = 0; k < p.troughs; ++k) {
    const float y = troughCenterY(p, k);
    addSlab(&table, &g.mesh, Vector3f(0, y, bottom + 0.5f * wt), Vector3f(L, tw, wt), p.color);
    for (int side = -1; side <= 1; side += 2)
      addSlab(&table, &g.mesh, Vector3f(0, y + side * 0.5f * (tw - wt), bottom + 0.5f * depth), Vector3f(L, wt, depth),
              p.color);
    const float fill_bottom = bottom + wt, fill_top = static_cast<float>(p.plantingHeightM());
    addSlab(&table, &g.mesh, Vector3f(0, y, 0.5f * (fill_bottom + fill_top)),
            Vector3f(L, tw - 2 * wt, fill_top - fill_bottom), p.substrate_color);
    addLegs(&table, &g.mesh, L, tw, static_cast<float>(p.leg_width_m), bottom, p.legPairCount(), y, p.color);
  }
  return g;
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

std::string VerticalFarmRackParams::validate() const {
  Checker c;
  c.positive("length_m", length_m)
      .positive("depth_m", depth_m)
      .atLeast("tiers", tiers, 1)
      .atMost("tiers", tiers, 100)
      .positive("first_tier_height_m", first_tier_height_m)
      .positive("tray_thickness_m", tray_thickness_m)
      .check(first_tier_height_m > tray_thickness_m, "first_tier_height_m", "must be > tray_thickness_m",
             first_tier_height_m)
      .positive("light_thickness_m", light_thickness_m)
      .check(tiers == 1 || tier_spacing_m > tray_thickness_m + light_thickness_m + 0.05, "tier_spacing_m",
             "must leave >= 5 cm of growing room under the lights", tier_spacing_m)
      .positive("upright_width_m", upright_width_m)
      .check(2.0 * upright_width_m < std::min(length_m, depth_m), "upright_width_m", "must fit twice in the rack",
             upright_width_m)
      .positive("upright_spacing_m", upright_spacing_m)
      .check(length_m / std::max(upright_spacing_m, 1e-9) <= 10000.0, "upright_spacing_m", "gives more than 10000 uprights",
             upright_spacing_m)
      .check(top_light_gap_m > 0.05, "top_light_gap_m", "must be > 0.05", top_light_gap_m)
      .positive("light_width_m", light_width_m)
      .atLeast("lights_per_tier", lights_per_tier, 0)
      .check(lights_per_tier * light_width_m <= depth_m, "lights_per_tier", "bars do not fit across depth_m",
             lights_per_tier);
  return c.reason();
}

int VerticalFarmRackParams::uprightsPerSide() const { return stationCount(length_m - upright_width_m, upright_spacing_m); }

VerticalFarmRackParams loadVerticalFarmRackParams(const YamlReader& r) {
  VerticalFarmRackParams p;
  readOptional(r, "length_m", &p.length_m);
  readOptional(r, "depth_m", &p.depth_m);
  readOptional(r, "tiers", &p.tiers);
  readOptional(r, "first_tier_height_m", &p.first_tier_height_m);
  readOptional(r, "tier_spacing_m", &p.tier_spacing_m);
  readOptional(r, "tray_thickness_m", &p.tray_thickness_m);
  readOptional(r, "upright_width_m", &p.upright_width_m);
  readOptional(r, "upright_spacing_m", &p.upright_spacing_m);
  readOptional(r, "top_light_gap_m", &p.top_light_gap_m);
  readOptional(r, "light_thickness_m", &p.light_thickness_m);
  readOptional(r, "light_width_m", &p.light_width_m);
  readOptional(r, "lights_per_tier", &p.lights_per_tier);
  readOptionalColor(r, "frame_color", &p.frame_color);
  readOptionalColor(r, "tray_color", &p.tray_color);
  readOptionalColor(r, "light_color", &p.light_color);
  throwIfBad(r, p.validate());
  return p;
}

PlantGeometry generateVerticalFarmRack(const VerticalFarmRackParams& p, const PlantDetailParams&) {
  requireValid(p.validate(), "VerticalFarmRackParams");
  PlantGeometry g;
  g.species = "vertical_farm_rack";
  PartTableBuilder table(&g);
  TriangleMesh* mesh = &g.mesh;
  const float L = static_cast<float>(p.length_m), D = static_cast<float>(p.depth_m);
  const float uw = static_cast<float>(p.upright_width_m), tt = static_cast<float>(p.tray_thickness_m);
  const float lt = static_cast<float>(p.light_thickness_m), lw = static_cast<float>(p.light_width_m);
  const float top = static_cast<float>(p.uprightHeightM());
  addLegs(&table, mesh, L, D, uw, top, p.uprightsPerSide(), 0.0f, p.frame_color);
  // Trays sit between the uprights.
  const Vector3f tray_size(L - 2 * uw, D - 2 * uw, tt);
  for (int i = 0; i < p.tiers; ++i)
    addSlab(&table, mesh, Vector3f(0, 0, static_cast<float>(p.tierHeightM(i)) - 0.5f * tt), tray_size, p.tray_color);
  // Light bars: under each tray above a tier, and on the top frame over the top tier.
  for (int i = 0; i < p.tiers; ++i) {
    const float z_top = i + 1 < p.tiers ? static_cast<float>(p.tierHeightM(i + 1)) - tt : top;
    for (int b = 0; b < p.lights_per_tier; ++b) {
      const float y = (b - 0.5f * (p.lights_per_tier - 1)) * (D / p.lights_per_tier);
      addSlab(&table, mesh, Vector3f(0, y, z_top - 0.5f * lt), Vector3f(L - 2 * uw, lw, lt), p.light_color);
    }
  }
  return g;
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

// ================================================================================================

std::vector<std::string> structureTypeNames() {
  return {"bench", "greenhouse_frame", "strawberry_table", "trellis", "vertical_farm_rack"};
}

void addStructureKeys(const std::string& type, ConfigSchema* schema) {
  // The keys each load*Params reads, in its order: numbers, integers, colours ([r, g, b]).
  struct Keys {
    std::vector<const char*> numbers, integers, colors;
  };
  Keys k;
  if (type == "trellis") {
    k = {{"row_length_m", "post_spacing_m", "post_height_m", "post_radius_m", "end_post_radius_m", "wire_radius_m",
          "crossarm_width_m"},
         {},
         {"post_color", "wire_color"}};
    ConfigSchema wire;
    wire.number("height_m").required().number("lateral_offset_m");
    schema->numbers("wire_heights_m").mapList("wires", wire);
  } else if (type == "greenhouse_frame") {
    k = {{"length_m", "span_width_m", "post_spacing_m", "gutter_height_m", "ridge_height_m", "post_width_m",
          "gutter_width_m", "gutter_depth_m", "member_width_m"},
         {"spans", "roof_segments"},
         {"color"}};
  } else if (type == "bench") {
    k = {{"length_m", "width_m", "top_height_m", "top_thickness_m", "leg_spacing_m", "leg_width_m"}, {}, {"color"}};
  } else if (type == "strawberry_table") {
    k = {{"length_m", "trough_spacing_m", "trough_width_m", "trough_depth_m", "rim_height_m", "wall_thickness_m",
          "substrate_below_rim_m", "leg_spacing_m", "leg_width_m"},
         {"troughs"},
         {"color", "substrate_color"}};
  } else if (type == "vertical_farm_rack") {
    k = {{"length_m", "depth_m", "first_tier_height_m", "tier_spacing_m", "tray_thickness_m", "upright_width_m",
          "upright_spacing_m", "top_light_gap_m", "light_thickness_m", "light_width_m"},
         {"tiers", "lights_per_tier"},
         {"frame_color", "tray_color", "light_color"}};
  }
  for (const char* key : k.numbers) schema->number(key);
  for (const char* key : k.integers) schema->integer(key);
  for (const char* key : k.colors) schema->numbers(key, 3, ConfigRange::closed(0, 255));
}

PlantGeometry generateStructure(const std::string& type, const YamlReader& reader, const PlantDetailParams& detail) {
  if (type == "trellis") return generateTrellis(loadTrellisParams(reader), detail);
  if (type == "greenhouse_frame") return generateGreenhouseFrame(loadGreenhouseFrameParams(reader), detail);
  if (type == "bench") return generateBench(loadBenchParams(reader), detail);
  if (type == "strawberry_table") return generateStrawberryTable(loadStrawberryTableParams(reader), detail);
  if (type == "vertical_farm_rack") return generateVerticalFarmRack(loadVerticalFarmRackParams(reader), detail);
  std::string valid;
  for (const auto& n : structureTypeNames()) valid += (valid.empty() ? "" : ", ") + n;
  reader.fail("type", "unknown structure type '" + type + "'; valid types: " + valid);
}

}  // namespace agri_fly
