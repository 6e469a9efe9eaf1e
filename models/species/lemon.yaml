# Lemon (Citrus limon): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: lemon orchards: hedged/topped every 1-2 years to about
# 2x the clear row middle (3.5-6 m).
# Changes from Helios: Scale 6.5 -> 4 m (hedged lemon); level-1 length .45 -> .6 for a 3.5-6 m
# crown.
model: weber_penn
species: lemon
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [3.5, 6.0], crown_width_m: [3.5, 6.0]}
shape: 7
base_size: 0.2
base_splits: 0
base_split_size: 0.2
scale_m: 4.0
scale_v_m: 0.24
ratio: 0.02
ratio_power: 0.15
lobes: 5
lobe_depth: 0.07
flare: 0.8
levels: 3
trunk_scale: 1.0
trunk_scale_v: 0.0
attraction_up: 0.0
prune: {ratio: 0.0, width: 0.5, width_peak: 0.5, power_low: 0.5, power_high: 0.5}
# Per level n = 0 (trunk) .. 3, the paper's nXxx values; leaves take their angles from n =
# min(levels, 3).
level:
  - {length: 1, length_v: 0.1, taper: 1.0, seg_splits: 0, split_angle_deg: 48, split_angle_v_deg: 3,
     curve_res: 5, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 80, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 25, branches: 0}
  - {length: 0.6, length_v: 0.1, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -70, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 90, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 25, branches: 60}
  - {length: 0.4, length_v: 0.05, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 4, curve_deg: -70, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 70, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 25, branches: 35}
  - {length: 0, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 60, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 0, branches: 0}
leaves: {count: 20, shape: elliptic, scale_m: 0.17, scale_x: 0.5, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [55, 110, 40]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: lemon, count: 120, radius_m: 0.03, elongation: 1.3, stalk_m: 0.01, color: [235, 215, 50]}
wood_color: [115, 100, 75]
