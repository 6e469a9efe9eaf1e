# The figure-8 demo (fly_figure8.launch): take off, one figure-8, land. Keys: Figure8Params.
start_time_s: 1.0          # take-off begins (sim time)
altitude_m: 2.0
x_amplitude_m: 3.0
y_amplitude_m: 2.0
peak_speed_mps: 2.0        # at the crossing point, the fastest point of the curve
loops: 1
ramp_duration_s: 2.0
takeoff_duration_s: 3.0
hover_duration_s: 1.0
landing_speed_mps: 0.5
landing_overshoot_m: 0.15
knot_interval_s: 0.2
time_limit_s: 60.0         # sim seconds; the run fails if it has not landed by then
