# Ground truth of the parts of one plant (or of the fixtures: plant_id 0), as parallel arrays so
# that a 2 M-leaf orchard is a few dozen compact messages. Part i is ids[i], types[i], ...,
# positions[3i..3i+2], orientations[4i..4i+3], sizes[3i..3i+2]. World frame, metres.
std_msgs/Header header
uint32 plant_id
string species
uint32[] ids
uint8[] types             # 0 ground, 1 trunk, 2 branch, 3 leaf, 4 fruit, 5 flower, 6 structure
uint8[] levels            # branch level (trunk 0); 0 for non-woody parts
uint32[] parent_ids       # 0: none
float32[] positions       # x, y, z per part
float32[] orientations    # w, x, y, z per part: local +z along a stem / a leaf's normal / a fruit's axis
float32[] sizes           # extent along the local axes per part: stems (2r, 2r, length), leaves (w, l, 0)
