#include "agri_fly/plants/structural_plants.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agri_fly/common/random.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/mesh_builders.h"
#include "structural_builder.h"

namespace agri_fly {

using structural::alongZ;
using structural::Checker;
using structural::leafFrame;
using structural::PartTableBuilder;
using Eigen::Vector3f;

namespace {

constexpr float kPi = 3.14159265358979f;

// Every random draw happens whatever the detail, so the part table never depends on detail.
// Each organ family draws from its own derived stream, so e.g. more leaves do not move berries.
enum Stream : std::uint64_t { kStreamWood = 1, kStreamLeaves = 2, kStreamFruit = 3 };

float uniformF(Random& rng, double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); }

Vector3f radial(float azimuth) { return Vector3f(std::cos(azimuth), std::sin(azimuth), 0.0f); }

/// Unit direction with polar angle `lean` from +z toward azimuth `az`.
Vector3f leaning(float lean, float az) {
  return Vector3f(std::sin(lean) * std::cos(az), std::sin(lean) * std::sin(az), std::cos(lean));
}

/// What the detail settings mesh.
struct MeshPolicy {
  explicit MeshPolicy(const PlantDetailParams& d) : detail(d) {
    leaf_style.segments_along = d.leaf_single_quad ? 0 : 3;
    leaf_style.segments_across = 2;
  }
  bool meshLevel(int level) const { return level <= detail.max_meshed_level; }
  int facets(int level) const { return std::max(3, level == 0 ? detail.trunk_facets : detail.branch_facets); }
  /// Small organs (berries) get fewer subdivisions than the detail's fruit default.
  int smallFruitSubdivisions() const { return std::max(0, detail.fruit_subdivisions - 2); }
  int fruitSubdivisions() const { return std::max(0, std::min(5, detail.fruit_subdivisions)); }

  const PlantDetailParams& detail;
  LeafStyle leaf_style;
};

void meshStem(TriangleMesh* mesh, const MeshPolicy& policy, int level, const std::vector<Vector3f>& points,
              const std::vector<float>& radii, PartId part, Rgb8 color, bool cap_start = false) {
  if (!policy.meshLevel(level)) return;
  TubeStyle style;
  style.facets = policy.facets(level);
  style.cap_start = cap_start;
  style.cap_end = true;
  structural::growFor(mesh, 1024, 2048);
  appendTube(mesh, points, radii, style, part, color);
}

/// Adds a leaf part whose pose is the blade centre and meshes it when leaves are on.
PartId addLeaf(PartTableBuilder* table, TriangleMesh* mesh, const MeshPolicy& policy, PartId parent,
               const Vector3f& base_m, const Eigen::Matrix3f& frame, float length_m, float width_m, Rgb8 color,
               LeafOutline outline, float fold_rad = 0.0f) {
  const Eigen::Quaternionf q(frame);
  const Vector3f center = base_m + frame.col(1) * (0.5f * length_m);
  const PartId id = table->add(PartType::kLeaf, 0, parent, center, q, Vector3f(width_m, length_m, 0.0f));
  if (policy.detail.leaves) {
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.linear() = frame;
    pose.translation() = base_m;
    LeafStyle style = policy.leaf_style;
    style.outline = outline;
    style.fold_rad = style.segments_along > 0 ? fold_rad : 0.0f;  // a single quad stays flat
    structural::growFor(mesh, 1024, 2048);
    appendLeaf(mesh, pose, length_m, width_m, style, id, color);
  }
  return id;
}

void requireValid(const std::string& reason, const char* what) {
  if (!reason.empty()) throw std::invalid_argument(std::string(what) + ": " + reason);
}

}  // namespace

// ================================================================================================
// VSP grapevine

std::string VspGrapevineParams::validate() const {
  Checker c;
  c.positive("trunk_height_m", trunk_height_m)
      .positive("trunk_radius_m", trunk_radius_m)
      .check(cordon_height_m >= trunk_height_m, "cordon_height_m", "must be >= trunk_height_m", cordon_height_m)
      .positive("cordon_radius_m", cordon_radius_m)
      .check(cordon_length_m > cordon_height_m - trunk_height_m, "cordon_length_m",
             "must exceed the cordon rise (cordon_height_m - trunk_height_m)", cordon_length_m)
      .atLeast("shoots_per_cordon", shoots_per_cordon, 1)
      .positive("shoot_length_m", shoot_length_m)
      .nonNegative("shoot_length_spread_m", shoot_length_spread_m)
      .check(shoot_length_spread_m < shoot_length_m, "shoot_length_spread_m", "must be < shoot_length_m",
             shoot_length_spread_m)
      .positive("shoot_radius_m", shoot_radius_m)
      .nonNegative("shoot_lean_max_rad", shoot_lean_max_rad)
      .atMost("shoot_lean_max_rad", shoot_lean_max_rad, 1.5)
      .nonNegative("shoot_tip_curve_rad", shoot_tip_curve_rad)
      .atMost("shoot_tip_curve_rad", shoot_tip_curve_rad, 3.0)
      .atLeast("shoot_segments", shoot_segments, 1)
      .atMost("shoot_segments", shoot_segments, 64)
      .positive("leaf_width_m", leaf_width_m)
      .nonNegative("leaf_size_spread_fraction", leaf_size_spread_fraction)
      .atMost("leaf_size_spread_fraction", leaf_size_spread_fraction, 0.9)
      .positive("leaf_spacing_fraction", leaf_spacing_fraction)
      .nonNegative("petiole_length_m", petiole_length_m)
      .nonNegative("clusters_per_shoot", clusters_per_shoot)
      .atMost("clusters_per_shoot", clusters_per_shoot, 10)
      .atLeast("berries_per_cluster", berries_per_cluster, 1)
      .nonNegative("berries_per_cluster_spread", berries_per_cluster_spread)
      .check(berries_per_cluster_spread < berries_per_cluster, "berries_per_cluster_spread",
             "must be < berries_per_cluster", berries_per_cluster_spread)
      .positive("berry_radius_m", berry_radius_m)
      .positive("cluster_radius_m", cluster_radius_m)
      .positive("cluster_height_m", cluster_height_m);
  if (c.reason().empty() && shoot_length_m - shoot_length_spread_m < leaf_spacing_fraction * leaf_width_m)
    return "shoot_length_m minus its spread must hold at least one leaf node (leaf_spacing_fraction * leaf_width_m)";
  if (c.reason().empty() && fruit_type.empty()) return "fruit_type must not be empty";
  return c.reason();
}

