# Pistachio (Pistacia vera): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: pistachio orchards: trees 4.5-7 m, crowns 4-7 m.
# Changes from Helios: Shape 3 -> 1 (spherical: with equal-length branches up to the top, the upper
# ones curled 2 m above the trunk); Scale 7.5 -> 4.6 m; Levels 2 -> 3 with level-1 length .1 -> .5
# and level-2 length 0 -> .5 (Helios' two levels leave a sparse crown under the paper's leaf
# formula); BaseSplits 25 -> 5 scaffolds, SplitAngleV 20 -> 10; Leaves 16 -> 20.
model: weber_penn
species: pistachio
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [4.5, 7.0], crown_width_m: [4.0, 7.0]}
shape: 1
base_size: 0.25
base_splits: 5
base_split_size: 0.3
scale_m: 4.6
scale_v_m: 0.276
ratio: 0.027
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
  - {length: 1, length_v: 0.15, taper: 1.0, seg_splits: 0, split_angle_deg: 55, split_angle_v_deg: 10,
     curve_res: 10, curve_deg: -65, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 80, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 25, branches: 0}
  - {length: 0.5, length_v: 0.05, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 6, curve_deg: -40, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 90, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 25, branches: 45}
  - {length: 0.5, length_v: 0.05, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 6, curve_deg: -40, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 70, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 25, branches: 30}
  - {length: 0, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 60, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 0, branches: 0}
leaves: {count: 20, shape: ovate, scale_m: 0.15, scale_x: 0.6, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [90, 125, 55]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: pistachio, count: 400, radius_m: 0.009, elongation: 1.3, stalk_m: 0.01, color: [200, 175, 140]}
wood_color: [125, 105, 85]
