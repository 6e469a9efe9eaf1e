# Strawberry plant (day-neutral, table-top or bed). Helios Strawberry canopy defaults: plant
# height 0.4 m, 50 stems, stem radius 5 mm, leaflet length 0.1 m, fruit radius 0.025 m,
# 0.6 clusters per stem. Set up for table-top growing (greenhouse scene): fruit trusses hang up
# to 0.25 m below the crown, over the trough rim. Lengths in m, angles in rad, colours [r, g, b] in 0..255.
model: strawberry
description: Strawberry rosette with trifoliate leaves and hanging fruit trusses
source: Helios CanopyGenerator StrawberryParameters
crown:
  radius_m: 0.02
  height_m: 0.04
plant_height_m: 0.4
stems:
  count: 50
  radius_m: 0.005
  height_spread_fraction: 0.3
  lean_min_rad: 0.15
  lean_max_rad: 0.8
leaves:
  leaflets_per_leaf: 3
  length_m: 0.1
  width_fraction: 0.7
  color: [50, 115, 40]
fruit:
  type: strawberry
  clusters_per_stem: 0.6
  per_cluster_min: 1
  per_cluster_max: 3
  radius_m: 0.025
  elongation: 1.25
  peduncle_reach_m: 0.25    # clears the rim of a 0.3 m trough with the fruit hanging over it
  peduncle_radius_m: 0.002
  hang_below_crown_m: 0.25  # table-top troughs: trusses hang over the rim; use 0.0 for a field bed
  color: [200, 30, 35]
flowers:
  fraction: 0.15            # of truss positions: day-neutral plants flower and fruit at once
  radius_m: 0.015
  color: [245, 245, 235]
wood_color: [90, 110, 50]
