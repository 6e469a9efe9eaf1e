# The vehicle touched something it should not (or hit the ground too hard).
Header header
geometry_msgs/Point position        # vehicle position at contact, world
geometry_msgs/Vector3 velocity      # vehicle velocity at contact, world [m/s]
float64 penetration_m               # how deep the vehicle sphere overlaps the obstacle
uint32 part_id                      # 0 for the ground
uint32 plant_id
string part_type                    # ground, trunk, branch, leaf, fruit, structure