VspGrapevineParams loadVspGrapevineParams(const YamlReader& f) {
  VspGrapevineParams p;
  const std::vector<structural::DoubleField> doubles = {
      {"trunk.height_m", "trunk_height_m", &p.trunk_height_m},
      {"trunk.radius_m", "trunk_radius_m", &p.trunk_radius_m},
      {"cordon.height_m", "cordon_height_m", &p.cordon_height_m},
      {"cordon.radius_m", "cordon_radius_m", &p.cordon_radius_m},
      {"cordon.length_m", "cordon_length_m", &p.cordon_length_m},
      {"shoots.length_m", "shoot_length_m", &p.shoot_length_m},
      {"shoots.length_spread_m", "shoot_length_spread_m", &p.shoot_length_spread_m},
      {"shoots.radius_m", "shoot_radius_m", &p.shoot_radius_m},
      {"shoots.lean_max_rad", "shoot_lean_max_rad", &p.shoot_lean_max_rad},
      {"shoots.tip_curve_rad", "shoot_tip_curve_rad", &p.shoot_tip_curve_rad},
      {"leaves.width_m", "leaf_width_m", &p.leaf_width_m},
      {"leaves.size_spread_fraction", "leaf_size_spread_fraction", &p.leaf_size_spread_fraction},
      {"leaves.spacing_fraction", "leaf_spacing_fraction", &p.leaf_spacing_fraction},
      {"leaves.petiole_length_m", "petiole_length_m", &p.petiole_length_m},
      {"fruit.clusters_per_shoot", "clusters_per_shoot", &p.clusters_per_shoot},
      {"fruit.radius_m", "berry_radius_m", &p.berry_radius_m},
      {"fruit.cluster_radius_m", "cluster_radius_m", &p.cluster_radius_m},
      {"fruit.cluster_height_m", "cluster_height_m", &p.cluster_height_m},
  };
  const std::vector<structural::IntField> ints = {
      {"shoots.per_cordon", "shoots_per_cordon", &p.shoots_per_cordon},
      {"shoots.segments", "shoot_segments", &p.shoot_segments},
      {"fruit.berries_per_cluster", "berries_per_cluster", &p.berries_per_cluster},
      {"fruit.berries_per_cluster_spread", "berries_per_cluster_spread", &p.berries_per_cluster_spread},
  };
  const std::vector<structural::ColorField> colors = {
      {"wood_color", &p.colors.wood}, {"leaves.color", &p.colors.leaf}, {"fruit.color", &p.colors.fruit}};
  p.species = structural::readSpeciesFile(f, "vsp_grapevine", doubles, ints, colors, {"fruit.type"});
  p.fruit_type = f.getString("fruit.type");
  if (p.fruit_type.empty()) f.fail("fruit.type", "must not be empty");
  structural::throwValidation(f, p.validate(), doubles, ints);
  return p;
}

