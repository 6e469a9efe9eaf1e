#pragma once
// Structural (non Weber-Penn) plant models: a VSP-trellised grapevine, a strawberry plant, a
// high-wire greenhouse tomato and a lettuce head. Each is built from explicit organs (trunk,
// cordons, shoots, petioles, leaves, clusters, berries) rather than recursive branching, because
// these crops are shaped by training systems and rosette growth, not by Weber-Penn's rules.
//
// Defaults follow Helios' canopy constructors and real vineyard and greenhouse geometry
// (docs/references.md). Every generator returns a PlantGeometry in the plant frame (origin at the
// base on the ground, +z up, +x along the row for the grapevine) whose part ids start at 1 and are
// dense.
//
// Part poses: stems (trunk, cordon, shoot, petiole, peduncle, rachis) sit at the start of their
// axis with local +z along it, size (2r, 2r, length); leaves sit at the blade centre with local +y
// from base to tip and +z the blade normal, size (width, length, 0); fruit sit at their centre,
// size (2r, 2r, 2r * elongation).
//
// Species files (models/species/<name>.yaml): `model:` names the generator; every parameter key
// listed at its loader is required (a missing key is a ConfigError naming file and key), unknown
// keys are errors (typos), `species`, `description`, `source` and `expected` are optional
// metadata; lengths in m, angles in rad, colours [r, g, b] in 0..255. The generators themselves
// throw std::invalid_argument for params that fail validate() (a programming error: loaders
// validate first).
#include <cstdint>
#include <string>

#include "agri_fly/common/triangle_mesh.h"
#include "agri_fly/plants/plant_geometry.h"

namespace agri_fly {

class YamlReader;

/// Shared wood / leaf colours of a structural crop.
struct CropColors {
  Rgb8 wood{110, 82, 55};
  Rgb8 leaf{60, 120, 40};
  Rgb8 fruit{90, 30, 70};
};

// ------------------------------------------------------------------------------------------------
/// Vertical-shoot-positioned grapevine: a vertical trunk, two horizontal cordon arms on the
/// fruiting wire (along +x and -x), shoots rising from the cordons between the catch wires,
/// alternate leaves along each shoot, and grape clusters (rachis + berries) hanging from the
/// basal nodes. Helios VSP defaults; VSP rows 10 ft apart, fruiting wire ~3 ft (0.9 m).
struct VspGrapevineParams {
  std::string species = "vsp_grapevine";
  double trunk_height_m = 0.7;            ///< straight trunk; its head bends up to the cordon
  double trunk_radius_m = 0.05;
  double cordon_height_m = 0.9;           ///< height of the cordon axis (the fruiting wire)
  double cordon_radius_m = 0.02;
  double cordon_length_m = 1.0;           ///< length of EACH arm along +-x (Helios: plant spacing / 2)
  int shoots_per_cordon = 10;
  double shoot_length_m = 0.9;
  double shoot_length_spread_m = 0.1;     ///< shoot length varies by U(-spread, +spread)
  double shoot_radius_m = 0.005;
  double shoot_lean_max_rad = 0.25;       ///< random lean from vertical at the base (catch wires keep it small)
  double shoot_tip_curve_rad = 0.5;       ///< extra bend toward the tip (tips flop over the top wire)
  int shoot_segments = 4;                 ///< polyline segments per shoot (mesh and capsules)
  double leaf_width_m = 0.18;             ///< grape leaves are about as long as wide
  double leaf_size_spread_fraction = 0.2; ///< leaf size varies by a factor 1 +- U(spread)
  double leaf_spacing_fraction = 0.5;     ///< node spacing along a shoot, as a fraction of leaf width
  double petiole_length_m = 0.06;         ///< offset of the blade base from the shoot axis
  double clusters_per_shoot = 1.0;        ///< expected clusters per shoot: floor + Bernoulli(fraction)
  int berries_per_cluster = 60;
  int berries_per_cluster_spread = 20;    ///< berries per cluster uniform in [n - spread, n + spread]
  double berry_radius_m = 0.0075;
  double cluster_radius_m = 0.03;         ///< radius of the cluster's cone at its shoulder
  double cluster_height_m = 0.15;         ///< rachis length (Helios cluster_height_max)
  std::string fruit_type = "grape";
  CropColors colors{{110, 82, 55}, {70, 120, 45}, {60, 25, 70}};

