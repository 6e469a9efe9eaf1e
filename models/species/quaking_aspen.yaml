# Quaking aspen (Populus tremuloides): the parameter table of Weber & Penn, "Creation and Rendering of
# Realistic Trees" (SIGGRAPH 1995), unchanged. It is the validation tree: the tests check counts,
# lengths and radii against the paper's formulas on it.
model: weber_penn
species: quaking_aspen
source: Weber & Penn 1995, table 1 (quaking aspen)
# Range of the generated tree over seeds. Height: top of the mesh, i.e. Scale 13 +- 3 m plus the top
# branches and leaves that reach above the trunk tip. Crown: mean of the mesh's x and y extents.
expected: {height_m: [11.0, 19.0], crown_width_m: [5.0, 11.0]}
shape: 7            # tend flame
base_size: 0.4
base_splits: 0
scale_m: 13.0
scale_v_m: 3.0
ratio: 0.015
ratio_power: 1.2
lobes: 5
lobe_depth: 0.07
flare: 0.6
levels: 3
trunk_scale: 1.0    # 0Scale
trunk_scale_v: 0.0  # 0ScaleV
attraction_up: 0.5
prune: {ratio: 0.0, width: 0.5, width_peak: 0.5, power_low: 0.5, power_high: 0.5}
# Per level n = 0 (trunk) .. 3, the paper's nXxx values; leaves take their angles from n = min(levels, 3).
level:
  - {length: 1.0, length_v: 0.0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 3, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 20,
     down_angle_deg: 0, down_angle_v_deg: 0, rotate_deg: 0, rotate_v_deg: 0, branches: 0}
  - {length: 0.3, length_v: 0.0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 5, curve_deg: -40, curve_back_deg: 0, curve_v_deg: 50,
     down_angle_deg: 60, down_angle_v_deg: -50, rotate_deg: 140, rotate_v_deg: 0, branches: 50}
  - {length: 0.6, length_v: 0.0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 3, curve_deg: -40, curve_back_deg: 0, curve_v_deg: 75,
     down_angle_deg: 45, down_angle_v_deg: 10, rotate_deg: 140, rotate_v_deg: 0, branches: 30}
  - {length: 0.0, length_v: 0.0, taper: 1.0, seg_splits: 0, split_angle_deg: 0, split_angle_v_deg: 0,
     curve_res: 1, curve_deg: 0, curve_back_deg: 0, curve_v_deg: 0,
     down_angle_deg: 45, down_angle_v_deg: 10, rotate_deg: 77, rotate_v_deg: 0, branches: 10}
leaves: {count: 25, shape: ovate, scale_m: 0.17, scale_x: 1.0, bend: 0.3, quality: 1.0, droop: 0.1,
         color: [95, 140, 50]}
fruit: {type: none, count: 0}
wood_color: [170, 165, 140]
