"""The numbers behind scripts/analyze_bag, as pure functions on numpy arrays (no ROS, no files
except the mission file), so that they can be unit-tested against closed forms.

Times are seconds (header stamps), positions world metres, arrays of shape (N,) or (N, 3).
A trajectory is a `Trajectory(start_time_s, segments)` with `Segment(duration_s, x, y, z)`:
per-axis polynomial coefficients in ascending powers of the time since the segment began, exactly as
in agri_fly/TrajectorySegment and include/agri_fly/common/polynomial_trajectory.h.
"""
import collections
import json
import math

import numpy as np

Segment = collections.namedtuple("Segment", "duration_s x y z")
Trajectory = collections.namedtuple("Trajectory", "start_time_s segments")


def path_length(positions):
    """Sum of the distances between consecutive positions [m]."""
    p = np.asarray(positions, dtype=float).reshape(-1, 3)
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) if len(p) > 1 else 0.0


def rmse(errors):
    """Root mean square of the error vectors' norms (or of scalar errors); None when empty."""
    e = np.asarray(errors, dtype=float)
    if e.size == 0:
        return None
    squared = (e ** 2).sum(axis=1) if e.ndim == 2 else e ** 2
    return float(math.sqrt(squared.mean()))


def nees(errors, covariances):
    """Normalised estimation error squared e^T P^-1 e per sample, errors (N, d) and covariances
    (N, d, d); NaN where a covariance is not positive definite. A consistent estimator's NEES has
    mean d (its chi-square's degrees of freedom)."""
    e = np.asarray(errors, dtype=float)
    p = np.asarray(covariances, dtype=float)
    out = np.full(len(e), np.nan)
    for i in range(len(e)):
        try:
            lower = np.linalg.cholesky(p[i])
        except np.linalg.LinAlgError:
            continue
        y = np.linalg.solve(lower, e[i])
        out[i] = float(y @ y)
    return out


def time_average(t, values):
    """Time-weighted (trapezoidal) mean of a sampled signal; the sample itself for one sample."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return None
    if v.size == 1 or t[-1] <= t[0]:
        return float(v.mean())
    return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)) / (t[-1] - t[0]))


def interpolate(t_source, values, t_query, max_gap_s):
    """`values` (N, ...) sampled at increasing `t_source`, linearly interpolated at `t_query`.

    NaN where a query lies outside the samples or between two samples more than `max_gap_s` apart
    (a dropout is not bridged). Exact stamps give the sample itself."""
    ts = np.asarray(t_source, dtype=float)
    tq = np.asarray(t_query, dtype=float)
    v = np.asarray(values, dtype=float)
    out = np.full((len(tq),) + v.shape[1:], np.nan)
    if len(ts) == 0 or len(tq) == 0:
        return out
    hi = np.clip(np.searchsorted(ts, tq, side="left"), 0, len(ts) - 1)
    lo = np.clip(hi - 1, 0, len(ts) - 1)
    exact = ts[hi] == tq
    lo = np.where(exact, hi, lo)
    inside = (tq >= ts[0]) & (tq <= ts[-1]) & (exact | (ts[hi] - ts[lo] <= max_gap_s))
    span = ts[hi] - ts[lo]
    w = np.where(span > 0, (tq - ts[lo]) / np.where(span > 0, span, 1.0), 0.0)
    w = w.reshape((-1,) + (1,) * (v.ndim - 1))
    out[inside] = (v[lo] + w * (v[hi] - v[lo]))[inside]
    return out


def polynomial(coefficients, tau, derivative=0):
    """sum_k c[k] tau^k (ascending coefficients), or its `derivative`-th derivative, vectorised over tau."""
    descending = np.asarray(coefficients, dtype=float)[::-1]
    if derivative > 0:
        descending = np.polyder(descending, derivative) if len(descending) > derivative else np.zeros(1)
    return np.polyval(descending, np.asarray(tau, dtype=float))


def trajectory_from_msg(msg):
    """A Trajectory from an agri_fly/Trajectory message (anything with its fields)."""
    segments = [Segment(s.duration_s, list(s.x), list(s.y), list(s.z)) for s in msg.segments]
    return Trajectory(msg.start_time.to_sec(), segments)


def trajectory_problem(trajectory, join_tolerance_m=1e-6):
    """Why the controller would reject the trajectory (PolynomialTrajectory::validate), "" if usable."""
    if not trajectory.segments:
        return "trajectory has no segments"
    if not math.isfinite(trajectory.start_time_s):
        return "start time is not finite"
    previous = None
    for i, s in enumerate(trajectory.segments):
        if not (s.duration_s > 0.0 and math.isfinite(s.duration_s)):
            return f"segment {i}: duration must be positive and finite"
        axes = (s.x, s.y, s.z)
        if any(len(c) == 0 for c in axes):
            return f"segment {i}: an axis has no coefficients"
        if not all(math.isfinite(v) for c in axes for v in c):
            return f"segment {i}: non-finite coefficient"
        if previous is not None:
            end = [polynomial(c, previous.duration_s) for c in (previous.x, previous.y, previous.z)]
            if any(abs(e - polynomial(c, 0.0)) > join_tolerance_m for e, c in zip(end, axes)):
                return f"segment {i}: does not start where the previous segment ends"
        previous = s
    return ""


def evaluate_trajectory(trajectory, t, derivative=0):
    """Positions (N, 3) at absolute times t, as PolynomialTrajectory::evaluate: the start point before
    the start, the end point after the end, and a segment boundary belongs to the earlier segment.
    derivative=1 gives velocities, 2 accelerations (of the segment in force, held as positions are)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    durations = np.array([s.duration_s for s in trajectory.segments], dtype=float)
    ends = np.cumsum(durations)
    tau = np.maximum(t - trajectory.start_time_s, 0.0)
    index = np.minimum(np.searchsorted(ends, tau, side="left"), len(durations) - 1)
    local = np.clip(tau - (ends[index] - durations[index]), 0.0, durations[index])
    out = np.empty((len(t), 3))
    for i, s in enumerate(trajectory.segments):
        mask = index == i
        if mask.any():
            for axis, c in enumerate((s.x, s.y, s.z)):
                out[mask, axis] = polynomial(c, local[mask], derivative)
    return out


