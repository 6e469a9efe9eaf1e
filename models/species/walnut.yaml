# Walnut (Juglans regia): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: walnut orchards: 25x25 to 30x30 ft (7.6-9 m) or
# hedgerow 22x15 ft; managed trees 8-12 m.
# Changes from Helios: Scale 10 -> 8.8 m; level-1 length .4 -> .6 for a 7-10 m crown; Leaves 15 ->
# 25.
model: weber_penn
species: walnut
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [8.0, 12.5], crown_width_m: [6.0, 10.5]}
shape: 7
base_size: 0.15
base_splits: 0
base_split_size: 0.1
scale_m: 8.8
scale_v_m: 0.528
ratio: 0.0275
ratio_power: 0.2
lobes: 5
lobe_depth: 0.07
flare: 0.01
levels: 3
trunk_scale: 1.0
trunk_scale_v: 0.0
attraction_up: 0.0
prune: {ratio: 0.0, width: 0.5, width_peak: 0.5, power_low: 0.5, power_high: 0.5}
# Per level n = 0 (trunk) .. 3, the paper's nXxx values; leaves take their angles from n =
# min(levels, 3).
level:
  - {length: 1, length_v: 0.1, taper: 1.0, seg_splits: 1, split_angle_deg: 20, split_angle_v_deg: 3,
     curve_res: 5, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 0, down_angle_v_deg: 0, rotate_deg: 0, rotate_v_deg: 0, branches: 0}
  - {length: 0.6, length_v: 0.1, taper: 1.0, seg_splits: 1, split_angle_deg: 20, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -75, curve_back_deg: 0, curve_v_deg: 20,
     down_angle_deg: 70, down_angle_v_deg: 10, rotate_deg: 140, rotate_v_deg: 25, branches: 60}
  - {length: 0.4, length_v: 0.05, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -50, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 70, down_angle_v_deg: 10, rotate_deg: 140, rotate_v_deg: 25, branches: 15}
  - {length: 0, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: -50, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 55, down_angle_v_deg: 10, rotate_deg: 180, rotate_v_deg: 50, branches: 0}
leaves: {count: 25, shape: lanceolate, scale_m: 0.2, scale_x: 0.5, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [65, 115, 45]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: walnut, count: 200, radius_m: 0.022, elongation: 1.1, stalk_m: 0.01, color: [110, 150, 60]}
wood_color: [125, 115, 100]
