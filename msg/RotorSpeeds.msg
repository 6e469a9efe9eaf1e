# Commanded rotor angular speeds, one per rotor in the airframe's rotor order.
# header.stamp is the control tick this command answers (lockstep matches on it exactly).
Header header
float64[] angular_velocities_radps