  /// "" if usable, else the reason (names the field).
  std::string validate() const;
};

/// Reads a species file with `model: vsp_grapevine`. Keys (all required, lengths in m, angles
/// in rad): trunk.{height_m, radius_m}, cordon.{height_m, radius_m, length_m},
/// shoots.{per_cordon, length_m, length_spread_m, radius_m, lean_max_rad, tip_curve_rad, segments},
/// leaves.{width_m, size_spread_fraction, spacing_fraction, petiole_length_m, color},
/// fruit.{type, clusters_per_shoot, berries_per_cluster, berries_per_cluster_spread, radius_m,
/// cluster_radius_m, cluster_height_m, color}, wood_color. Throws ConfigError naming file and key
/// (also for values that fail validate()).
VspGrapevineParams loadVspGrapevineParams(const YamlReader& species_file);

/// One vine. Same params + seed + detail => bitwise identical output. A vine carries over a
/// thousand berries, so they are meshed coarser than other fruit: an icosphere of
/// max(0, detail.fruit_subdivisions - 2) subdivisions (20 triangles at the default 2, 80 at 3),
/// and an octahedron (8 triangles) at fruit_subdivisions 0.
PlantGeometry generateVspGrapevine(const VspGrapevineParams& params, std::uint64_t seed,
                                   const PlantDetailParams& detail);

// ------------------------------------------------------------------------------------------------
/// Strawberry plant: a short crown, petioles arching outward in a rosette, each carrying
/// trifoliate leaflets, and trusses on peduncles that arch out and down from the crown, carrying
/// fruit and some flowers (PartType::kFlower, a flat white disc).
struct StrawberryParams {
  std::string species = "strawberry";
  double crown_radius_m = 0.02;
  double crown_height_m = 0.04;
  double plant_height_m = 0.4;            ///< height of the highest leaflets
  int stems_per_plant = 50;               ///< petioles (Helios default)
  double stem_radius_m = 0.005;
  double stem_height_spread_fraction = 0.3; ///< petiole tip height = plant height * (1 - U(0, spread))
  double stem_lean_min_rad = 0.15;        ///< petiole lean from vertical, uniform in [min, max]
  double stem_lean_max_rad = 0.8;
  int leaflets_per_leaf = 3;
  double leaf_length_m = 0.1;             ///< leaflet length (Helios leaf_length)
  double leaf_width_fraction = 0.7;       ///< leaflet width / length
  double clusters_per_stem = 0.6;         ///< each petiole has a fruit cluster with this probability
  int fruit_per_cluster_min = 1;
  int fruit_per_cluster_max = 3;
  double fruit_radius_m = 0.025;
  double fruit_elongation = 1.25;         ///< fruit length / diameter
  double peduncle_reach_m = 0.2;          ///< horizontal reach of a peduncle from the crown
  double peduncle_radius_m = 0.002;
  /// How far below the crown base fruit may hang: 0 in a field bed (fruit rest on the soil);
  /// table-top troughs let trusses hang over the rim, e.g. 0.25. When > 0 the trusses hang toward
  /// +-y (within 0.3 rad), so a scene must put the plant's x along the trough (no yaw jitter), and
  /// peduncle_reach_m must clear the trough's half width plus a fruit.
  double fruit_hang_below_crown_m = 0.0;
  double flower_fraction = 0.15;          ///< each truss position is a flower (kFlower) with this probability
  double flower_radius_m = 0.015;
  Rgb8 flower_color{245, 245, 235};
  std::string fruit_type = "strawberry";
  CropColors colors{{90, 110, 50}, {50, 115, 40}, {200, 30, 35}};

