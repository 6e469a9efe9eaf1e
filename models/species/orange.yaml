# Orange (Citrus sinensis): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: orange orchards: height <= 2x the clear row middle (2.5
# m -> 5 m), topped every 3-4 years.
# Changes from Helios: Scale 10 -> 4.8 m (topped orchard tree); trunk CurveRes 20 -> 8 and level-2 8
# -> 5 (same shape, fewer tubes).
model: weber_penn
species: orange
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [4.0, 6.5], crown_width_m: [3.5, 6.0]}
shape: 7
base_size: 0.15
base_splits: 0
base_split_size: 0.2
scale_m: 4.8
scale_v_m: 0.288
ratio: 0.015
ratio_power: 1
lobes: 5
lobe_depth: 0.07
flare: 0.6
levels: 3
trunk_scale: 1.0
trunk_scale_v: 0.0
attraction_up: 0.0
prune: {ratio: 0.0, width: 0.5, width_peak: 0.5, power_low: 0.5, power_high: 0.5}
# Per level n = 0 (trunk) .. 3, the paper's nXxx values; leaves take their angles from n =
# min(levels, 3).
level:
  - {length: 1, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 3,
     curve_res: 8, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 120, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 45, branches: 0}
  - {length: 0.5, length_v: 0.05, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 8, curve_deg: -60, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 100, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 45, branches: 70}
  - {length: 0.4, length_v: 0.05, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -80, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 90, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 25, branches: 40}
  - {length: 0, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 60, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 0, branches: 0}
leaves: {count: 20, shape: elliptic, scale_m: 0.2, scale_x: 0.5, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [45, 100, 35]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: orange, count: 150, radius_m: 0.038, elongation: 1.0, stalk_m: 0.01, color: [240, 140, 20]}
wood_color: [115, 100, 75]
