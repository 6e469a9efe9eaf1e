# One placed plant (or, in PlantArray.fixtures, the ground or a structure: plant_id 0).
uint32 plant_id                 # 1..P, dense; 0 for fixtures
string species                  # e.g. "almond"; "ground", "trellis", "greenhouse_frame"... for fixtures
geometry_msgs/Pose pose         # plant frame -> world (base on the ground, +z up)
float64 scale                   # size factor it was built with
uint64 seed                     # generator seed it was built with
geometry_msgs/Point bounds_min  # world-frame bounding box of its full-detail mesh [m]
geometry_msgs/Point bounds_max
uint32 first_part_id            # its parts are first_part_id .. first_part_id + part_count - 1
uint32 part_count
