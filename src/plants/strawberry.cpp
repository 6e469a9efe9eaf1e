// Strawberry plant: params, loader and generator (structural_plants.h).
#include <algorithm>
#include <cmath>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/structural_plants.h"
#include "structural_organs.h"

namespace agri_fly {

using namespace structural;  // the organ helpers of structural_organs.h
using Eigen::Vector3f;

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
  SpeciesFields fields;
  fields.doubles = {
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
  fields.ints = {
      {"stems.count", "stems_per_plant", &p.stems_per_plant},
      {"leaves.leaflets_per_leaf", "leaflets_per_leaf", &p.leaflets_per_leaf},
      {"fruit.per_cluster_min", "fruit_per_cluster_min", &p.fruit_per_cluster_min},
      {"fruit.per_cluster_max", "fruit_per_cluster_max", &p.fruit_per_cluster_max},
  };
  fields.colors = {
      {"wood_color", &p.colors.wood}, {"leaves.color", &p.colors.leaf}, {"fruit.color", &p.colors.fruit},
      {"flowers.color", &p.flower_color}};
  fields.texts = {{"fruit.type", &p.fruit_type}};
  p.species = readSpeciesFile(f, "strawberry", fields);
  throwValidation(f, p.validate(), fields);
  return p;
}

PlantGeometry generateStrawberry(const StrawberryParams& p, std::uint64_t seed, const PlantDetailParams& detail) {
  StructuralBuild b(p.validate(), "StrawberryParams", p.species, seed, detail);

  const float crown_r = static_cast<float>(p.crown_radius_m), crown_h = static_cast<float>(p.crown_height_m);
  const PartId crown = addTrunk(&b, crown_h, crown_r, 0.8f * crown_r, p.colors.wood);

  const float golden = 2.39996323f;
  const float sr = static_cast<float>(p.stem_radius_m);
  for (int i = 0; i < p.stems_per_plant; ++i) {
    const float az = i * golden + uniformF(b.wood_rng, -0.3, 0.3);
    const float lean = uniformF(b.wood_rng, p.stem_lean_min_rad, p.stem_lean_max_rad);
    const float tip_h = static_cast<float>(p.plant_height_m) * (1.0f - uniformF(b.wood_rng, 0.0, p.stem_height_spread_fraction));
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
    const PartId stem = addStem(&b, 1, crown, pts, radii, sr, polylineLength(pts), p.colors.wood);

    // Leaflets fan out from the petiole tip, close to horizontal, upper face up.
    const int n = p.leaflets_per_leaf;
    for (int k = 0; k < n; ++k) {
      const float fan = n > 1 ? (-0.5f + static_cast<float>(k) / (n - 1)) * std::min(2.4f, 0.9f * (n - 1)) : 0.0f;
      const float leaf_az = az + fan + uniformF(b.leaf_rng, -0.15, 0.15);
      const float tilt = uniformF(b.leaf_rng, -0.35, 0.35);
      const float len = static_cast<float>(p.leaf_length_m) * (1.0f + uniformF(b.leaf_rng, -0.15, 0.15));
      const Vector3f dir = (std::cos(tilt) * radial(leaf_az) + std::sin(tilt) * Vector3f::UnitZ()).normalized();
      addLeaf(&b, stem, pts.back(), leafFrame(dir, Vector3f::UnitZ()), len,
              len * static_cast<float>(p.leaf_width_fraction), p.colors.leaf, LeafOutline::kOvate);
    }

    // Fruit trusses come from the crown, arch out past the leaves and hang the berries low.
    if (!b.fruit_rng.bernoulli(p.clusters_per_stem)) continue;
    const float az_jitter = uniformF(b.fruit_rng, -0.5, 0.5);
    // Over a trough (hang > 0) trusses hang over its two rims, i.e. toward +-y of a plant whose x
    // runs along the trough; in a bed they follow their petiole.
    const bool over_rim = p.fruit_hang_below_crown_m > 0.0;
    const float f_az = over_rim ? (std::sin(az) >= 0.0f ? 0.5f : -0.5f) * kPi + 0.6f * az_jitter : az + az_jitter;
    const float reach_f = static_cast<float>(p.peduncle_reach_m) * uniformF(b.fruit_rng, 0.8, 1.2);
    const float peak = static_cast<float>(p.plant_height_m) * uniformF(b.fruit_rng, 0.3, 0.6);
    const float hang = static_cast<float>(p.fruit_hang_below_crown_m);
    const float end_draw = uniformF(b.fruit_rng, 0.1, 0.3);
    // In a bed the truss ends above the soil; over a trough rim it hangs below the crown.
    const float end_h = hang > 0.0f ? -hang * (0.2f + end_draw)
                                    : std::max(crown_h, static_cast<float>(p.plant_height_m) * end_draw);
    const std::vector<Vector3f> ped = {Vector3f(0, 0, crown_h), 0.5f * reach_f * radial(f_az) + Vector3f(0, 0, peak),
                                       reach_f * radial(f_az) + Vector3f(0, 0, end_h)};
    const float pr = static_cast<float>(p.peduncle_radius_m);
    const std::vector<float> ped_r(ped.size(), pr);
    const PartId peduncle = addStem(&b, 1, crown, ped, ped_r, pr, polylineLength(ped), p.colors.wood);
    const int count = b.fruit_rng.uniformInt(p.fruit_per_cluster_min, p.fruit_per_cluster_max);
    const float fr = static_cast<float>(p.fruit_radius_m);
    const float half_len = fr * static_cast<float>(p.fruit_elongation);
    for (int k = 0; k < count; ++k) {
      // Each berry hangs from the truss end on its own short pedicel, spread around it.
      const float spread_az = f_az + 2.0f * kPi * k / std::max(1, count) + uniformF(b.fruit_rng, -0.3, 0.3);
      const float r = fr * (1.0f + uniformF(b.fruit_rng, -0.15, 0.15));
      // Over a rim the berries of a truss spread along it (x), so none swings back over the trough.
      const Vector3f spread_dir = over_rim ? Vector3f(std::cos(spread_az) >= 0.0f ? 1.0f : -1.0f, 0, 0) : radial(spread_az);
      const Vector3f offset = (count > 1 ? 1.1f * fr : 0.0f) * spread_dir;
      Vector3f center = ped.back() + offset - (half_len + 0.01f) * Vector3f::UnitZ();
      // Fruit rest on the soil (or hang no lower than allowed) at worst.
      center.z() = std::max(center.z(), r * std::max(1.0f, static_cast<float>(p.fruit_elongation)) - hang);
      const Eigen::Quaternionf q = alongZ(Vector3f(uniformF(b.fruit_rng, -0.2, 0.2), uniformF(b.fruit_rng, -0.2, 0.2), 1.0f));
      const float rz = r * static_cast<float>(p.fruit_elongation);
      if (b.fruit_rng.bernoulli(p.flower_fraction)) {
        // A flower faces outward and up from the truss end: a flat disc of petals.
        const float fr_r = static_cast<float>(p.flower_radius_m);
        const Vector3f flower_center = ped.back() + offset + Vector3f(0, 0, 0.3f * fr_r);
        const Eigen::Quaternionf face = alongZ(radial(f_az) + Vector3f::UnitZ());
        const PartId flower = b.table()->add(PartType::kFlower, 0, peduncle, flower_center, face,
                                            Vector3f(2 * fr_r, 2 * fr_r, 0.4f * fr_r));
        growFor(b.mesh(), 1024, 2048);
        appendIcosphere(b.mesh(), flower_center, face, Vector3f(fr_r, fr_r, 0.2f * fr_r),
                        std::max(0, b.policy.fruitSubdivisions() - 1), flower, p.flower_color);
        continue;
      }
      const PartId fruit = b.table()->add(PartType::kFruit, 0, peduncle, center, q, Vector3f(2 * r, 2 * r, 2 * rz));
      growFor(b.mesh(), 1024, 2048);
      appendIcosphere(b.mesh(), center, q, Vector3f(r, r, rz), std::max(0, b.policy.fruitSubdivisions() - 1), fruit,
                      p.colors.fruit);
    }
  }
  return b.take();
}

}  // namespace agri_fly
