# An indoor vertical farm: three 10 m racks, 1.2 m deep, with four lettuce trays (tops at 0.3,
# 0.9, 1.5, 2.1 m: 60 cm per tier, LED bars under each tray above), two rows of lettuce per tray
# and 1.8 m aisles between the racks to fly in.
name: vertical_farm
seed: 9
ground: {center_m: [5, 3.6], size_m: [16, 12], color: [170, 170, 170]}
structures:
  - {type: vertical_farm_rack, origin_m: [5, 0.6, 0], length_m: 10, depth_m: 1.2, tiers: 4, first_tier_height_m: 0.3, tier_spacing_m: 0.6}
  - {type: vertical_farm_rack, origin_m: [5, 3.6, 0], length_m: 10, depth_m: 1.2, tiers: 4, first_tier_height_m: 0.3, tier_spacing_m: 0.6}
  - {type: vertical_farm_rack, origin_m: [5, 6.6, 0], length_m: 10, depth_m: 1.2, tiers: 4, first_tier_height_m: 0.3, tier_spacing_m: 0.6}
blocks:
  - name: rack_1
    species: lettuce
    rows: 2
    plants_per_row: 33
    row_spacing_m: 0.6
    plant_spacing_m: 0.3
    origin_m: [0.35, 0.3, 0]
    tier_heights_m: [0.3, 0.9, 1.5, 2.1]   # on the shelves
    yaw_jitter_deg: 180
    position_jitter_m: 0.01
    missing_probability: 0.02
    scale_sigma: 0.08
    lods:
      - {max_distance_m: 8}
      - {leaf_single_quad: true, max_distance_m: 1000}
  - name: rack_2
    species: lettuce
    rows: 2
    plants_per_row: 33
    row_spacing_m: 0.6
    plant_spacing_m: 0.3
    origin_m: [0.35, 3.3, 0]
    tier_heights_m: [0.3, 0.9, 1.5, 2.1]   # on the shelves
    yaw_jitter_deg: 180
    position_jitter_m: 0.01
    missing_probability: 0.02
    scale_sigma: 0.08
    lods:
      - {max_distance_m: 8}
      - {leaf_single_quad: true, max_distance_m: 1000}
  - name: rack_3
    species: lettuce
    rows: 2
    plants_per_row: 33
    row_spacing_m: 0.6
    plant_spacing_m: 0.3
    origin_m: [0.35, 6.3, 0]
    tier_heights_m: [0.3, 0.9, 1.5, 2.1]   # on the shelves
    yaw_jitter_deg: 180
    position_jitter_m: 0.01
    missing_probability: 0.02
    scale_sigma: 0.08
    lods:
      - {max_distance_m: 8}
      - {leaf_single_quad: true, max_distance_m: 1000}
