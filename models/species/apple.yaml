# Apple (Malus domestica): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: modern (semi-dwarf) apple orchards: trees 3.5-5.5 m
# tall, 3-5 m crowns.
# Changes from Helios: Scale 6 -> 3.1 m (semi-dwarf orchard tree); Leaves 12 -> 25.
model: weber_penn
species: apple
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [3.5, 5.5], crown_width_m: [3.0, 5.5]}
shape: 6
base_size: 0.3
base_splits: 4
base_split_size: 0.2
scale_m: 3.1
scale_v_m: 0.186
ratio: 0.05
ratio_power: 1.3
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
  - {length: 1, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 50, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -65, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 70, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 0, branches: 0}
  - {length: 0.7, length_v: 0.1, taper: 1.0, seg_splits: 0, split_angle_deg: 30, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -15, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 50, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 10, branches: 30}
  - {length: 0.4, length_v: 0.2, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -8, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 50, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 10, branches: 25}
  - {length: 0, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 45, down_angle_v_deg: 0, rotate_deg: 140, rotate_v_deg: 0, branches: 0}
leaves: {count: 25, shape: ovate, scale_m: 0.15, scale_x: 0.5, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [75, 125, 45]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: apple, count: 120, radius_m: 0.037, elongation: 0.9, stalk_m: 0.02, color: [190, 40, 30]}
wood_color: [105, 85, 65]
