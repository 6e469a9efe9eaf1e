// High-wire greenhouse tomato: params, loader and generator (structural_plants.h).
#include <algorithm>
#include <cmath>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/structural_plants.h"
#include "structural_organs.h"

namespace agri_fly {

using namespace structural;  // the organ helpers of structural_organs.h
using Eigen::Vector3f;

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

}  // namespace agri_fly
