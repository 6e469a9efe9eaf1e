#pragma once
// Weber-Penn trees (Weber & Penn, "Creation and Rendering of Realistic Trees", SIGGRAPH 1995):
// a recursive stem model whose parameters (one set per branch level) give a species its form.
// Algorithm notes, departures and presets: docs/plants.md; sources: docs/references.md.
#include <array>
#include <cstdint>
#include <string>

#include "agri_fly/common/triangle_mesh.h"
#include "agri_fly/plants/plant_geometry.h"

namespace agri_fly {

class YamlReader;

/// Parameters of one stem level (the paper's nXxx; index 0 is the trunk). Angles in degrees as in
/// the paper; "_v" values are the half-ranges of uniform variations.
struct WeberPennLevelParams {
  double length = 1.0;            ///< nLength: child length as a fraction (of the parent, see docs)
  double length_v = 0.0;          ///< nLengthV
  double taper = 1.0;             ///< nTaper: 0 cylinder, 1 cone, 1-2 rounded tip, 2-3 periodic bulges
  double seg_splits = 0.0;        ///< nSegSplits: clones per segment (fractions accumulate)
  double split_angle_deg = 0.0;   ///< nSplitAngle
  double split_angle_v_deg = 0.0; ///< nSplitAngleV
  int curve_res = 3;              ///< nCurveRes: segments per stem (>= 1)
  double curve_deg = 0.0;         ///< nCurve: total bend about the stem's x axis
  double curve_back_deg = 0.0;    ///< nCurveBack: bend of the upper half (S-curves) when non-zero
  double curve_v_deg = 0.0;       ///< nCurveV: random bend per stem; negative: helix of this angle
  double down_angle_deg = 0.0;    ///< nDownAngle: child inclination from the parent's axis
  double down_angle_v_deg = 0.0;  ///< nDownAngleV; negative: deterministic gradient along the parent
  double rotate_deg = 0.0;        ///< nRotate: phyllotaxis step; negative: alternating (two-ranked)
  double rotate_v_deg = 0.0;      ///< nRotateV
  double branches = 0.0;          ///< nBranches: children per stem (see the count formulas)
};

/// Fruit hung on the last branch level (not part of the paper; per-species presets).
struct WeberPennFruitParams {
  std::string type = "none";      ///< label, e.g. "almond"; "none", or count and per_stem 0: no fruit
  int count = 0;                  ///< fruit per tree (used when > 0)
  double per_stem = 0.0;          ///< else: fruit per last-level stem on average (total rounded)
  double radius_m = 0.02;         ///< equatorial radius
  double elongation = 1.0;        ///< polar / equatorial radius (1 = sphere)
  double stalk_m = 0.01;          ///< gap between the twig axis and the fruit's top
  Rgb8 color{150, 160, 60};
};

/// A whole Weber-Penn species. Defaults are the paper's quaking aspen where the paper gives one value.
struct WeberPennParams {
  std::string species = "tree";   ///< name copied into PlantGeometry::species
  int shape = 7;                  ///< crown shape 0-8 (0 conical ... 7 tend flame, 8 pruning envelope)
  double base_size = 0.4;         ///< BaseSize: fraction of the tree height without branches
  int base_splits = 0;            ///< BaseSplits: trunk clones at the base split
  double base_split_size = 0.0;   ///< where the base split happens, fraction of the trunk (0: after segment 0)
  double scale_m = 13.0;          ///< Scale: tree size [m]
  double scale_v_m = 3.0;         ///< ScaleV [m]
  double ratio = 0.015;           ///< Ratio: trunk base radius / trunk length
  double ratio_power = 1.2;       ///< RatioPower: child radius exponent
  int lobes = 5;                  ///< Lobes on the trunk cross-section
  double lobe_depth = 0.07;       ///< LobeDepth: fraction of the radius
  double flare = 0.6;             ///< Flare: extra trunk radius at the ground, fraction
  int levels = 3;                 ///< Levels: trunk + (levels-1) branch levels; leaves on the last (1..8)
  double trunk_scale = 1.0;       ///< 0Scale: trunk radius multiplier
  double trunk_scale_v = 0.0;     ///< 0ScaleV
  double attraction_up = 0.5;     ///< AttractionUp: gravitropism of level >= 2 (negative droops)
  double prune_ratio = 0.0;       ///< PruneRatio: 0 no pruning .. 1 full pruning to the envelope
  double prune_width = 0.5;       ///< PruneWidth: envelope half-width / Scale
  double prune_width_peak = 0.5;  ///< PruneWidthPeak: height fraction of the widest envelope point
  double prune_power_low = 0.5;   ///< PrunePowerLow: envelope curvature below the peak
  double prune_power_high = 0.5;  ///< PrunePowerHigh: envelope curvature above the peak
  /// Per level 0..3 (deeper levels reuse index 3; leaves take angles from index min(levels, 3)).
  std::array<WeberPennLevelParams, 4> level{};

