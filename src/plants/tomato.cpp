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
  SpeciesFields fields;
  fields.doubles = {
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
  fields.ints = {
      {"leaves.leaflets_per_leaf", "leaflets_per_leaf", &p.leaflets_per_leaf},
      {"fruit.first_truss_node", "first_truss_node", &p.first_truss_node},
      {"fruit.truss_every_nodes", "truss_every_nodes", &p.truss_every_nodes},
      {"fruit.per_truss_min", "fruit_per_truss_min", &p.fruit_per_truss_min},
      {"fruit.per_truss_max", "fruit_per_truss_max", &p.fruit_per_truss_max},
  };
  fields.colors = {
      {"wood_color", &p.colors.wood}, {"leaves.color", &p.colors.leaf}, {"fruit.color", &p.colors.fruit}};
  fields.texts = {{"fruit.type", &p.fruit_type}};
  p.species = readSpeciesFile(f, "tomato", fields);
  throwValidation(f, p.validate(), fields);
  return p;
}

PlantGeometry generateTomato(const TomatoParams& p, std::uint64_t seed, const PlantDetailParams& detail) {
  StructuralBuild b(p.validate(), "TomatoParams", p.species, seed, detail);

  const float H = static_cast<float>(p.stem_height_m), sr = static_cast<float>(p.stem_radius_m);
  // The stem is trained up a vertical string: straight, so node heights are exact.
  const PartId stem = addTrunk(&b, H, sr, 0.6f * sr, p.colors.wood);

  const float rr = static_cast<float>(p.rachis_radius_m);
  for (int k = 0;; ++k) {
    const double h_exact = p.first_node_height_m + k * p.internode_m;
    if (h_exact > p.stem_height_m + 1e-9) break;  // tolerance: 0.3 + 10 * 0.22 is a hair above 2.5
    const float h = static_cast<float>(h_exact);
    const float az = static_cast<float>(k * p.phyllotaxis_rad) + uniformF(b.wood_rng, -0.2, 0.2);
    // Young leaves near the growing tip are smaller.
    const float youth = 0.4f + 0.6f * std::min(1.0f, (H - h) / 0.6f);
    const float len = static_cast<float>(p.leaf_length_m) * youth * (1.0f + uniformF(b.wood_rng, -0.1, 0.1));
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
    const float rachis_len = polylineLength(rachis);
    const PartId leaf_axis = addStem(&b, 1, stem, rachis, rachis_r, rr, rachis_len, p.colors.wood);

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
        const float forward = uniformF(b.leaf_rng, 0.4, 0.8);
        const Vector3f dir = (std::cos(forward) * side * lateral + std::sin(forward) * tangent).normalized();
        const float ll = static_cast<float>(p.leaflet_length_m) * youth * (0.6f + 0.4f * u) *
                         (1.0f + uniformF(b.leaf_rng, -0.1, 0.1));
        addLeaf(&b, leaf_axis, at, leafFrame(dir, Vector3f::UnitZ()), ll,
                ll * static_cast<float>(p.leaflet_width_fraction), p.colors.leaf, LeafOutline::kOvate);
      }
    }
    if (terminal) {
      const Vector3f tangent = structural::tangentAtArc(rachis, rachis_len);
      const float ll = static_cast<float>(p.leaflet_length_m) * youth * (1.0f + uniformF(b.leaf_rng, -0.1, 0.1));
      addLeaf(&b, leaf_axis, rachis.back(), leafFrame(tangent, Vector3f::UnitZ()), ll,
              ll * static_cast<float>(p.leaflet_width_fraction), p.colors.leaf, LeafOutline::kOvate);
    }

    // Trusses grow on the internode opposite the leaf.
    if (k < p.first_truss_node || (k - p.first_truss_node) % p.truss_every_nodes != 0) continue;
    const float t_az = az + kPi + uniformF(b.fruit_rng, -0.3, 0.3);
    const float tl = static_cast<float>(p.truss_length_m);
    const Vector3f t0 = node + Vector3f(0, 0, 0.3f * static_cast<float>(p.internode_m)) + 0.8f * sr * radial(t_az);
    const std::vector<Vector3f> truss = {t0, t0 + 0.5f * tl * radial(t_az) - 0.1f * tl * Vector3f::UnitZ(),
                                         t0 + tl * radial(t_az) - 0.45f * tl * Vector3f::UnitZ()};
    const float tr = static_cast<float>(p.truss_radius_m);
    const std::vector<float> truss_r(truss.size(), tr);
    const float truss_len = polylineLength(truss);
    const PartId truss_id = addStem(&b, 1, stem, truss, truss_r, tr, truss_len, p.colors.wood);
    const int count = b.fruit_rng.uniformInt(p.fruit_per_truss_min, p.fruit_per_truss_max);
    const Vector3f zig = radial(t_az + 0.5f * kPi);
    for (int i = 0; i < count; ++i) {
      const float u = count > 1 ? 0.3f + 0.7f * i / (count - 1) : 0.65f;
      const float r = static_cast<float>(p.fruit_radius_m) * (1.0f + uniformF(b.fruit_rng, -0.15, 0.15));
      const Vector3f center = structural::pointAtArc(truss, u * truss_len) - 1.1f * r * Vector3f::UnitZ() +
                              (i % 2 == 0 ? 1.0f : -1.0f) * 1.05f * r * zig;
      const PartId fruit = b.table()->add(PartType::kFruit, 0, truss_id, center, Eigen::Quaternionf::Identity(),
                                         Vector3f::Constant(2 * r));
      // Tomatoes are slightly oblate.
      growFor(b.mesh(), 1024, 2048);
      appendIcosphere(b.mesh(), center, Eigen::Quaternionf::Identity(), Vector3f(r, r, 0.85f * r),
                      b.policy.fruitSubdivisions(), fruit, p.colors.fruit);
    }
  }
  return b.take();
}

}  // namespace agri_fly
