# Olive (Olea europaea): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: traditional irrigated olive: 8x5 m to 7.5x4.5 m
# spacing, trees 4-7 m, crowns 4-7 m.
# Changes from Helios: Scale 7 -> 4.2 m; level-1 length .5 -> .8 and down angle 45 -> 60 for a
# rounder, wider crown.
model: weber_penn
species: olive
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [4.0, 7.0], crown_width_m: [4.0, 7.0]}
shape: 1
base_size: 0.1
base_splits: 4
base_split_size: 0.05
scale_m: 4.2
scale_v_m: 0.252
ratio: 0.017
ratio_power: 1
lobes: 7
lobe_depth: 0.1
flare: 0.5
levels: 3
trunk_scale: 1.0
trunk_scale_v: 0.0
attraction_up: 0.0
prune: {ratio: 0.0, width: 0.5, width_peak: 0.5, power_low: 0.5, power_high: 0.5}
# Per level n = 0 (trunk) .. 3, the paper's nXxx values; leaves take their angles from n =
# min(levels, 3).
level:
  - {length: 1, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 33, split_angle_v_deg: 5,
     curve_res: 4, curve_deg: -50, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 65, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 0, branches: 40}
  - {length: 0.8, length_v: 0.15, taper: 1.0, seg_splits: 0, split_angle_deg: 30, split_angle_v_deg: 0,
     curve_res: 4, curve_deg: -60, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 60, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 10, branches: 45}
  - {length: 0.3, length_v: 0.15, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 4, curve_deg: -60, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 45, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 10, branches: 35}
  - {length: 0, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 35, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 0, branches: 0}
leaves: {count: 25, shape: linear, scale_m: 0.14, scale_x: 0.2, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [95, 115, 80]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: olive, count: 400, radius_m: 0.009, elongation: 1.35, stalk_m: 0.01, color: [75, 85, 40]}
wood_color: [120, 110, 90]
