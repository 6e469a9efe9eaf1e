# The Agri-fly paper's demo: walnut rows the drone flies between. Hedgerow walnuts, 3 rows x 8
# trees, rows 9 m (30 ft) apart with trees 5 m apart in the row, so that the up to 10 m walnut crowns
# leave a corridor clear of wood from 1.5 to 2.5 m up.
name: walnut_orchard
seed: 7
ground: {center_m: [17.5, 9], size_m: [70, 50], color: [105, 95, 60]}
blocks:
  - name: walnuts
    species: walnut
    rows: 3
    plants_per_row: 8
    row_spacing_m: 9.0
    plant_spacing_m: 5.0
    origin_m: [0, 0, 0]
    row_direction_deg: 0
    scale_sigma: 0.05
    yaw_jitter_deg: 180
    position_jitter_m: 0.1
    missing_probability: 0.0
    lods:
      - {trunk_facets: 8, branch_facets: 5, fruit_subdivisions: 1, max_distance_m: 25}
      - {trunk_facets: 6, branch_facets: 3, max_meshed_level: 1, fruit_subdivisions: 0, max_distance_m: 1000}