  // Leaves (hung on level levels-1).
  double leaves = 25.0;           ///< Leaves: count factor; negative: a fan of |Leaves| at each tip
  int leaf_shape = 0;             ///< LeafShape: LeafOutline 0 elliptic 1 lanceolate 2 ovate 3 obovate 4 linear 5 round
  double leaf_scale_m = 0.17;     ///< LeafScale: leaf length [m]
  double leaf_scale_x = 1.0;      ///< LeafScaleX: width / length
  double leaf_bend = 0.3;         ///< LeafBend 0..1: turn leaves toward the light (outward and up)
  double leaf_quality = 1.0;      ///< LeafQuality: count multiplier; size scales by 1/sqrt
  double leaf_droop = 0.1;        ///< tip sag of a subdivided blade, fraction of its length (mesh only)

  WeberPennFruitParams fruit;
  Rgb8 wood_color{110, 85, 60};
  Rgb8 leaf_color{70, 120, 45};

  /// "" if usable, else the reason (names the field, e.g. "level[1].curve_res: must be >= 1").
  std::string validate() const;
};

/// Reads a species file (models/species/<name>.yaml with `model: weber_penn`). Throws ConfigError
/// naming the file and key for a missing, malformed or unknown key. Does not call validate().
WeberPennParams loadWeberPennSpecies(const YamlReader& species_file);

/// The paper's ShapeRatio(shape, ratio) for shapes 0-8 (8 uses the pruning envelope parameters).
double weberPennShapeRatio(const WeberPennParams& params, int shape, double ratio);

/// Stem radius [m] at distance z_m from its base for a stem of base radius radius_m, length length_m
/// and taper (the paper's radius(z) without flare and lobes).
double weberPennTaperedRadius(double radius_m, double length_m, double taper, double z_m);

/// Per-tree statistics of the skeleton, useful to tests and benchmarks.
struct WeberPennStats {
  int stems_per_level[9] = {0};     ///< stems (incl. clones) created per level
  int clones_per_level[9] = {0};    ///< of which clones (segment and base splits)
  int pruned_stems = 0;             ///< stems shortened by the pruning envelope
  int leaves = 0;
  int fruit = 0;
  double trunk_length_m = 0.0;      ///< L_trunk
  double trunk_radius_m = 0.0;      ///< R_trunk (before flare)
  double tree_scale_m = 0.0;        ///< scale_tree = Scale + var(ScaleV)
};

/// Builds one tree in its own frame (base at the origin, +z up). Deterministic: the same params,
/// seed and detail give a bit-identical mesh and part table; the part table (and capsules) are the same
/// at every detail level. Throws std::invalid_argument if params.validate() fails.
PlantGeometry generateWeberPennTree(const WeberPennParams& params, std::uint64_t seed,
                                    const PlantDetailParams& detail, WeberPennStats* stats = nullptr);

}  // namespace agri_fly