PlantGeometry generateVspGrapevine(const VspGrapevineParams& p, std::uint64_t seed, const PlantDetailParams& detail) {
  requireValid(p.validate(), "VspGrapevineParams");
  requireValid(detail.validate(), "PlantDetailParams");
  PlantGeometry g;
  g.species = p.species;
  PartTableBuilder table(&g);
  TriangleMesh* mesh = &g.mesh;
  const MeshPolicy policy(detail);
  Random wood_rng(Random::deriveSeed(seed, kStreamWood));
  Random leaf_rng(Random::deriveSeed(seed, kStreamLeaves));
  Random fruit_rng(Random::deriveSeed(seed, kStreamFruit));

  {
    // Berries dominate: reserve for the most a vine can have so the mesh never reallocates.
    const std::size_t clusters = 2 * p.shoots_per_cordon * static_cast<std::size_t>(std::ceil(p.clusters_per_shoot));
    const std::size_t berries = clusters * static_cast<std::size_t>(p.berries_per_cluster + p.berries_per_cluster_spread);
    const std::size_t berry_tris = detail.fruit_subdivisions == 0 ? 8 : icosphereTriangleCount(policy.smallFruitSubdivisions());
    reserveMore(mesh, berries * (berry_tris / 2 + 2) + 20000, berries * berry_tris + 20000);
  }
  const float th = static_cast<float>(p.trunk_height_m), ch = static_cast<float>(p.cordon_height_m);
  const float tr = static_cast<float>(p.trunk_radius_m), cr = static_cast<float>(p.cordon_radius_m);

  // Trunk: straight and vertical, so the cordon wire height is exact.
  const std::vector<Vector3f> trunk_pts = {Vector3f::Zero(), Vector3f(0, 0, th)};
  const std::vector<float> trunk_r = {tr, tr * 0.85f};
  const PartId trunk = table.add(PartType::kTrunk, 0, kNoPart, Vector3f::Zero(), Eigen::Quaternionf::Identity(),
                                 Vector3f(2 * tr, 2 * tr, th));
  table.capsulePolyline(trunk_pts, trunk_r, trunk);
  meshStem(mesh, policy, 0, trunk_pts, trunk_r, trunk, p.colors.wood);

  const float rise = ch - th;  // the trunk head bends up to the wire over a run equal to the rise (45 deg)
  const float arm = static_cast<float>(p.cordon_length_m);
  const float leaf_spacing = static_cast<float>(p.leaf_spacing_fraction * p.leaf_width_m);
  for (int side_index = 0; side_index < 2; ++side_index) {
    const float side = side_index == 0 ? 1.0f : -1.0f;
    std::vector<Vector3f> cordon_pts = {Vector3f(0, 0, th)};
    if (rise > 1e-3f) cordon_pts.push_back(Vector3f(side * rise, 0, ch));
    cordon_pts.push_back(Vector3f(side * arm, 0, ch));
    std::vector<float> cordon_r(cordon_pts.size(), cr);
    cordon_r.back() = 0.6f * cr;
    const float cordon_len = structural::polylineLength(cordon_pts);
    const PartId cordon = table.add(PartType::kBranch, 1, trunk, cordon_pts.front(),
                                    alongZ(cordon_pts.back() - cordon_pts.front()), Vector3f(2 * cr, 2 * cr, cordon_len));
    table.capsulePolyline(cordon_pts, cordon_r, cordon);
    meshStem(mesh, policy, 1, cordon_pts, cordon_r, cordon, p.colors.wood);

    const float usable = arm - rise;
    for (int i = 0; i < p.shoots_per_cordon; ++i) {
      // Shoots are spread evenly along the horizontal part of the arm (spur pruning keeps them regular).
      const float x = side * (rise + (i + 0.5f) * usable / p.shoots_per_cordon);
      const float shoot_len = uniformF(wood_rng, p.shoot_length_m - p.shoot_length_spread_m,
                                       p.shoot_length_m + p.shoot_length_spread_m);
      const float lean = uniformF(wood_rng, 0.0, p.shoot_lean_max_rad);
      const float az = uniformF(wood_rng, 0.0, 2.0 * kPi);
      std::vector<Vector3f> pts = {Vector3f(x, 0, ch + 0.8f * cr)};
      const int segs = p.shoot_segments;
      for (int k = 0; k < segs; ++k) {
        const float u = segs > 1 ? static_cast<float>(k) / (segs - 1) : 0.0f;
        const float angle = lean + static_cast<float>(p.shoot_tip_curve_rad) * u * u;
        pts.push_back(pts.back() + (shoot_len / segs) * leaning(angle, az));
      }
      const float sr = static_cast<float>(p.shoot_radius_m);
      std::vector<float> radii(pts.size());
      for (std::size_t k = 0; k < pts.size(); ++k) radii[k] = sr * (1.0f - 0.5f * k / (pts.size() - 1));
      const PartId shoot = table.add(PartType::kBranch, 2, cordon, pts.front(), alongZ(pts.back() - pts.front()),
                                     Vector3f(2 * sr, 2 * sr, shoot_len));
      table.capsulePolyline(pts, radii, shoot);
      meshStem(mesh, policy, 2, pts, radii, shoot, p.colors.wood);

      // Leaves alternate across the row (+y / -y) at every node.
      const int nodes = std::max(1, static_cast<int>(std::floor(shoot_len / leaf_spacing)));
      std::vector<int> node_side(nodes);
      for (int k = 0; k < nodes; ++k) {
        const float s = (k + 0.5f) * leaf_spacing;
        const Vector3f node = structural::pointAtArc(pts, s);
        node_side[k] = (k % 2 == 0) ? 1 : -1;
        const float out_az = (node_side[k] > 0 ? 0.5f * kPi : -0.5f * kPi) + uniformF(leaf_rng, -0.5, 0.5);
        const Vector3f out = radial(out_az);
        const float hang = uniformF(leaf_rng, 0.3, 1.1);  // blades hang below the petiole, facing out of the row
        const float scale = 1.0f + uniformF(leaf_rng, -p.leaf_size_spread_fraction, p.leaf_size_spread_fraction);
        const float w = static_cast<float>(p.leaf_width_m) * scale;
        const Vector3f blade_dir = (std::cos(hang) * out - std::sin(hang) * Vector3f::UnitZ()).normalized();
        const Vector3f base = node + static_cast<float>(p.petiole_length_m) * scale * (out + 0.3f * Vector3f::UnitZ()).normalized();
        const PartId leaf = addLeaf(&table, mesh, policy, shoot, base, leafFrame(blade_dir, out + Vector3f::UnitZ()),
                                    w, w, p.colors.leaf, LeafOutline::kRound);
        if (policy.detail.leaves && !policy.detail.leaf_single_quad && p.petiole_length_m > 0.0) {
          structural::growFor(mesh, 1024, 2048);
          appendCylinder(mesh, node, base, 0.5f * sr, 3, false, leaf, p.colors.leaf);
        }
      }

      // Clusters hang from the basal nodes, opposite the leaf there.
      const int whole = static_cast<int>(std::floor(p.clusters_per_shoot));
      const int clusters = whole + (fruit_rng.bernoulli(p.clusters_per_shoot - whole) ? 1 : 0);
      for (int c = 0; c < clusters; ++c) {
        const int k = std::min(nodes - 1, 1 + c);
        const Vector3f node = structural::pointAtArc(pts, (k + 0.5f) * leaf_spacing);
        const Vector3f out = radial(node_side[k] > 0 ? -0.5f * kPi : 0.5f * kPi);
        const float height = static_cast<float>(p.cluster_height_m) * uniformF(fruit_rng, 0.7, 1.0);
        const Vector3f axis = (0.35f * out - Vector3f::UnitZ() +
                               Vector3f(uniformF(fruit_rng, -0.2, 0.2), uniformF(fruit_rng, -0.2, 0.2), 0.0f))
                                  .normalized();
        const Vector3f top = node + 0.02f * out;
        const float rachis_r = std::max(0.0015f, 0.4f * sr);
        const std::vector<Vector3f> rachis_pts = {top, top + height * axis};
        const std::vector<float> rachis_r_v = {rachis_r, 0.5f * rachis_r};
        const PartId rachis = table.add(PartType::kBranch, 3, shoot, top, alongZ(axis),
                                        Vector3f(2 * rachis_r, 2 * rachis_r, height));
        table.capsulePolyline(rachis_pts, rachis_r_v, rachis);
        if (policy.meshLevel(3)) {
          TubeStyle style;
          style.facets = 3;
          structural::growFor(mesh, 1024, 2048);
          appendTube(mesh, rachis_pts, rachis_r_v, style, rachis, p.colors.wood);
        }
        const int berries = fruit_rng.uniformInt(p.berries_per_cluster - p.berries_per_cluster_spread,
                                                 p.berries_per_cluster + p.berries_per_cluster_spread);
        const Eigen::Matrix3f frame = structural::frameZX(axis, Vector3f::UnitX());
        const Eigen::Quaternionf hang_q = alongZ(-axis);
        for (int b = 0; b < berries; ++b) {
          // A cone, widest at the shoulder: radius shrinks to 20 % at the tip.
          const float t = uniformF(fruit_rng, 0.05, 1.0);
          const float cone_r = static_cast<float>(p.cluster_radius_m) * (1.0f - 0.8f * t);
          const float rho = cone_r * std::sqrt(uniformF(fruit_rng, 0.0, 1.0));
          const float phi = uniformF(fruit_rng, 0.0, 2.0 * kPi);
          const float br = static_cast<float>(p.berry_radius_m) * (1.0f + uniformF(fruit_rng, -0.1, 0.1));
          const Vector3f center = top + t * height * axis +
                                  rho * (std::cos(phi) * frame.col(0) + std::sin(phi) * frame.col(1));
          const PartId berry = table.add(PartType::kFruit, 0, rachis, center, hang_q, Vector3f::Constant(2 * br));
          structural::growFor(mesh, 1024, 2048);
          if (detail.fruit_subdivisions == 0) {
            structural::appendOctahedron(mesh, center, br, berry, p.colors.fruit);
          } else {
            appendSphere(mesh, center, br, policy.smallFruitSubdivisions(), berry, p.colors.fruit);
          }
        }
      }
    }
  }
  return g;
}

