#pragma once
// Farm structures as PlantGeometry whose parts are all PartType::kStructure: vineyard trellis
// rows, greenhouse frames, benches, strawberry tables and vertical-farm racks. They carry no
// plant (the scene gives them plant_id 0 or its own id), but they are obstacles and render like
// plants, so they use the same mesh + part table + capsules.
//
// Frames: origin on the ground at the centre of the footprint, +z up, +x along the structure's
// length (the row direction). Part poses: members (posts, wires, beams, arches, legs) sit at the
// start of their axis with local +z along it, size (w, w, length); slabs (bench tops, trays,
// lights) sit at their centre, axis-aligned, size (x, y, z). Capsules: one per member segment;
// a slab gets a row of capsules along its length, one thickness apart across its width (an
// inner approximation good enough for "distance to solid structure").
#include <Eigen/Core>
#include <string>
#include <vector>

#include "agri_fly/common/triangle_mesh.h"
#include "agri_fly/plants/plant_geometry.h"

namespace agri_fly {

class YamlReader;

/// One horizontal wire of a trellis.
struct TrellisWire {
  double height_m = 0.9;
  double lateral_offset_m = 0.0;  ///< across the row (+y); catch wires come in +- pairs
};

/// Vineyard trellis row: line posts and heavier end posts along x from -L/2 to +L/2, evenly
/// spaced no further apart than post_spacing_m, with wires strung between the end posts and
/// cross-arms on every post that carry the off-centre wires. VSP default: fruiting wire at
/// 0.9 m (3 ft) and two pairs of catch wires at +25 and +85 cm.
struct TrellisParams {
  double row_length_m = 30.0;
  double post_spacing_m = 6.0;     ///< maximum distance between posts (every 3 vines at 2 m)
  double post_height_m = 1.9;      ///< above ground
  double post_radius_m = 0.04;
  double end_post_radius_m = 0.06;
  double wire_radius_m = 0.0015;
  double crossarm_width_m = 0.03;  ///< square section of the cross-arms
  std::vector<TrellisWire> wires{{0.9, 0.0}, {1.15, -0.15}, {1.15, 0.15}, {1.75, -0.15}, {1.75, 0.15}};
  Rgb8 post_color{120, 100, 80};
  Rgb8 wire_color{170, 170, 175};

  std::string validate() const;
  /// Number of posts, both end posts included.
  int postCount() const;
};

/// Greenhouse frame (Venlo-style by default): a grid of posts, gutters along x on every span
/// boundary at gutter height, a roof member across every span at every post line and a ridge
/// beam along every span. roof_segments = 2 gives straight rafters meeting at the ridge; more
/// segments sample the arch z = gutter + (ridge - gutter) * sin(pi * t) into a curved roof.
/// Glazing is not modelled (it is transparent to cameras and outside the flight volume).
struct GreenhouseFrameParams {
  double length_m = 40.0;          ///< along x
  int spans = 6;                   ///< roofs side by side along y
  double span_width_m = 4.0;       ///< width of each span; total width = spans * span_width_m
  double post_spacing_m = 5.0;     ///< maximum distance between post lines along x
  double gutter_height_m = 4.5;    ///< high-tech houses: >= 4 m
  double ridge_height_m = 5.3;
  int roof_segments = 2;
  double post_width_m = 0.12;      ///< square posts
  double gutter_width_m = 0.2;
  double gutter_depth_m = 0.15;
  double member_width_m = 0.06;    ///< roof members and ridge beams (square section)
  Rgb8 color{200, 200, 205};

  std::string validate() const;
  double widthM() const { return spans * span_width_m; }
  /// Post lines along x (both ends included).
  int postLineCount() const;
  /// Height of the roof at lateral position y (m, frame coordinates), gutter height outside.
  double roofHeightAt(double y_m) const;
};

/// Flat greenhouse bench (potted plants, seedlings): a slab on legs.
struct BenchParams {
  double length_m = 10.0;
  double width_m = 1.6;
  double top_height_m = 0.8;       ///< height of the top surface
  double top_thickness_m = 0.04;
  double leg_spacing_m = 2.0;      ///< maximum distance between leg pairs along x
  double leg_width_m = 0.05;
  Rgb8 color{150, 150, 155};

  std::string validate() const;
  int legPairCount() const;
};

/// Table-top strawberry system: raised troughs (U-channels of substrate) on legs.
struct StrawberryTableParams {
  double length_m = 20.0;
  int troughs = 1;                 ///< parallel troughs per table along y
  double trough_spacing_m = 0.5;   ///< centre to centre
  double trough_width_m = 0.3;
  double trough_depth_m = 0.15;
  double rim_height_m = 1.2;       ///< height of the trough rims above the ground
  double wall_thickness_m = 0.02;
  double substrate_below_rim_m = 0.02;  ///< plants sit this far below the rim
  double leg_spacing_m = 2.0;
  double leg_width_m = 0.04;
  Rgb8 color{235, 235, 235};
  Rgb8 substrate_color{70, 55, 40};

