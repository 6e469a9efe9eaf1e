# High-wire greenhouse tomato: the visible 2.5 m of a stem trained up a string (the older part is
# lowered and laid along the floor). Helios Tomato defaults for the organs: leaflet 0.2 m at most,
# fruit radius 0.03 m, fruit colour (0.7, 0.28, 0.2). Leaves every 0.22 m in a 137.5 deg spiral,
# a truss every third leaf. Lengths in m, angles in rad, colours [r, g, b] in 0..255.
model: tomato
description: Greenhouse high-wire tomato, single stem
source: Helios CanopyGenerator TomatoParameters; greenhousetoolbox.com/high-technology
stem:
  height_m: 2.5
  radius_m: 0.008
  first_node_height_m: 0.3
  internode_m: 0.22
  phyllotaxis_rad: 2.4
leaves:
  length_m: 0.45
  elevation_rad: 0.35
  droop_rad: 0.6
  rachis_radius_m: 0.003
  leaflets_per_leaf: 7
  leaflet_length_m: 0.15
  leaflet_width_fraction: 0.5
  color: [55, 110, 40]
fruit:
  type: tomato
  first_truss_node: 3
  truss_every_nodes: 3
  per_truss_min: 4
  per_truss_max: 6
  radius_m: 0.03
  truss_length_m: 0.18
  truss_radius_m: 0.003
  color: [179, 71, 51]
wood_color: [80, 120, 50]