// ================================================================================================
// Strawberry

std::string StrawberryParams::validate() const {
  Checker c;
  c.positive("crown_radius_m", crown_radius_m)
      .positive("crown_height_m", crown_height_m)
      .check(plant_height_m > crown_height_m, "plant_height_m", "must be > crown_height_m", plant_height_m)
      .atLeast("stems_per_plant", stems_per_plant, 1)
      .positive("stem_radius_m", stem_radius_m)
      .nonNegative("stem_height_spread_fraction", stem_height_spread_fraction)
      .atMost("stem_height_spread_fraction", stem_height_spread_fraction, 0.9)
      .nonNegative("stem_lean_min_rad", stem_lean_min_rad)
      .check(stem_lean_max_rad >= stem_lean_min_rad, "stem_lean_max_rad", "must be >= stem_lean_min_rad",
             stem_lean_max_rad)
      .atMost("stem_lean_max_rad", stem_lean_max_rad, 1.4)
      .atLeast("leaflets_per_leaf", leaflets_per_leaf, 1)
      .atMost("leaflets_per_leaf", leaflets_per_leaf, 9)
      .positive("leaf_length_m", leaf_length_m)
      .positive("leaf_width_fraction", leaf_width_fraction)
      .fraction("clusters_per_stem", clusters_per_stem)
      .atLeast("fruit_per_cluster_min", fruit_per_cluster_min, 0)
      .check(fruit_per_cluster_max >= fruit_per_cluster_min, "fruit_per_cluster_max",
             "must be >= fruit_per_cluster_min", fruit_per_cluster_max)
      .positive("fruit_radius_m", fruit_radius_m)
      .atLeast("fruit_elongation", fruit_elongation, 0.5)
      .atMost("fruit_elongation", fruit_elongation, 3.0)
      .positive("peduncle_reach_m", peduncle_reach_m)
      .positive("peduncle_radius_m", peduncle_radius_m)
      .fraction("flower_fraction", flower_fraction)
      .positive("flower_radius_m", flower_radius_m)
      .nonNegative("fruit_hang_below_crown_m", fruit_hang_below_crown_m)
      .atMost("fruit_hang_below_crown_m", fruit_hang_below_crown_m, 5.0);
  return c.reason();
}

StrawberryParams loadStrawberryParams(const YamlReader& f) {
  StrawberryParams p;
  const std::vector<structural::DoubleField> doubles = {
      {"crown.radius_m", "crown_radius_m", &p.crown_radius_m},
      {"crown.height_m", "crown_height_m", &p.crown_height_m},
      {"plant_height_m", "plant_height_m", &p.plant_height_m},
      {"stems.radius_m", "stem_radius_m", &p.stem_radius_m},
      {"stems.height_spread_fraction", "stem_height_spread_fraction", &p.stem_height_spread_fraction},
      {"stems.lean_min_rad", "stem_lean_min_rad", &p.stem_lean_min_rad},
      {"stems.lean_max_rad", "stem_lean_max_rad", &p.stem_lean_max_rad},
      {"leaves.length_m", "leaf_length_m", &p.leaf_length_m},
      {"leaves.width_fraction", "leaf_width_fraction", &p.leaf_width_fraction},
      {"fruit.clusters_per_stem", "clusters_per_stem", &p.clusters_per_stem},
      {"fruit.radius_m", "fruit_radius_m", &p.fruit_radius_m},
      {"fruit.elongation", "fruit_elongation", &p.fruit_elongation},
      {"fruit.peduncle_reach_m", "peduncle_reach_m", &p.peduncle_reach_m},
      {"fruit.peduncle_radius_m", "peduncle_radius_m", &p.peduncle_radius_m},
      {"fruit.hang_below_crown_m", "fruit_hang_below_crown_m", &p.fruit_hang_below_crown_m},
      {"flowers.fraction", "flower_fraction", &p.flower_fraction},
      {"flowers.radius_m", "flower_radius_m", &p.flower_radius_m},
  };
  const std::vector<structural::IntField> ints = {
      {"stems.count", "stems_per_plant", &p.stems_per_plant},
      {"leaves.leaflets_per_leaf", "leaflets_per_leaf", &p.leaflets_per_leaf},
      {"fruit.per_cluster_min", "fruit_per_cluster_min", &p.fruit_per_cluster_min},
      {"fruit.per_cluster_max", "fruit_per_cluster_max", &p.fruit_per_cluster_max},
  };
  const std::vector<structural::ColorField> colors = {
      {"wood_color", &p.colors.wood}, {"leaves.color", &p.colors.leaf}, {"fruit.color", &p.colors.fruit},
      {"flowers.color", &p.flower_color}};
  p.species = structural::readSpeciesFile(f, "strawberry", doubles, ints, colors, {"fruit.type"});
  p.fruit_type = f.getString("fruit.type");
  if (p.fruit_type.empty()) f.fail("fruit.type", "must not be empty");
  structural::throwValidation(f, p.validate(), doubles, ints);
  return p;
}