  std::string validate() const;
};

/// Reads `model: strawberry`. Keys (required): crown.{radius_m, height_m}, plant_height_m,
/// stems.{count, radius_m, height_spread_fraction, lean_min_rad, lean_max_rad},
/// leaves.{leaflets_per_leaf, length_m, width_fraction, color}, fruit.{type, clusters_per_stem,
/// per_cluster_min, per_cluster_max, radius_m, elongation, peduncle_reach_m, peduncle_radius_m,
/// hang_below_crown_m, color}, flowers.{fraction, radius_m, color}, wood_color.
StrawberryParams loadStrawberryParams(const YamlReader& species_file);

/// One strawberry plant (origin at the crown base). Fruit use detail.fruit_subdivisions - 1
/// icosphere subdivisions (80 triangles at the default), as a plant carries ~30.
PlantGeometry generateStrawberry(const StrawberryParams& params, std::uint64_t seed,
                                 const PlantDetailParams& detail);

// ------------------------------------------------------------------------------------------------
/// High-wire greenhouse tomato: one vertical stem, compound leaves at every node in a 137.5 deg
/// spiral (each a rachis with pinnate leaflets), and a fruit truss every few nodes.
struct TomatoParams {
  std::string species = "tomato";
  double stem_height_m = 2.5;             ///< visible stem (Helios plant_height 1.0 is a field tomato)
  double stem_radius_m = 0.008;
  double first_node_height_m = 0.3;
  double internode_m = 0.22;              ///< leaves at first_node + k * internode up to the stem tip
  double phyllotaxis_rad = 2.4;           ///< azimuth step between successive leaves (~137.5 deg)
  double leaf_length_m = 0.45;            ///< compound-leaf rachis length
  double leaf_elevation_rad = 0.35;       ///< rachis angle above horizontal at its base
  double leaf_droop_rad = 0.6;            ///< extra downward bend toward the rachis tip
  double rachis_radius_m = 0.003;
  int leaflets_per_leaf = 7;              ///< odd-pinnate: pairs plus a terminal leaflet
  double leaflet_length_m = 0.15;         ///< Helios leaf_length 0.2 is the largest leaflet
  double leaflet_width_fraction = 0.5;
  int first_truss_node = 3;               ///< 0-based node of the first truss
  int truss_every_nodes = 3;
  int fruit_per_truss_min = 4;
  int fruit_per_truss_max = 6;
  double fruit_radius_m = 0.03;
  double truss_length_m = 0.18;
  double truss_radius_m = 0.003;
  std::string fruit_type = "tomato";
  CropColors colors{{80, 120, 50}, {55, 110, 40}, {179, 71, 51}};

  std::string validate() const;
};

/// Reads `model: tomato`. Keys (required): stem.{height_m, radius_m, first_node_height_m,
/// internode_m, phyllotaxis_rad}, leaves.{length_m, elevation_rad, droop_rad, rachis_radius_m,
/// leaflets_per_leaf, leaflet_length_m, leaflet_width_fraction, color}, fruit.{type,
/// first_truss_node, truss_every_nodes, per_truss_min, per_truss_max, radius_m, truss_length_m,
/// truss_radius_m, color}, wood_color.
TomatoParams loadTomatoParams(const YamlReader& species_file);

PlantGeometry generateTomato(const TomatoParams& params, std::uint64_t seed, const PlantDetailParams& detail);

// ------------------------------------------------------------------------------------------------
/// Lettuce head: a short core (trunk part) and a rosette of leaves in a golden-angle spiral, the
/// outer (older) leaves long and spreading, the inner ones short and upright.
struct LettuceParams {
  std::string species = "lettuce";
  double core_radius_m = 0.012;
  double core_height_m = 0.03;
  int leaf_count = 24;
  double outer_leaf_length_m = 0.14;
  double inner_leaf_length_m = 0.06;
  double leaf_width_fraction = 0.8;       ///< width / length
  double outer_leaf_elevation_rad = 0.35; ///< blade angle above horizontal, outermost leaf
  double inner_leaf_elevation_rad = 1.3;  ///< innermost leaf
  double elevation_spread_rad = 0.1;
  double azimuth_step_rad = 2.39996;      ///< golden angle
  double azimuth_spread_rad = 0.2;
  CropColors colors{{150, 170, 90}, {110, 170, 60}, {0, 0, 0}};

  std::string validate() const;
};

/// Reads `model: lettuce`. Keys (required): core.{radius_m, height_m}, leaves.{count,
/// outer_length_m, inner_length_m, width_fraction, outer_elevation_rad, inner_elevation_rad,
/// elevation_spread_rad, azimuth_step_rad, azimuth_spread_rad, color}, wood_color.
LettuceParams loadLettuceParams(const YamlReader& species_file);

PlantGeometry generateLettuce(const LettuceParams& params, std::uint64_t seed, const PlantDetailParams& detail);

// ------------------------------------------------------------------------------------------------
/// True for the `model:` values this header generates (vsp_grapevine, strawberry, tomato, lettuce).
bool isStructuralPlantModel(const std::string& model);

/// Loads, validates and generates any structural model from a species file by its `model:` key.
/// Throws ConfigError naming the file and key for an unknown model or a bad parameter.
PlantGeometry generateStructuralPlant(const YamlReader& species_file, std::uint64_t seed,
                                      const PlantDetailParams& detail);

}  // namespace agri_fly
