# Every plant of the scene (latched on scene/plants).
std_msgs/Header header          # frame_id: the world frame
string scene                    # scene name
uint64 seed                     # scene seed
string scene_file               # absolute path of the scene file it was built from
string scene_file_digest        # "fnv1a64:" + 16 hex digits of that file's bytes (replay.launch checks it)
uint32 part_count               # parts in the whole scene (ids 1..part_count)
agri_fly/PlantInfo[] plants
agri_fly/PlantInfo[] fixtures   # ground and structures