PlantGeometry generateStrawberry(const StrawberryParams& p, std::uint64_t seed, const PlantDetailParams& detail) {
  requireValid(p.validate(), "StrawberryParams");
  requireValid(detail.validate(), "PlantDetailParams");
  PlantGeometry g;
  g.species = p.species;
  PartTableBuilder table(&g);
  TriangleMesh* mesh = &g.mesh;
  const MeshPolicy policy(detail);
  Random wood_rng(Random::deriveSeed(seed, kStreamWood));
  Random leaf_rng(Random::deriveSeed(seed, kStreamLeaves));
  Random fruit_rng(Random::deriveSeed(seed, kStreamFruit));

  const float crown_r = static_cast<float>(p.crown_radius_m), crown_h = static_cast<float>(p.crown_height_m);
  const std::vector<Vector3f> crown_pts = {Vector3f::Zero(), Vector3f(0, 0, crown_h)};
  const std::vector<float> crown_rv = {crown_r, 0.8f * crown_r};
  const PartId crown = table.add(PartType::kTrunk, 0, kNoPart, Vector3f::Zero(), Eigen::Quaternionf::Identity(),
                                 Vector3f(2 * crown_r, 2 * crown_r, crown_h));
  table.capsulePolyline(crown_pts, crown_rv, crown);
  meshStem(mesh, policy, 0, crown_pts, crown_rv, crown, p.colors.wood);

  const float golden = 2.39996323f;
  const float sr = static_cast<float>(p.stem_radius_m);
  for (int i = 0; i < p.stems_per_plant; ++i) {
    const float az = i * golden + uniformF(wood_rng, -0.3, 0.3);
    const float lean = uniformF(wood_rng, p.stem_lean_min_rad, p.stem_lean_max_rad);
    const float tip_h = static_cast<float>(p.plant_height_m) * (1.0f - uniformF(wood_rng, 0.0, p.stem_height_spread_fraction));
    const float rise = tip_h - crown_h;
    const float reach = rise * std::tan(lean);
    const Vector3f base = Vector3f(0, 0, crown_h) + 0.5f * crown_r * radial(az);
    // Petioles leave the crown steeply and arch outward: horizontal offset grows as u^1.5.
    std::vector<Vector3f> pts;
    const int segs = 4;
    for (int k = 0; k <= segs; ++k) {
      const float u = static_cast<float>(k) / segs;
      pts.push_back(base + reach * std::pow(u, 1.5f) * radial(az) + rise * u * Vector3f::UnitZ());
    }
    std::vector<float> radii(pts.size(), sr);
    radii.back() = 0.7f * sr;
    const float stem_len = structural::polylineLength(pts);
    const PartId stem = table.add(PartType::kBranch, 1, crown, pts.front(), alongZ(pts.back() - pts.front()),
                                  Vector3f(2 * sr, 2 * sr, stem_len));
    table.capsulePolyline(pts, radii, stem);
    meshStem(mesh, policy, 1, pts, radii, stem, p.colors.wood);

    // Leaflets fan out from the petiole tip, close to horizontal, upper face up.
    const int n = p.leaflets_per_leaf;
    for (int k = 0; k < n; ++k) {
      const float fan = n > 1 ? (-0.5f + static_cast<float>(k) / (n - 1)) * std::min(2.4f, 0.9f * (n - 1)) : 0.0f;
      const float leaf_az = az + fan + uniformF(leaf_rng, -0.15, 0.15);
      const float tilt = uniformF(leaf_rng, -0.35, 0.35);
      const float len = static_cast<float>(p.leaf_length_m) * (1.0f + uniformF(leaf_rng, -0.15, 0.15));
      const Vector3f dir = (std::cos(tilt) * radial(leaf_az) + std::sin(tilt) * Vector3f::UnitZ()).normalized();
      addLeaf(&table, mesh, policy, stem, pts.back(), leafFrame(dir, Vector3f::UnitZ()), len,
              len * static_cast<float>(p.leaf_width_fraction), p.colors.leaf, LeafOutline::kOvate);
    }

    // Fruit trusses come from the crown, arch out past the leaves and hang the berries low.
    if (!fruit_rng.bernoulli(p.clusters_per_stem)) continue;
    const float az_jitter = uniformF(fruit_rng, -0.5, 0.5);
    // Over a trough (hang > 0) trusses hang over its two rims, i.e. toward +-y of a plant whose x
    // runs along the trough; in a bed they follow their petiole.
    const bool over_rim = p.fruit_hang_below_crown_m > 0.0;
    const float f_az = over_rim ? (std::sin(az) >= 0.0f ? 0.5f : -0.5f) * kPi + 0.6f * az_jitter : az + az_jitter;
    const float reach_f = static_cast<float>(p.peduncle_reach_m) * uniformF(fruit_rng, 0.8, 1.2);
    const float peak = static_cast<float>(p.plant_height_m) * uniformF(fruit_rng, 0.3, 0.6);
    const float hang = static_cast<float>(p.fruit_hang_below_crown_m);
    const float end_draw = uniformF(fruit_rng, 0.1, 0.3);
    // In a bed the truss ends above the soil; over a trough rim it hangs below the crown.
    const float end_h = hang > 0.0f ? -hang * (0.2f + end_draw)
                                    : std::max(crown_h, static_cast<float>(p.plant_height_m) * end_draw);
    const std::vector<Vector3f> ped = {Vector3f(0, 0, crown_h), 0.5f * reach_f * radial(f_az) + Vector3f(0, 0, peak),
                                       reach_f * radial(f_az) + Vector3f(0, 0, end_h)};
    const float pr = static_cast<float>(p.peduncle_radius_m);
    const std::vector<float> ped_r(ped.size(), pr);
    const PartId peduncle = table.add(PartType::kBranch, 1, crown, ped.front(), alongZ(ped.back() - ped.front()),
                                      Vector3f(2 * pr, 2 * pr, structural::polylineLength(ped)));
    table.capsulePolyline(ped, ped_r, peduncle);
    meshStem(mesh, policy, 1, ped, ped_r, peduncle, p.colors.wood);
    const int count = fruit_rng.uniformInt(p.fruit_per_cluster_min, p.fruit_per_cluster_max);
    const float fr = static_cast<float>(p.fruit_radius_m);
    const float half_len = fr * static_cast<float>(p.fruit_elongation);
    for (int k = 0; k < count; ++k) {
      // Each berry hangs from the truss end on its own short pedicel, spread around it.
      const float spread_az = f_az + 2.0f * kPi * k / std::max(1, count) + uniformF(fruit_rng, -0.3, 0.3);
      const float r = fr * (1.0f + uniformF(fruit_rng, -0.15, 0.15));
      // Over a rim the berries of a truss spread along it (x), so none swings back over the trough.
      const Vector3f spread_dir = over_rim ? Vector3f(std::cos(spread_az) >= 0.0f ? 1.0f : -1.0f, 0, 0) : radial(spread_az);
      const Vector3f offset = (count > 1 ? 1.1f * fr : 0.0f) * spread_dir;
      Vector3f center = ped.back() + offset - (half_len + 0.01f) * Vector3f::UnitZ();
      // Fruit rest on the soil (or hang no lower than allowed) at worst.
      center.z() = std::max(center.z(), r * std::max(1.0f, static_cast<float>(p.fruit_elongation)) - hang);
      const Eigen::Quaternionf q = alongZ(Vector3f(uniformF(fruit_rng, -0.2, 0.2), uniformF(fruit_rng, -0.2, 0.2), 1.0f));
      const float rz = r * static_cast<float>(p.fruit_elongation);
      if (fruit_rng.bernoulli(p.flower_fraction)) {
        // A flower faces outward and up from the truss end: a flat disc of petals.
        const float fr_r = static_cast<float>(p.flower_radius_m);
        const Vector3f flower_center = ped.back() + offset + Vector3f(0, 0, 0.3f * fr_r);
        const Eigen::Quaternionf face = alongZ(radial(f_az) + Vector3f::UnitZ());
        const PartId flower = table.add(PartType::kFlower, 0, peduncle, flower_center, face,
                                        Vector3f(2 * fr_r, 2 * fr_r, 0.4f * fr_r));
        structural::growFor(mesh, 1024, 2048);
        appendIcosphere(mesh, flower_center, face, Vector3f(fr_r, fr_r, 0.2f * fr_r),
                        std::max(0, policy.fruitSubdivisions() - 1), flower, p.flower_color);
        continue;
      }
      const PartId fruit = table.add(PartType::kFruit, 0, peduncle, center, q, Vector3f(2 * r, 2 * r, 2 * rz));
      structural::growFor(mesh, 1024, 2048);
      appendIcosphere(mesh, center, q, Vector3f(r, r, rz), std::max(0, policy.fruitSubdivisions() - 1), fruit,
                      p.colors.fruit);
    }
  }
  return g;
}

