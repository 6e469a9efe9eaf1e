# Vertical-shoot-positioned (VSP) grapevine, bilateral cordon. Helios VSP canopy defaults
# (trunk 0.7 m, cordon 0.9 m, 10 shoots per cordon of 0.9 m, leaf width 0.18 m, berries 7.5 mm,
# clusters 0.03 m x 0.15 m), berry count per cluster from Helios' 1,987 berries on 20 clusters
# scaled to ~60 so a vine stays light; cordon arms 1.0 m each for vines 2 m (6-7 ft) apart.
# Lengths in m, angles in rad, colours [r, g, b] in 0..255. The cordons run along the plant's +-x:
# place vines with x along the row.
model: vsp_grapevine
description: VSP-trained wine grape, bilateral cordon on a 0.9 m fruiting wire
source: Helios CanopyGenerator VSPGrapevineParameters; silvercreekvineyards.com/trellis-choice
trunk:
  height_m: 0.7
  radius_m: 0.05
cordon:
  height_m: 0.9
  radius_m: 0.02
  length_m: 1.0
shoots:
  per_cordon: 10
  length_m: 0.9
  length_spread_m: 0.1
  radius_m: 0.005
  lean_max_rad: 0.25
  tip_curve_rad: 0.5
  segments: 4
leaves:
  width_m: 0.18
  size_spread_fraction: 0.2
  spacing_fraction: 0.5
  petiole_length_m: 0.06
  color: [70, 120, 45]
fruit:
  type: grape
  clusters_per_shoot: 1.0
  berries_per_cluster: 60
  berries_per_cluster_spread: 20
  radius_m: 0.0075
  cluster_radius_m: 0.03
  cluster_height_m: 0.15
  color: [60, 25, 70]
wood_color: [110, 82, 55]
