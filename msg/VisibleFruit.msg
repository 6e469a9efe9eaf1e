# One fruit in a camera's view (renderer's fruit_visibility service).
uint32 part_id
uint32 plant_id
uint32 visible_pixels              # pixels showing the fruit in the instance image
uint32 unoccluded_pixels           # pixels it would cover with every non-fruit part removed
float32 visible_fraction           # visible_pixels / unoccluded_pixels, 0..1
float32 raycast_visible_fraction   # share of rays to its camera-facing surface that reach it; -1 if not computed
sensor_msgs/RegionOfInterest bbox  # of the visible pixels (of the unoccluded ones when none is visible)
float32 distance_m                 # camera centre to fruit centre
float32 mean_depth_m               # mean optical-axis depth of its visible pixels
float32 radius_m
geometry_msgs/Point position       # fruit centre, world frame