// ================================================================================================
// Greenhouse tomato

std::string TomatoParams::validate() const {
  Checker c;
  c.positive("stem_height_m", stem_height_m)
      .positive("stem_radius_m", stem_radius_m)
      .positive("first_node_height_m", first_node_height_m)
      .check(first_node_height_m < stem_height_m, "first_node_height_m", "must be < stem_height_m", first_node_height_m)
      .positive("internode_m", internode_m)
      .positive("leaf_length_m", leaf_length_m)
      .atLeast("leaf_elevation_rad", leaf_elevation_rad, -1.5)
      .atMost("leaf_elevation_rad", leaf_elevation_rad, 1.5)
      .nonNegative("leaf_droop_rad", leaf_droop_rad)
      .atMost("leaf_droop_rad", leaf_droop_rad, 2.0)
      .positive("rachis_radius_m", rachis_radius_m)
      .atLeast("leaflets_per_leaf", leaflets_per_leaf, 1)
      .atMost("leaflets_per_leaf", leaflets_per_leaf, 31)
      .positive("leaflet_length_m", leaflet_length_m)
      .positive("leaflet_width_fraction", leaflet_width_fraction)
      .atLeast("first_truss_node", first_truss_node, 0)
      .atLeast("truss_every_nodes", truss_every_nodes, 1)
      .atLeast("fruit_per_truss_min", fruit_per_truss_min, 0)
      .check(fruit_per_truss_max >= fruit_per_truss_min, "fruit_per_truss_max", "must be >= fruit_per_truss_min",
             fruit_per_truss_max)
      .positive("fruit_radius_m", fruit_radius_m)
      .positive("truss_length_m", truss_length_m)
      .positive("truss_radius_m", truss_radius_m);
  return c.reason();
}

TomatoParams loadTomatoParams(const YamlReader& f) {
  TomatoParams p;
  const std::vector<structural::DoubleField> doubles = {
      {"stem.height_m", "stem_height_m", &p.stem_height_m},
      {"stem.radius_m", "stem_radius_m", &p.stem_radius_m},
      {"stem.first_node_height_m", "first_node_height_m", &p.first_node_height_m},
      {"stem.internode_m", "internode_m", &p.internode_m},
      {"stem.phyllotaxis_rad", "phyllotaxis_rad", &p.phyllotaxis_rad},
      {"leaves.length_m", "leaf_length_m", &p.leaf_length_m},
      {"leaves.elevation_rad", "leaf_elevation_rad", &p.leaf_elevation_rad},
      {"leaves.droop_rad", "leaf_droop_rad", &p.leaf_droop_rad},
      {"leaves.rachis_radius_m", "rachis_radius_m", &p.rachis_radius_m},
      {"leaves.leaflet_length_m", "leaflet_length_m", &p.leaflet_length_m},
      {"leaves.leaflet_width_fraction", "leaflet_width_fraction", &p.leaflet_width_fraction},
      {"fruit.radius_m", "fruit_radius_m", &p.fruit_radius_m},
      {"fruit.truss_length_m", "truss_length_m", &p.truss_length_m},
      {"fruit.truss_radius_m", "truss_radius_m", &p.truss_radius_m},
  };
  const std::vector<structural::IntField> ints = {
      {"leaves.leaflets_per_leaf", "leaflets_per_leaf", &p.leaflets_per_leaf},
      {"fruit.first_truss_node", "first_truss_node", &p.first_truss_node},
      {"fruit.truss_every_nodes", "truss_every_nodes", &p.truss_every_nodes},
      {"fruit.per_truss_min", "fruit_per_truss_min", &p.fruit_per_truss_min},
      {"fruit.per_truss_max", "fruit_per_truss_max", &p.fruit_per_truss_max},
  };
  const std::vector<structural::ColorField> colors = {
      {"wood_color", &p.colors.wood}, {"leaves.color", &p.colors.leaf}, {"fruit.color", &p.colors.fruit}};
  p.species = structural::readSpeciesFile(f, "tomato", doubles, ints, colors, {"fruit.type"});
  p.fruit_type = f.getString("fruit.type");
  if (p.fruit_type.empty()) f.fail("fruit.type", "must not be empty");
  structural::throwValidation(f, p.validate(), doubles, ints);
  return p;
}

