# A piecewise polynomial trajectory in header.frame_id (world). The planner's output and the
# controller's input: a user's planner only has to publish this.
# header.stamp: the time of the data it was planned from (e.g. the depth frame); lockstep
# acknowledges trajectories by it.
Header header
time start_time          # absolute time of the first segment's tau = 0
TrajectorySegment[] segments
string source            # who made it, e.g. "depth_planner", "figure8"
bool is_fallback         # true for a braking / emergency trajectory
