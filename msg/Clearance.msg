# quadcopter_sim: how far the vehicle is from the nearest woody part of the scene (trunks, branches,
# structures: what the vehicle collides with; leaves and fruit are not obstacles), on
# ground_truth/clearance at the simulator's clearance rate. Ground truth, from the scene's BVH.
Header header                       # stamp: sim time of the ground-truth state; frame_id: world
float64 clearance_m                 # nearest woody surface minus the vehicle's collision radius [m]; < 0: contact
float64 distance_m                  # vehicle centre to the nearest woody surface [m]
uint32 part_id                      # the nearest part (0: none within max_range_m)
geometry_msgs/Point position        # vehicle position, world [m]
