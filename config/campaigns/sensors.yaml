# Perfect against realistic sensors (docs/sensors.md; figures in docs/benchmarks.md): the almond and
# walnut missions with ground-truth or D455 depth, open-sky or canopy GPS (the datasheet IMU
# throughout), seeds 1-5 at each mission's own speed, navigation-only cameras. 40 runs.
#   scripts/campaign run config/campaigns/sensors.yaml --workers 2
name: sensors
description: >-
  The almond orchard and walnut missions with ground-truth or D455 depth and open-sky or canopy GPS,
  seeds 1-5, navigation-only cameras.
time_limit_s: 900
retries: 1
retry_on: [timeout, crashed]
keep: [report]
args:
  cameras: "[front]"
  collect_data: false
grid:
  mission: [config/missions/almond_orchard.json, config/missions/walnut_demo.json]
  seed: {first: 1, count: 5}
  args:
    depth_preset: [ground_truth, d455]
    canopy_gps: ["false", "true"]
slurm:
  cpus_per_task: 2
  mem_mb: 4000
