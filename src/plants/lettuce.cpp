// Lettuce head: params, loader and generator (structural_plants.h).
#include <algorithm>
#include <cmath>

#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/structural_plants.h"
#include "structural_organs.h"

namespace agri_fly {

using namespace structural;  // the organ helpers of structural_organs.h
using Eigen::Vector3f;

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
  SpeciesFields fields;
  fields.doubles = {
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
  fields.ints = {{"leaves.count", "leaf_count", &p.leaf_count}};
  fields.colors = {{"wood_color", &p.colors.wood}, {"leaves.color", &p.colors.leaf}};
  p.species = readSpeciesFile(f, "lettuce", fields);
  throwValidation(f, p.validate(), fields);
  return p;
}

PlantGeometry generateLettuce(const LettuceParams& p, std::uint64_t seed, const PlantDetailParams& detail) {
  StructuralBuild b(p.validate(), "LettuceParams", p.species, seed, detail);
  const float cr = static_cast<float>(p.core_radius_m), chh = static_cast<float>(p.core_height_m);
  const PartId core = addTrunk(&b, chh, cr, 0.7f * cr, p.colors.wood);

  const int n = p.leaf_count;
  for (int i = 0; i < n; ++i) {
    // i = 0 is the outermost (oldest) leaf; age fraction a runs to 1 at the heart.
    const float a = n > 1 ? static_cast<float>(i) / (n - 1) : 0.0f;
    const float len = static_cast<float>(p.outer_leaf_length_m + (p.inner_leaf_length_m - p.outer_leaf_length_m) * a) *
                      (1.0f + uniformF(b.leaf_rng, -0.1, 0.1));
    const float elev = static_cast<float>(p.outer_leaf_elevation_rad +
                                          (p.inner_leaf_elevation_rad - p.outer_leaf_elevation_rad) * a) +
                       uniformF(b.leaf_rng, -p.elevation_spread_rad, p.elevation_spread_rad);
    const float az = static_cast<float>(i * p.azimuth_step_rad) + uniformF(b.leaf_rng, -p.azimuth_spread_rad, p.azimuth_spread_rad);
    const Vector3f out = radial(az);
    const Vector3f base = cr * (1.0f - 0.5f * a) * out + Vector3f(0, 0, chh * (0.3f + 0.7f * a));
    const Vector3f dir = std::cos(elev) * out + std::sin(elev) * Vector3f::UnitZ();
    // Upper face toward the heart and the sky: exactly perpendicular to dir in the radial plane.
    const Vector3f normal = -std::sin(elev) * out + std::cos(elev) * Vector3f::UnitZ();
    // Inner leaves cup around the heart.
    addLeaf(&b, core, base, leafFrame(dir, normal), len, len * static_cast<float>(p.leaf_width_fraction),
            p.colors.leaf, LeafOutline::kRound, 0.2f + 0.5f * a);
  }
  return b.take();
}

}  // namespace agri_fly
