# A Central-Valley almond block: 5 rows x 10 trees, rows 6.7 m (22 ft) apart, trees 5.5 m (18 ft)
# apart in the row (UC ANR and modern California spacing; docs/references.md). Rows run along +x;
# the drone flies the 6.7 m corridors between them at 1.5-2.5 m, under the scaffolds.
name: almond_orchard
seed: 2024
ground: {center_m: [25, 13.4], size_m: [90, 60], color: [112, 92, 64]}
blocks:
  - name: almonds
    species: almond
    rows: 5
    plants_per_row: 10
    row_spacing_m: 6.7
    plant_spacing_m: 5.5
    origin_m: [0, 0, 0]
    row_direction_deg: 0
    scale_mean: 1.0
    scale_sigma: 0.05
    yaw_jitter_deg: 180
    position_jitter_m: 0.1
    missing_probability: 0.02
    lods:
      - {trunk_facets: 8, branch_facets: 5, leaf_single_quad: true, fruit_subdivisions: 1, max_distance_m: 25}
      - {trunk_facets: 6, branch_facets: 3, max_meshed_level: 1, fruit_subdivisions: 0, max_distance_m: 1000}
