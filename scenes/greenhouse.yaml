# A high-tech Venlo greenhouse (5 spans of 4 m, gutter 4.5 m, ridge 5.3 m, 30 m long): three
# table-top strawberry rows (rims at 1.2 m) on one side, four high-wire tomato rows on the
# other, a 2.5 m clear aisle between them to fly in.
name: greenhouse
seed: 5
ground: {center_m: [10, 6.5], size_m: [40, 30], color: [150, 150, 145]}
structures:
  - {type: greenhouse_frame, origin_m: [10, 6.5, 0], length_m: 30, spans: 5, span_width_m: 4.0,
     gutter_height_m: 4.5, ridge_height_m: 5.3, post_spacing_m: 5.0}
  - {type: strawberry_table, origin_m: [10, 1.0, 0], length_m: 20, rim_height_m: 1.2}
  - {type: strawberry_table, origin_m: [10, 2.5, 0], length_m: 20, rim_height_m: 1.2}
  - {type: strawberry_table, origin_m: [10, 4.0, 0], length_m: 20, rim_height_m: 1.2}
blocks:
  - name: strawberry_tables
    species: strawberry
    rows: 3                     # one per table, on the trough centre line
    plants_per_row: 45
    row_spacing_m: 1.5
    plant_spacing_m: 0.44
    origin_m: [0.32, 1.0, 0]
    tier_heights_m: [1.18]      # the substrate surface: rim_height_m - substrate_below_rim_m
    yaw_jitter_deg: 180
    position_jitter_m: 0.01
    missing_probability: 0.02
    scale_sigma: 0.08
    lods:
      - {fruit_subdivisions: 1, max_distance_m: 12}
      - {leaf_single_quad: true, fruit_subdivisions: 0, max_distance_m: 1000}
  - name: tomato_rows
    species: tomato
    rows: 4
    plants_per_row: 40
    row_spacing_m: 1.6
    plant_spacing_m: 0.5
    origin_m: [0.25, 7.5, 0]
    yaw_jitter_deg: 180
    position_jitter_m: 0.03
    missing_probability: 0.01
    scale_sigma: 0.06
    lods:
      - {fruit_subdivisions: 1, max_distance_m: 12}
      - {leaf_single_quad: true, fruit_subdivisions: 0, max_distance_m: 1000}
