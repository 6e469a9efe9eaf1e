# Cameras served by the `renderer` node (docs/renderer.md). Mounts are in base_link (x forward,
# y left, z up) and match models/*.urdf: camera_<name> links, optical frames <name>_optical
# (rpy -90, 0, -90 deg on top of the mount). Rates are in sim time on TickClock ticks of tick_s.
tick_s: 0.002   # frames on the 2 ms control grid, where ground truth and estimates exist
seed: 1                      # sensor-noise seed (streams per camera and tick are derived from it)

# Dataset cameras (dataset: true) annotate these part types in annotations.json: any of fruit,
# trunk, branch, leaf. Leaf and branch masks are off by default: in a canopy frame they are
# thousands of annotations, megabytes per image.
dataset:
  annotate: [fruit, trunk]

renderer:
  # The sun of a place at a time (NOAA's solar position, docs/renderer.md; world axes east, north,
  # up): the GPS origin of config/sensors.yaml on a June late morning, 64 deg up in the east-south-
  # east. The missions' sun_time:= argument moves it through the day; a fixed
  # `sun_direction: [x, y, z]` (towards the sun, world frame) may be given instead.
  sun: {latitude_deg: 37.7596, longitude_deg: -121.9477, time: "2026-06-21T11:30:00-07:00"}
  ambient: 0.45
  diffuse: 0.6
  leaf_transmittance: 0.1            # a leaf's shaded side takes this share of the sun (green leaves: 0.05-0.15)
  sky_color: [150, 195, 235]          # the sky where sky_model is false
  # The sky from the CIE standard clear sky round the sun, whitening to the horizon, and below
  # the horizon the scene's ground beyond the view distance seen through the air (Koschmieder);
  # colour only (docs/renderer.md, "Sky and distance").
  sky_model: true
  sky: {zenith_color: [150, 195, 235], horizon_color: [222, 228, 235], zenith_luminance: 0.6, visibility_m: 20000}
  # The sun's shadow map over everything that casts (all but the ground), drawn once at full
  # detail: 4096 texels over the almond orchard's 50 m are ~1.5 cm, near the sun's own penumbra
  # under a crown. 0: no shadows. Colour only; depth and ids never change (docs/renderer.md, "Light").
  shadow_map_size_px: 4096
  # The sky light a point takes is the share of the sky it sees through the plants, baked per
  # vertex at upload (Beer-Lambert through the plants' own leaves and wood): dark inside crowns.
  ambient_occlusion: true
  frustum_culling: true
  level_of_detail: true
  lod_distance_scale: 1.5            # > 1: coarser LODs nearer (faster); LODs are chosen per cull cell
  cull_cell_size_m: 2.0              # meshes are culled, and their LOD chosen, in cells of this size (0: whole chunks)
  raster_flush_triangles: 20000      # glFlush every this many triangles: rasterise near cells while far ones are binned
  # Renderer-made LODs beyond the scene's: a hashed subset of the leaves, enlarged to keep the
  # canopy's cover, and (octahedral_fruit, default true) each fruit an 8-triangle octahedron;
  # kept leaves and fruit keep their ids, wood is untouched.
  thinned_lods:
    - {from_distance_m: 8.0, leaf_keep_fraction: 0.3}
    - {from_distance_m: 16.0, leaf_keep_fraction: 0.1}
  llvmpipe_threads: 2                # LP_NUM_THREADS when unset

# Sensor-effect presets (SensorEffectsParams; every key 0 = off). Sources and rules: docs/sensors.md.
effects_presets:
  ground_truth: {}                   # the render as it is
  d455:                              # Intel RealSense D455 stereo depth at this camera's resolution
    depth_stereo_baseline_m: 0.095   # 95 mm baseline (D455 datasheet)
    depth_subpixel_rms_px: 0.08      # subpixel RMS: sigma_z = z^2 * 0.08 / (fx * 0.095)
    depth_min_structure_px: 3        # narrower than 3 px: not matched, the background shows (assumed)
    depth_min_range_m: 0.52          # Min-Z ~52 cm at 1280x720 (D455 datasheet); nearer -> -inf
    depth_max_range_m: 6.0           # end of the ideal range 0.6-6 m; beyond -> +inf (no return)
    depth_edge_hole_probability: 0.3 # holes at depth discontinuities (assumed)
    depth_edge_relative_step: 0.05

cameras:
  # D455-like depth camera with aligned RGB; the planner's input (launch remaps camera/* -> front/*).
  - name: front
    rate_hz: 30
    width_px: 640
    height_px: 480
    hfov_deg: 87
    near_m: 0.3
    far_m: 10.0
    view_distance_m: 20.0            # colour/instance see this far along the axis; culls beyond (30 m: ~14 fps)
    position_m: [0.1, 0.0, 0.0]      # 0.1 m ahead of the centre, as Agri-fly (docs/references.md)
    rpy_deg: [0, 0, 0]
    rgb: true
    depth: true
    instance: true
    # Sensor effects: a preset of effects_presets, keys given here override it. ground_truth: perfect
    # depth; d455: the RealSense D455 model (docs/sensors.md). The missions take depth_preset:=d455.
    effects:
      preset: ground_truth
    # The colour's exposure steers each frame towards a mean luma of target_luminance, as a camera's
    # auto-exposure does (docs/renderer.md, "Exposure"); {mode: fixed, ev: 0} keeps one for a dataset.
    exposure: {mode: auto, target_luminance: 0.35, adaptation_rate: 0.25, min_ev: -3, max_ev: 3}

  # Data-collection cameras yawed +-90 deg (the paper saves side images every 0.3 s).
  - name: left
    rate_hz: 3.3333333333
    width_px: 1280
    height_px: 960
    hfov_deg: 80
    near_m: 0.1
    far_m: 15.0                      # the neighbouring rows; farther trees are not annotated
    view_distance_m: 15.0
    position_m: [0.0, 0.05, 0.0]
    rpy_deg: [0, 0, 90]
    rgb: true
    depth: true
    instance: true
    dataset: true                    # full_detail defaults to true for dataset cameras
    exposure: {mode: auto}

  - name: right
    rate_hz: 3.3333333333
    width_px: 1280
    height_px: 960
    hfov_deg: 80
    near_m: 0.1
    far_m: 15.0
    view_distance_m: 15.0
    position_m: [0.0, -0.05, 0.0]
    rpy_deg: [0, 0, -90]
    rgb: true
    depth: true
    instance: true
    dataset: true
    exposure: {mode: auto}

  # Chase camera for videos: behind and above, pitched down 15 deg; colour only.
  - name: chase
    rate_hz: 5
    width_px: 640
    height_px: 360
    hfov_deg: 75
    near_m: 0.1
    far_m: 60.0
    view_distance_m: 60.0
    position_m: [-2.5, 0.0, 1.0]
    rpy_deg: [0, 15, 0]
    rgb: true
    depth: false
    instance: false
    exposure: {mode: auto}
