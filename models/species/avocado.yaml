# Avocado (Persea americana): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: pruned avocado orchards: trees 6-9 m, 5-8 m crowns.
# Changes from Helios: Scale 8 -> 6 m; BaseSize 0 -> .15 (with no bare trunk the low branches, at
# 60-70 deg, grow into the ground); level-1 length .25 -> .4 for a 5-8 m crown; Leaves 14 -> 20.
model: weber_penn
species: avocado
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [5.5, 9.0], crown_width_m: [4.0, 8.0]}
shape: 3
base_size: 0.15
base_splits: 4
base_split_size: 0.05
scale_m: 6.0
scale_v_m: 0.36
ratio: 0.025
ratio_power: 1
lobes: 7
lobe_depth: 0.1
flare: 0.4
levels: 3
trunk_scale: 1.0
trunk_scale_v: 0.0
attraction_up: 0.0
prune: {ratio: 0.0, width: 0.5, width_peak: 0.5, power_low: 0.5, power_high: 0.5}
# Per level n = 0 (trunk) .. 3, the paper's nXxx values; leaves take their angles from n =
# min(levels, 3).
level:
  - {length: 1, length_v: 0.1, taper: 1.0, seg_splits: 0, split_angle_deg: 20, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -10, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 70, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 5, branches: 0}
  - {length: 0.4, length_v: 0.1, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: 50, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 60, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 5, branches: 40}
  - {length: 0.6, length_v: 0.2, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -50, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 60, down_angle_v_deg: 30, rotate_deg: 140, rotate_v_deg: 10, branches: 30}
  - {length: 0, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 120, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 25, branches: 0}
leaves: {count: 20, shape: elliptic, scale_m: 0.25, scale_x: 0.5, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [45, 95, 35]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: avocado, count: 80, radius_m: 0.045, elongation: 1.5, stalk_m: 0.03, color: [50, 80, 30]}
wood_color: [110, 90, 70]
