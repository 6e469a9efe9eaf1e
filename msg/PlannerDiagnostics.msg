# depth_planner: what happened on one depth frame. header.stamp = the depth frame's stamp.
# Published for every depth frame, also before a goal exists (then has_goal = false and the
# counters are zero).
Header header
bool has_goal
bool planned              # a trajectory was published for this frame
bool is_fallback          # the published trajectory is the braking fallback
string fallback_reason    # why (empty otherwise), e.g. "unsupported depth encoding rgb8"
bool started_from_odometry  # initial state from odometry (no previous plan, or it diverged)
string behaviour          # what the replanner did: plan, turn_in_place, brake, scan, back_off, climb, exhausted
# Candidates at each stage (budget counted in candidates; see config/planner.yaml)
int32 candidates
int32 rejected_cost
int32 rejected_input       # thrust or body rates
int32 rejected_speed       # over the speed bound
int32 collision_checked
int32 rejected_collision
int32 improved
int32 pyramids
int32 valid_pixels
float64 chosen_cost       # progress-rate cost of the chosen trajectory (negated m/s; lower is better)
float64 compute_time_s    # wall-clock time of the plan (informational only; never used for logic)
