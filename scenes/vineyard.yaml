# A VSP vineyard: 5 rows x 12 vines, rows 3.0 m (10 ft) apart, vines 2.0 m (6-7 ft) apart, on a
# trellis of line posts every 6 m with the cordon wire at 0.9 m (3 ft) and catch wires above.
name: vineyard
seed: 31
ground: {center_m: [11, 6], size_m: [50, 30], color: [118, 100, 70]}
blocks:
  - name: vines
    species: vsp_grapevine
    rows: 5
    plants_per_row: 12
    row_spacing_m: 3.0
    plant_spacing_m: 2.0
    origin_m: [0, 0, 0]
    row_direction_deg: 0
    scale_sigma: 0.03
    yaw_jitter_deg: 0      # vines follow their cordon wire along the row
    position_jitter_m: 0.03
    missing_probability: 0.03
    trellis:
      post_spacing_m: 6.0
      post_height_m: 1.9
      wire_heights_m: [0.9, 1.15, 1.7]
      wire_radius_m: 0.0015
      end_overhang_m: 1.5
    lods:
      - {branch_facets: 5, fruit_subdivisions: 1, max_distance_m: 20}
      - {branch_facets: 3, fruit_subdivisions: 0, max_distance_m: 1000}