PlantGeometry generateTomato(const TomatoParams& p, std::uint64_t seed, const PlantDetailParams& detail) {
  requireValid(p.validate(), "TomatoParams");
  requireValid(detail.validate(), "PlantDetailParams");
  PlantGeometry g;
  g.species = p.species;
  PartTableBuilder table(&g);
  TriangleMesh* mesh = &g.mesh;
  const MeshPolicy policy(detail);
  Random wood_rng(Random::deriveSeed(seed, kStreamWood));
  Random leaf_rng(Random::deriveSeed(seed, kStreamLeaves));
  Random fruit_rng(Random::deriveSeed(seed, kStreamFruit));

  const float H = static_cast<float>(p.stem_height_m), sr = static_cast<float>(p.stem_radius_m);
  // The stem is trained up a vertical string: straight, so node heights are exact.
  const std::vector<Vector3f> stem_pts = {Vector3f::Zero(), Vector3f(0, 0, H)};
  const std::vector<float> stem_r = {sr, 0.6f * sr};
  const PartId stem = table.add(PartType::kTrunk, 0, kNoPart, Vector3f::Zero(), Eigen::Quaternionf::Identity(),
                                Vector3f(2 * sr, 2 * sr, H));
  table.capsulePolyline(stem_pts, stem_r, stem);
  meshStem(mesh, policy, 0, stem_pts, stem_r, stem, p.colors.wood);

  const float rr = static_cast<float>(p.rachis_radius_m);
  for (int k = 0;; ++k) {
    const double h_exact = p.first_node_height_m + k * p.internode_m;
    if (h_exact > p.stem_height_m + 1e-9) break;  // tolerance: 0.3 + 10 * 0.22 is a hair above 2.5
    const float h = static_cast<float>(h_exact);
    const float az = static_cast<float>(k * p.phyllotaxis_rad) + uniformF(wood_rng, -0.2, 0.2);
    // Young leaves near the growing tip are smaller.
    const float youth = 0.4f + 0.6f * std::min(1.0f, (H - h) / 0.6f);
    const float len = static_cast<float>(p.leaf_length_m) * youth * (1.0f + uniformF(wood_rng, -0.1, 0.1));
    const Vector3f node(0, 0, h);
    std::vector<Vector3f> rachis = {node + 0.8f * sr * radial(az)};
    const int segs = 4;
    for (int s = 0; s < segs; ++s) {
      const float u = (s + 0.5f) / segs;
      const float elev = static_cast<float>(p.leaf_elevation_rad - p.leaf_droop_rad * u);
      rachis.push_back(rachis.back() + (len / segs) * (std::cos(elev) * radial(az) + std::sin(elev) * Vector3f::UnitZ()));
    }
    std::vector<float> rachis_r(rachis.size(), rr);
    rachis_r.back() = 0.5f * rr;
    const PartId leaf_axis = table.add(PartType::kBranch, 1, stem, rachis.front(), alongZ(rachis.back() - rachis.front()),
                                       Vector3f(2 * rr, 2 * rr, structural::polylineLength(rachis)));
    table.capsulePolyline(rachis, rachis_r, leaf_axis);
    meshStem(mesh, policy, 1, rachis, rachis_r, leaf_axis, p.colors.wood);

    const float rachis_len = structural::polylineLength(rachis);
    const int pairs = p.leaflets_per_leaf / 2;
    const bool terminal = p.leaflets_per_leaf % 2 == 1;
    for (int j = 0; j < pairs; ++j) {
      const float u = (j + 1.0f) / (pairs + 1.0f);
      const Vector3f at = structural::pointAtArc(rachis, u * rachis_len);
      const Vector3f tangent = structural::tangentAtArc(rachis, u * rachis_len);
      Vector3f lateral = tangent.cross(Vector3f::UnitZ());
      if (lateral.norm() < 1e-4f) lateral = tangent.unitOrthogonal();
      lateral.normalize();
      for (int side = -1; side <= 1; side += 2) {
        // Leaflets point forward toward the leaf tip and grow larger along the rachis.
        const float forward = uniformF(leaf_rng, 0.4, 0.8);
        const Vector3f dir = (std::cos(forward) * side * lateral + std::sin(forward) * tangent).normalized();
        const float ll = static_cast<float>(p.leaflet_length_m) * youth * (0.6f + 0.4f * u) *
                         (1.0f + uniformF(leaf_rng, -0.1, 0.1));
        addLeaf(&table, mesh, policy, leaf_axis, at, leafFrame(dir, Vector3f::UnitZ()), ll,
                ll * static_cast<float>(p.leaflet_width_fraction), p.colors.leaf, LeafOutline::kOvate);
      }
    }
    if (terminal) {
      const Vector3f tangent = structural::tangentAtArc(rachis, rachis_len);
      const float ll = static_cast<float>(p.leaflet_length_m) * youth * (1.0f + uniformF(leaf_rng, -0.1, 0.1));
      addLeaf(&table, mesh, policy, leaf_axis, rachis.back(), leafFrame(tangent, Vector3f::UnitZ()), ll,
              ll * static_cast<float>(p.leaflet_width_fraction), p.colors.leaf, LeafOutline::kOvate);
    }

    // Trusses grow on the internode opposite the leaf.
    if (k < p.first_truss_node || (k - p.first_truss_node) % p.truss_every_nodes != 0) continue;
    const float t_az = az + kPi + uniformF(fruit_rng, -0.3, 0.3);
    const float tl = static_cast<float>(p.truss_length_m);
    const Vector3f t0 = node + Vector3f(0, 0, 0.3f * static_cast<float>(p.internode_m)) + 0.8f * sr * radial(t_az);
    const std::vector<Vector3f> truss = {t0, t0 + 0.5f * tl * radial(t_az) - 0.1f * tl * Vector3f::UnitZ(),
                                         t0 + tl * radial(t_az) - 0.45f * tl * Vector3f::UnitZ()};
    const float tr = static_cast<float>(p.truss_radius_m);
    const std::vector<float> truss_r(truss.size(), tr);
    const PartId truss_id = table.add(PartType::kBranch, 1, stem, truss.front(), alongZ(truss.back() - truss.front()),
                                      Vector3f(2 * tr, 2 * tr, structural::polylineLength(truss)));
    table.capsulePolyline(truss, truss_r, truss_id);
    meshStem(mesh, policy, 1, truss, truss_r, truss_id, p.colors.wood);
    const int count = fruit_rng.uniformInt(p.fruit_per_truss_min, p.fruit_per_truss_max);
    const float truss_len = structural::polylineLength(truss);
    const Vector3f zig = radial(t_az + 0.5f * kPi);
    for (int i = 0; i < count; ++i) {
      const float u = count > 1 ? 0.3f + 0.7f * i / (count - 1) : 0.65f;
      const float r = static_cast<float>(p.fruit_radius_m) * (1.0f + uniformF(fruit_rng, -0.15, 0.15));
      const Vector3f center = structural::pointAtArc(truss, u * truss_len) - 1.1f * r * Vector3f::UnitZ() +
                              (i % 2 == 0 ? 1.0f : -1.0f) * 1.05f * r * zig;
      const PartId fruit = table.add(PartType::kFruit, 0, truss_id, center, Eigen::Quaternionf::Identity(),
                                     Vector3f::Constant(2 * r));
      // Tomatoes are slightly oblate.
      structural::growFor(mesh, 1024, 2048);
      appendIcosphere(mesh, center, Eigen::Quaternionf::Identity(), Vector3f(r, r, 0.85f * r),
                      policy.fruitSubdivisions(), fruit, p.colors.fruit);
    }
  }
  return g;
}

// ================================================================================================
// Lettuce

