# Almond (Prunus dulcis): a Weber-Penn tree.
# Start: the Helios Weber-Penn preset (PlantSimulationLab/Helios; docs/references.md), read with the
# paper's semantics (per-segment curvature, the paper's branch and leaf counts), then re-tuned so
# that height and crown match real orchards: CA almond orchards: rows 6.5-6.9 m x 5-7 m in-row,
# trees 4-10 m (typically 5-7 m) with 3-4 scaffolds about 45 deg from vertical.
# Changes from Helios: Scale 6 -> 4.3 m (Helios' crown is 13-14 m wide, twice a real one); BaseSize
# .35 -> .25 and BaseSplitSize .2 -> .12 so the scaffolds start below 1 m; trunk Curve -85 -> 0 (per
# segment, as the paper applies it, -85 would lay the scaffolds flat); level-1 Curve 45 -> -30,
# DownAngle -60 -> 60 and Length .65 -> .58 for an upswept open vase; Leaves 20 -> 45 (the paper's
# leaf count formula gives far fewer leaves per twig than Helios').
model: weber_penn
species: almond
source: Helios Weber-Penn preset (PlantSimulationLab/Helios, values only), rescaled; see docs/plants.md
# Range over seeds: height = top of the mesh (incl. leaves); crown = mean of the x and y extents of
# the mesh.
expected: {height_m: [5.0, 7.0], crown_width_m: [5.5, 7.5]}
shape: 6
base_size: 0.25
base_splits: 3
base_split_size: 0.12
scale_m: 4.3
scale_v_m: 0.258
ratio: 0.0225
ratio_power: 1.3
lobes: 5
lobe_depth: 0.1
flare: 0.75
levels: 3
trunk_scale: 1.0
trunk_scale_v: 0.0
attraction_up: 0.0
prune: {ratio: 0.0, width: 0.5, width_peak: 0.5, power_low: 0.5, power_high: 0.5}
# Per level n = 0 (trunk) .. 3, the paper's nXxx values; leaves take their angles from n =
# min(levels, 3).
level:
  - {length: 1, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 50, split_angle_v_deg: 5,
     curve_res: 8, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 0, down_angle_v_deg: 0, rotate_deg: 80, rotate_v_deg: 0, branches: 0}
  - {length: 0.58, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 6, curve_deg: -30, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 60, down_angle_v_deg: 5, rotate_deg: 80, rotate_v_deg: 20, branches: 34}
  - {length: 0.55, length_v: 0.1, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 6, curve_deg: -60, curve_back_deg: 0, curve_v_deg: 5,
     down_angle_deg: 55, down_angle_v_deg: 5, rotate_deg: 80, rotate_v_deg: 20, branches: 25}
  - {length: 0.3, length_v: 0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 130, down_angle_v_deg: 5, rotate_deg: 140, rotate_v_deg: 10, branches: 20}
leaves: {count: 45, shape: lanceolate, scale_m: 0.1, scale_x: 0.25, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [80, 125, 50]}
# Fruit per tree: a visible share of a commercial load (raise `count` for yield studies).
fruit: {type: almond, count: 250, radius_m: 0.012, elongation: 1.4, stalk_m: 0.005, color: [140, 160, 90]}
wood_color: [120, 95, 75]
