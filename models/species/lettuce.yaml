# Butterhead lettuce at harvest (~0.25 m across): a rosette of 24 leaves in a golden-angle
# spiral, outer leaves long and spreading, inner ones short and upright.
# Lengths in m, angles in rad, colours [r, g, b] in 0..255.
model: lettuce
description: Butterhead lettuce head for vertical-farm and greenhouse scenes
source: Helios plant architecture (butter lettuce) for the organ layout
core:
  radius_m: 0.012
  height_m: 0.03
leaves:
  count: 24
  outer_length_m: 0.14
  inner_length_m: 0.06
  width_fraction: 0.8
  outer_elevation_rad: 0.35
  inner_elevation_rad: 1.3
  elevation_spread_rad: 0.1
  azimuth_step_rad: 2.39996
  azimuth_spread_rad: 0.2
  color: [110, 170, 60]
wood_color: [150, 170, 90]