std::string LettuceParams::validate() const {
  Checker c;
  c.positive("core_radius_m", core_radius_m)
      .positive("core_height_m", core_height_m)
      .atLeast("leaf_count", leaf_count, 1)
      .atMost("leaf_count", leaf_count, 500)
      .positive("outer_leaf_length_m", outer_leaf_length_m)
      .positive("inner_leaf_length_m", inner_leaf_length_m)
      .positive("leaf_width_fraction", leaf_width_fraction)
      .atLeast("outer_leaf_elevation_rad", outer_leaf_elevation_rad, -1.0)
      .atMost("outer_leaf_elevation_rad", outer_leaf_elevation_rad, 1.57)
      .atLeast("inner_leaf_elevation_rad", inner_leaf_elevation_rad, -1.0)
      .atMost("inner_leaf_elevation_rad", inner_leaf_elevation_rad, 1.57)
      .nonNegative("elevation_spread_rad", elevation_spread_rad)
      .nonNegative("azimuth_spread_rad", azimuth_spread_rad);
  if (c.reason().empty() && !std::isfinite(azimuth_step_rad)) return "azimuth_step_rad must be finite";
  return c.reason();
}

LettuceParams loadLettuceParams(const YamlReader& f) {
  LettuceParams p;
  const std::vector<structural::DoubleField> doubles = {
      {"core.radius_m", "core_radius_m", &p.core_radius_m},
      {"core.height_m", "core_height_m", &p.core_height_m},
      {"leaves.outer_length_m", "outer_leaf_length_m", &p.outer_leaf_length_m},
      {"leaves.inner_length_m", "inner_leaf_length_m", &p.inner_leaf_length_m},
      {"leaves.width_fraction", "leaf_width_fraction", &p.leaf_width_fraction},
      {"leaves.outer_elevation_rad", "outer_leaf_elevation_rad", &p.outer_leaf_elevation_rad},
      {"leaves.inner_elevation_rad", "inner_leaf_elevation_rad", &p.inner_leaf_elevation_rad},
      {"leaves.elevation_spread_rad", "elevation_spread_rad", &p.elevation_spread_rad},
      {"leaves.azimuth_step_rad", "azimuth_step_rad", &p.azimuth_step_rad},
      {"leaves.azimuth_spread_rad", "azimuth_spread_rad", &p.azimuth_spread_rad},
  };
  const std::vector<structural::IntField> ints = {{"leaves.count", "leaf_count", &p.leaf_count}};
  const std::vector<structural::ColorField> colors = {{"wood_color", &p.colors.wood}, {"leaves.color", &p.colors.leaf}};
  p.species = structural::readSpeciesFile(f, "lettuce", doubles, ints, colors, {});
  structural::throwValidation(f, p.validate(), doubles, ints);
  return p;
}

PlantGeometry generateLettuce(const LettuceParams& p, std::uint64_t seed, const PlantDetailParams& detail) {
  requireValid(p.validate(), "LettuceParams");
  requireValid(detail.validate(), "PlantDetailParams");
  PlantGeometry g;
  g.species = p.species;
  PartTableBuilder table(&g);
  TriangleMesh* mesh = &g.mesh;
  const MeshPolicy policy(detail);
  Random leaf_rng(Random::deriveSeed(seed, kStreamLeaves));

  const float cr = static_cast<float>(p.core_radius_m), chh = static_cast<float>(p.core_height_m);
  const std::vector<Vector3f> core_pts = {Vector3f::Zero(), Vector3f(0, 0, chh)};
  const std::vector<float> core_r = {cr, 0.7f * cr};
  const PartId core = table.add(PartType::kTrunk, 0, kNoPart, Vector3f::Zero(), Eigen::Quaternionf::Identity(),
                                Vector3f(2 * cr, 2 * cr, chh));
  table.capsulePolyline(core_pts, core_r, core);
  meshStem(mesh, policy, 0, core_pts, core_r, core, p.colors.wood);

  const int n = p.leaf_count;
  for (int i = 0; i < n; ++i) {
    // i = 0 is the outermost (oldest) leaf; age fraction a runs to 1 at the heart.
    const float a = n > 1 ? static_cast<float>(i) / (n - 1) : 0.0f;
    const float len = static_cast<float>(p.outer_leaf_length_m + (p.inner_leaf_length_m - p.outer_leaf_length_m) * a) *
                      (1.0f + uniformF(leaf_rng, -0.1, 0.1));
    const float elev = static_cast<float>(p.outer_leaf_elevation_rad +
                                          (p.inner_leaf_elevation_rad - p.outer_leaf_elevation_rad) * a) +
                       uniformF(leaf_rng, -p.elevation_spread_rad, p.elevation_spread_rad);
    const float az = static_cast<float>(i * p.azimuth_step_rad) + uniformF(leaf_rng, -p.azimuth_spread_rad, p.azimuth_spread_rad);
    const Vector3f out = radial(az);
    const Vector3f base = cr * (1.0f - 0.5f * a) * out + Vector3f(0, 0, chh * (0.3f + 0.7f * a));
    const Vector3f dir = std::cos(elev) * out + std::sin(elev) * Vector3f::UnitZ();
    // Upper face toward the heart and the sky: exactly perpendicular to dir in the radial plane.
    const Vector3f normal = -std::sin(elev) * out + std::cos(elev) * Vector3f::UnitZ();
    // Inner leaves cup around the heart.
    addLeaf(&table, mesh, policy, core, base, leafFrame(dir, normal), len, len * static_cast<float>(p.leaf_width_fraction),
            p.colors.leaf, LeafOutline::kRound, 0.2f + 0.5f * a);
  }
  return g;
}

// ================================================================================================

bool isStructuralPlantModel(const std::string& model) {
  return model == "vsp_grapevine" || model == "strawberry" || model == "tomato" || model == "lettuce";
}

PlantGeometry generateStructuralPlant(const YamlReader& f, std::uint64_t seed, const PlantDetailParams& detail) {
  const std::string model = f.getString("model");
  if (model == "vsp_grapevine") return generateVspGrapevine(loadVspGrapevineParams(f), seed, detail);
  if (model == "strawberry") return generateStrawberry(loadStrawberryParams(f), seed, detail);
  if (model == "tomato") return generateTomato(loadTomatoParams(f), seed, detail);
  if (model == "lettuce") return generateLettuce(loadLettuceParams(f), seed, detail);
  f.fail("model", "unknown structural model '" + model + "'; known: lettuce, strawberry, tomato, vsp_grapevine");
}

}  // namespace agri_fly