def reference_schedule(received):
    """Which trajectory the controller flies when, from the trajectory messages in the order it got them.

    `received`: [(receipt_time_s, Trajectory)]. Follows CascadedController::setTrajectory /
    promoteTrajectory: empty or invalid trajectories change nothing; a new plan drops every queued plan
    (not yet started at its receipt) that starts at or after it; a plan becomes active at its start time
    (or on receipt if that is later). Returns [(activation_time_s, Trajectory)] in activation order,
    ties in receipt order (the later one wins)."""
    entries, pending = [], []  # (activation, start, order, trajectory); pending: not active at the receipt
    for order, (receipt, trajectory) in enumerate(received):
        if trajectory_problem(trajectory):
            continue
        entries += [e for e in pending if e[0] <= receipt]
        start = trajectory.start_time_s
        pending = [e for e in pending if e[0] > receipt and e[1] < start]
        pending.append((max(start, receipt), start, order, trajectory))
    entries += pending
    entries.sort(key=lambda e: (e[0], e[2]))
    return [(e[0], e[3]) for e in entries]


def evaluate_reference(schedule, t):
    """Reference positions (N, 3) at times t from reference_schedule(); NaN before the first plan."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    out = np.full((len(t), 3), np.nan)
    if not schedule:
        return out
    activations = np.array([a for a, _ in schedule])
    active = np.searchsorted(activations, t, side="right") - 1
    for i in np.unique(active[active >= 0]):
        mask = active == i
        out[mask] = evaluate_trajectory(schedule[i][1], t[mask])
    return out


def distinct_points(points, tolerance_m=1e-6):
    """The finite points in order of first appearance, each once (within tolerance_m)."""
    out = []
    for p in np.asarray(points, dtype=float).reshape(-1, 3):
        if np.all(np.isfinite(p)) and not any(np.linalg.norm(p - q) <= tolerance_m for q in out):
            out.append(p)
    return np.array(out).reshape(-1, 3)


def load_mission(path):
    """(waypoints (N, 3), max_speed_mps or None) from a mission file: config/missions/*.json, or the
    original Agri-fly CSV of x,y,z lines (# comments). Raises ValueError naming the file."""
    text = open(path, encoding="utf-8").read()
    try:
        if str(path).endswith(".csv"):
            rows = [line.split("#", 1)[0].strip() for line in text.splitlines()]
            waypoints = [[float(v) for v in row.split(",")] for row in rows if row]
            max_speed = None
        else:
            mission = json.loads(text)
            waypoints = [w["position"] if isinstance(w, dict) else w for w in mission["waypoints"]]
            max_speed = mission.get("max_speed_mps")
        array = np.array(waypoints, dtype=float)
        if array.ndim != 2 or array.shape[1] != 3 or len(array) == 0:
            raise ValueError("expected a non-empty list of x, y, z waypoints")
    except (ValueError, KeyError, TypeError) as e:
        raise ValueError(f"{path}: not a mission file: {e}") from e
    return array, max_speed
