# One segment of a piecewise polynomial: p(tau) = sum_k c[k] * tau^k, tau in [0, duration_s],
# tau counted from the start of this segment. Coefficients in ascending powers, SI units.
float64 duration_s
float64[] x
float64[] y
float64[] z
float64[] yaw   # may be empty: keep the current yaw
