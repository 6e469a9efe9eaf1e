# Peach (Prunus persica): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: open-vase peach: trees kept 3-5 m tall with 3.5-6 m
# crowns.
# Changes from Helios: Scale 6 -> 3.8 m (open vase); level-1 length .4 -> .55; Leaves 10 -> 20.
model: weber_penn
species: peach
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [3.0, 5.0], crown_width_m: [3.5, 6.0]}
shape: 1
base_size: 0.4
base_splits: 3
base_split_size: 0.1
scale_m: 3.8
scale_v_m: 0.228
ratio: 0.02
ratio_power: 0.5
lobes: 7
lobe_depth: 0.1
flare: 0.8
levels: 3
trunk_scale: 1.0
trunk_scale_v: 0.0
attraction_up: 0.0
prune: {ratio: 0.0, width: 0.5, width_peak: 0.5, power_low: 0.5, power_high: 0.5}
# Per level n = 0 (trunk) .. 3, the paper's nXxx values; leaves take their angles from n =
# min(levels, 3).
level:
  - {length: 1, length_v: 0, taper: 1.0, seg_splits: 1, split_angle_deg: 10, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: 30, curve_back_deg: 0, curve_v_deg: 10,
     down_angle_deg: 60, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 5, branches: 0}
  - {length: 0.55, length_v: 0.05, taper: 1.0, seg_splits: 0, split_angle_deg: 30, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: 40, curve_back_deg: 0, curve_v_deg: 10,
     down_angle_deg: 60, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 5, branches: 40}
  - {length: 0.3, length_v: 0.05, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -40, curve_back_deg: 0, curve_v_deg: 10,
     down_angle_deg: 60, down_angle_v_deg: 0, rotate_deg: 180, rotate_v_deg: 40, branches: 30}
  - {length: 0, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 100, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 20, branches: 0}
leaves: {count: 20, shape: lanceolate, scale_m: 0.2, scale_x: 0.2, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [70, 120, 45]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: peach, count: 120, radius_m: 0.035, elongation: 1.0, stalk_m: 0.005, color: [235, 150, 85]}
wood_color: [110, 80, 65]
