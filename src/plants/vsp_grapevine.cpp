// VSP-trellised grapevine: params, loader and generator (structural_plants.h).
#include <algorithm>
#include <cmath>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/structural_plants.h"
#include "structural_organs.h"

namespace agri_fly {

using namespace structural;  // the organ helpers of structural_organs.h
using Eigen::Vector3f;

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
  SpeciesFields fields;
  fields.doubles = {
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
  fields.ints = {
      {"shoots.per_cordon", "shoots_per_cordon", &p.shoots_per_cordon},
      {"shoots.segments", "shoot_segments", &p.shoot_segments},
      {"fruit.berries_per_cluster", "berries_per_cluster", &p.berries_per_cluster},
      {"fruit.berries_per_cluster_spread", "berries_per_cluster_spread", &p.berries_per_cluster_spread},
  };
  fields.colors = {
      {"wood_color", &p.colors.wood}, {"leaves.color", &p.colors.leaf}, {"fruit.color", &p.colors.fruit}};
  fields.texts = {{"fruit.type", &p.fruit_type}};
  p.species = readSpeciesFile(f, "vsp_grapevine", fields);
  throwValidation(f, p.validate(), fields);
  return p;
}

PlantGeometry generateVspGrapevine(const VspGrapevineParams& p, std::uint64_t seed, const PlantDetailParams& detail) {
  StructuralBuild b(p.validate(), "VspGrapevineParams", p.species, seed, detail);

  {
    // Berries dominate: reserve for the most a vine can have so the mesh never reallocates.
    const std::size_t clusters = 2 * p.shoots_per_cordon * static_cast<std::size_t>(std::ceil(p.clusters_per_shoot));
    const std::size_t berries = clusters * static_cast<std::size_t>(p.berries_per_cluster + p.berries_per_cluster_spread);
    const std::size_t berry_tris = detail.fruit_subdivisions == 0 ? 8 : icosphereTriangleCount(b.policy.smallFruitSubdivisions());
    reserveMore(b.mesh(), berries * (berry_tris / 2 + 2) + 20000, berries * berry_tris + 20000);
  }
  const float th = static_cast<float>(p.trunk_height_m), ch = static_cast<float>(p.cordon_height_m);
  const float tr = static_cast<float>(p.trunk_radius_m), cr = static_cast<float>(p.cordon_radius_m);

  // Trunk: straight and vertical, so the cordon wire height is exact.
  const PartId trunk = addTrunk(&b, th, tr, 0.85f * tr, p.colors.wood);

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
    const PartId cordon = addStem(&b, 1, trunk, cordon_pts, cordon_r, cr, polylineLength(cordon_pts), p.colors.wood);

    const float usable = arm - rise;
    for (int i = 0; i < p.shoots_per_cordon; ++i) {
      // Shoots are spread evenly along the horizontal part of the arm (spur pruning keeps them regular).
      const float x = side * (rise + (i + 0.5f) * usable / p.shoots_per_cordon);
      const float shoot_len = uniformF(b.wood_rng, p.shoot_length_m - p.shoot_length_spread_m,
                                       p.shoot_length_m + p.shoot_length_spread_m);
      const float lean = uniformF(b.wood_rng, 0.0, p.shoot_lean_max_rad);
      const float az = uniformF(b.wood_rng, 0.0, 2.0 * kPi);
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
      const PartId shoot = addStem(&b, 2, cordon, pts, radii, sr, shoot_len, p.colors.wood);

      // Leaves alternate across the row (+y / -y) at every node.
      const int nodes = std::max(1, static_cast<int>(std::floor(shoot_len / leaf_spacing)));
      std::vector<int> node_side(nodes);
      for (int k = 0; k < nodes; ++k) {
        const float s = (k + 0.5f) * leaf_spacing;
        const Vector3f node = structural::pointAtArc(pts, s);
        node_side[k] = (k % 2 == 0) ? 1 : -1;
        const float out_az = (node_side[k] > 0 ? 0.5f * kPi : -0.5f * kPi) + uniformF(b.leaf_rng, -0.5, 0.5);
        const Vector3f out = radial(out_az);
        const float hang = uniformF(b.leaf_rng, 0.3, 1.1);  // blades hang below the petiole, facing out of the row
        const float scale = 1.0f + uniformF(b.leaf_rng, -p.leaf_size_spread_fraction, p.leaf_size_spread_fraction);
        const float w = static_cast<float>(p.leaf_width_m) * scale;
        const Vector3f blade_dir = (std::cos(hang) * out - std::sin(hang) * Vector3f::UnitZ()).normalized();
        const Vector3f base = node + static_cast<float>(p.petiole_length_m) * scale * (out + 0.3f * Vector3f::UnitZ()).normalized();
        const PartId leaf = addLeaf(&b, shoot, base, leafFrame(blade_dir, out + Vector3f::UnitZ()),
                                    w, w, p.colors.leaf, LeafOutline::kRound);
        if (b.policy.detail.leaves && !b.policy.detail.leaf_single_quad && p.petiole_length_m > 0.0) {
          growFor(b.mesh(), 1024, 2048);
          appendCylinder(b.mesh(), node, base, 0.5f * sr, 3, false, leaf, p.colors.leaf);
        }
      }

      // Clusters hang from the basal nodes, opposite the leaf there.
      const int whole = static_cast<int>(std::floor(p.clusters_per_shoot));
      const int clusters = whole + (b.fruit_rng.bernoulli(p.clusters_per_shoot - whole) ? 1 : 0);
      for (int c = 0; c < clusters; ++c) {
        const int k = std::min(nodes - 1, 1 + c);
        const Vector3f node = structural::pointAtArc(pts, (k + 0.5f) * leaf_spacing);
        const Vector3f out = radial(node_side[k] > 0 ? -0.5f * kPi : 0.5f * kPi);
        const float height = static_cast<float>(p.cluster_height_m) * uniformF(b.fruit_rng, 0.7, 1.0);
        const Vector3f axis = (0.35f * out - Vector3f::UnitZ() +
                               Vector3f(uniformF(b.fruit_rng, -0.2, 0.2), uniformF(b.fruit_rng, -0.2, 0.2), 0.0f))
                                  .normalized();
        const Vector3f top = node + 0.02f * out;
        const float rachis_r = std::max(0.0015f, 0.4f * sr);
        const std::vector<Vector3f> rachis_pts = {top, top + height * axis};
        const std::vector<float> rachis_r_v = {rachis_r, 0.5f * rachis_r};
        const PartId rachis = b.table()->add(PartType::kBranch, 3, shoot, top, alongZ(axis),
                                            Vector3f(2 * rachis_r, 2 * rachis_r, height));
        b.table()->capsulePolyline(rachis_pts, rachis_r_v, rachis);
        if (b.policy.meshLevel(3)) {
          TubeStyle style;
          style.facets = 3;
          growFor(b.mesh(), 1024, 2048);
          appendTube(b.mesh(), rachis_pts, rachis_r_v, style, rachis, p.colors.wood);
        }
        const int berries = b.fruit_rng.uniformInt(p.berries_per_cluster - p.berries_per_cluster_spread,
                                                 p.berries_per_cluster + p.berries_per_cluster_spread);
        const Eigen::Matrix3f frame = structural::frameZX(axis, Vector3f::UnitX());
        const Eigen::Quaternionf hang_q = alongZ(-axis);
        for (int i_berry = 0; i_berry < berries; ++i_berry) {
          // A cone, widest at the shoulder: radius shrinks to 20 % at the tip.
          const float t = uniformF(b.fruit_rng, 0.05, 1.0);
          const float cone_r = static_cast<float>(p.cluster_radius_m) * (1.0f - 0.8f * t);
          const float rho = cone_r * std::sqrt(uniformF(b.fruit_rng, 0.0, 1.0));
          const float phi = uniformF(b.fruit_rng, 0.0, 2.0 * kPi);
          const float br = static_cast<float>(p.berry_radius_m) * (1.0f + uniformF(b.fruit_rng, -0.1, 0.1));
          const Vector3f center = top + t * height * axis +
                                  rho * (std::cos(phi) * frame.col(0) + std::sin(phi) * frame.col(1));
          const PartId berry = b.table()->add(PartType::kFruit, 0, rachis, center, hang_q, Vector3f::Constant(2 * br));
          growFor(b.mesh(), 1024, 2048);
          if (detail.fruit_subdivisions == 0) {
            structural::appendOctahedron(b.mesh(), center, br, berry, p.colors.fruit);
          } else {
            appendSphere(b.mesh(), center, br, b.policy.smallFruitSubdivisions(), berry, p.colors.fruit);
          }
        }
      }
    }
  }
  return b.take();
}

}  // namespace agri_fly
