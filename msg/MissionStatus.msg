# mission_manager: the mission's state at one of its ticks (10 Hz).
Header header
string phase              # waiting_for_estimator, taking_off, flying, landing, landed, aborted
int32 waypoint_index      # the waypoint being flown to (0-based), -1 when none
int32 waypoints_reached
int32 waypoints_total
bool capture              # data cameras are recording
string[] capture_cameras  # which (the mission's record_cameras while capture is on, else empty)
string text               # one human-readable line (the abort reason when aborted)