  std::string validate() const;
  int legPairCount() const;
  /// Height of the substrate surface where the crowns sit.
  double plantingHeightM() const { return rim_height_m - substrate_below_rim_m; }
};

/// Vertical-farm rack: four-post uprights (more along long racks), `tiers` grow trays and an
/// LED light bar under each tray above and over the top tray. Tier i's tray top is at
/// first_tier_height_m + i * tier_spacing_m. Leafy greens: first tier 15-30 cm up, 20-40 cm
/// light zone per tier.
struct VerticalFarmRackParams {
  double length_m = 2.4;           ///< along x
  double depth_m = 1.2;            ///< along y
  int tiers = 4;
  double first_tier_height_m = 0.3;
  double tier_spacing_m = 0.6;
  double tray_thickness_m = 0.06;
  double upright_width_m = 0.05;
  double upright_spacing_m = 1.5;  ///< maximum distance between uprights along x
  double top_light_gap_m = 0.45;   ///< light fixture above the top tray; the uprights end there
  double light_thickness_m = 0.03;
  double light_width_m = 0.1;      ///< LED bars run along x
  int lights_per_tier = 3;         ///< bars across the depth
  Rgb8 frame_color{190, 190, 195};
  Rgb8 tray_color{40, 40, 45};
  Rgb8 light_color{250, 240, 255};

  std::string validate() const;
  /// Height of tier i's tray top surface (i in 0..tiers-1).
  double tierHeightM(int tier) const { return first_tier_height_m + tier * tier_spacing_m; }
  double uprightHeightM() const { return tierHeightM(tiers - 1) + top_light_gap_m + light_thickness_m; }
  int uprightsPerSide() const;
};

/// Loaders for structure parameters inside a scene file (`reader` rooted at the structure's map).
/// Every key is optional (struct default) but a present key must be valid; the result is
/// validated and errors name the file and key. Keys are the field names; colours are [r, g, b]
/// in 0..255; trellis `wires` is a list of {height_m, lateral_offset_m}, or `wire_heights_m` a
/// list of heights of centred wires (not both). Other keys in the map
/// (type, pose... read by the scene) are ignored.
TrellisParams loadTrellisParams(const YamlReader& reader);
GreenhouseFrameParams loadGreenhouseFrameParams(const YamlReader& reader);
BenchParams loadBenchParams(const YamlReader& reader);
StrawberryTableParams loadStrawberryTableParams(const YamlReader& reader);
VerticalFarmRackParams loadVerticalFarmRackParams(const YamlReader& reader);

/// Generators. Species names: "trellis", "greenhouse_frame", "bench", "strawberry_table",
/// "vertical_farm_rack". Deterministic (no randomness); detail affects only facets of round members.
PlantGeometry generateTrellis(const TrellisParams& params, const PlantDetailParams& detail);
PlantGeometry generateGreenhouseFrame(const GreenhouseFrameParams& params, const PlantDetailParams& detail);
PlantGeometry generateBench(const BenchParams& params, const PlantDetailParams& detail);
PlantGeometry generateStrawberryTable(const StrawberryTableParams& params, const PlantDetailParams& detail);
PlantGeometry generateVerticalFarmRack(const VerticalFarmRackParams& params, const PlantDetailParams& detail);

/// Structure types generateStructure knows: bench, greenhouse_frame, strawberry_table, trellis,
/// vertical_farm_rack (sorted).
std::vector<std::string> structureTypeNames();

class ConfigSchema;
/// Adds the keys the loader of structure `type` reads (load*Params above) to `schema`, so a
/// scene's structure entry is checked for typos (nothing for an unknown type).
void addStructureKeys(const std::string& type, ConfigSchema* schema);

/// Loads `reader` (the structure's map in a scene file) with the loader of `type` and generates
/// it. Throws ConfigError naming reader's file and `<prefix>.type` for an unknown type (listing
/// the valid ones), or the bad key.
PlantGeometry generateStructure(const std::string& type, const YamlReader& reader, const PlantDetailParams& detail);

/// Where plants go on a structure (frame coordinates, z = the surface they stand on), so a scene
/// can place crops on it. Strawberry table: one row per trough along its centre line,
/// plant_spacing_m apart, centred. Rack: a grid on every tray top, spacing_x_m by spacing_y_m,
/// centred, at least half a spacing from each tray edge.
std::vector<Eigen::Vector3f> strawberryTablePlantSites(const StrawberryTableParams& params, double plant_spacing_m);
std::vector<Eigen::Vector3f> verticalFarmRackPlantSites(const VerticalFarmRackParams& params, double spacing_x_m,
                                                        double spacing_y_m);

}  // namespace agri_fly
