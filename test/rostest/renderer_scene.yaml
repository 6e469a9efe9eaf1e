# A small almond row for the renderer rostest: quick to build, same species and LODs as almond_orchard.
name: renderer_test_row
seed: 7
ground: {center_m: [5, 3], size_m: [40, 30], color: [112, 92, 64]}
blocks:
  - name: almonds
    species: almond
    rows: 2
    plants_per_row: 2
    row_spacing_m: 6.7
    plant_spacing_m: 5.5
    origin_m: [4, -3.35, 0]
    row_direction_deg: 0
    yaw_jitter_deg: 180
    lods:
      - {trunk_facets: 8, branch_facets: 5, leaf_single_quad: true, fruit_subdivisions: 1, max_distance_m: 25}
      - {trunk_facets: 6, branch_facets: 3, max_meshed_level: 1, fruit_subdivisions: 0, max_distance_m: 1000}
