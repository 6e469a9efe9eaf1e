"""scripts/analyze_bag on synthetic bags with closed-form answers, and its pure functions.

The bag: 10 s of straight flight along +x at 1.5 m/s, 2 m up (ground truth at 100 Hz); the estimate
is the truth offset by (0.3, -0.4, 0) (|offset| 0.5 m) once the estimator has aligned at 1 s (before,
it reports initialising and publishes its guess, the origin, metres away); the trajectories put the reference 0.2 m to
the side of the flown line, switching plans in the controller's way (a queued plan superseded, an
invalid one ignored); the clearance is 0.4 + 0.1 (t - 6.2)^2 (minimum 0.4 m at 6.2 s).

agri_fly's messages are generated from msg/*.msg at test time (genpy.dynamic), so the bag carries the
definitions of this checkout whether or not the workspace's Python messages are built."""
import json
import math
import os
import subprocess
import sys

import genmsg
import genmsg.gentools
import genmsg.msg_loader
import genpy.dynamic
import numpy as np
import pytest
import rosbag
import rospkg
import rospy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry

from conftest import REPO

sys.path.insert(0, str(REPO / "scripts"))
import agri_fly_analysis as fa  # noqa: E402

SCRIPT = REPO / "scripts" / "analyze_bag"
SPEED = 1.5
DURATION = 10.0
OFFSET = np.array([0.3, -0.4, 0.0])
SETTLE = 1.0  # the estimator reports initialising before this [s]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def agri_fly_message(name):
    """The class of agri_fly/<name> built from this checkout's msg/ (and its dependencies')."""
    rospack = rospkg.RosPack()
    search = {pkg: [os.path.join(rospack.get_path(pkg), "msg")] for pkg in ("std_msgs", "geometry_msgs")}
    search["agri_fly"] = [str(REPO / "msg")]
    context = genmsg.MsgContext.create_default()
    spec = genmsg.msg_loader.load_msg_by_type(context, f"agri_fly/{name}", search)
    genmsg.msg_loader.load_depends(context, spec, search)
    return genpy.dynamic.generate_dynamic(spec.full_name, genmsg.gentools.compute_full_text(context, spec))


MSG = {name: agri_fly_message(name) for name in ("Trajectory", "MissionStatus", "Collision", "PlantArray",
                                                 "Clearance", "EstimatorStatus")}


def new(type_name, **fields):
    package_type = f"agri_fly/{type_name}"
    for classes in MSG.values():
        if package_type in classes:
            return classes[package_type](**fields)
    raise KeyError(type_name)


def segment(duration, x, y, z):
    return new("TrajectorySegment", duration_s=duration, x=x, y=y, z=z, yaw=[])


def trajectory_msg(stamp, start, segments):
    msg = new("Trajectory", segments=segments, source="test")
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.start_time = rospy.Time.from_sec(start)
    return msg


def truth_position(t):
    return np.array([SPEED * t, 0.0, 2.0])


def odometry(t, position, sigma=0.0):
    msg = Odometry()
    msg.header.stamp = rospy.Time.from_sec(t)
    msg.header.frame_id = "world"
    msg.pose.pose.position.x, msg.pose.pose.position.y, msg.pose.pose.position.z = position
    msg.pose.pose.orientation.w = 1.0
    covariance = [0.0] * 36
    covariance[0] = covariance[7] = covariance[14] = sigma ** 2
    msg.pose.covariance = covariance
    msg.twist.twist.linear.x = SPEED  # body frame = world frame here (no rotation)
    return msg


def write_bag(path, skip=()):
    """The synthetic flight; topics in `skip` are left out."""
    def write(bag, topic, msg, t):
        if topic not in skip:
            bag.write("/" + topic, msg, rospy.Time.from_sec(t))

    with rosbag.Bag(str(path), "w") as bag:
        plants = new("PlantArray", scene="test_row", seed=1, part_count=20)
        for i, x in enumerate((4.0, 11.0)):
            info = new("PlantInfo", plant_id=i + 1, species="almond", scale=1.0, part_count=10)
            info.pose.position.x, info.pose.position.y = x, 2.0
            info.pose.orientation.w = 1.0
            info.bounds_min.x, info.bounds_min.y, info.bounds_max.x, info.bounds_max.y, info.bounds_max.z = (
                x - 1.0, 1.0, x + 1.0, 3.0, 3.0)
            plants.plants.append(info)
        write(bag, "scene/plants", plants, 0.0)
        # Trajectories in the order the controller gets them: y = +0.2 until 4 s, then y = -0.2.
        plans = [
            (0.0, 0.0, [segment(4.0, [0.0, SPEED], [0.2], [2.0])]),
            (2.0, 2.02, [segment(0.0, [0.0], [9.0], [9.0])]),  # invalid (zero duration): ignored
            (3.0, 5.0, [segment(5.0, [0.0], [5.0], [2.0])]),   # queued, then superseded by the next
            (3.9, 4.0, [segment(3.0, [6.0, SPEED], [-0.2], [2.0]), segment(3.0, [10.5, SPEED], [-0.2], [2.0])]),
            (5.0, 5.0, []),  # an empty answer (mission manager tick): keeps the current plan
        ]
        for stamp, start, segments in plans:
            write(bag, "trajectory", trajectory_msg(stamp, start, segments), stamp)
        n = int(round(DURATION * 100))
        for k in range(n + 1):
            t = k / 100.0
            write(bag, "ground_truth/odometry", odometry(t, truth_position(t)), t)
            sigma = 0.1 if k < 0.4 * (n + 1) else 0.5  # y offset 0.4 > 3 * 0.1: outside for the first 40 %
            settling = t < SETTLE
            write(bag, "odometry", odometry(t, np.zeros(3) if settling else truth_position(t) + OFFSET,
                                            3.0 if settling else sigma), t)
        for t in (0.0, 0.5, SETTLE, 5.0):
            status = new("EstimatorStatus", status=0 if t < SETTLE else 1,
                         status_name="initialising" if t < SETTLE else "ok")
            status.header.stamp = rospy.Time.from_sec(t)
            write(bag, "estimator/status", status, t)
        for k in range(int(DURATION * 50) + 1):
            t = k / 50.0
            c = new("Clearance", clearance_m=0.4 + 0.1 * (t - 6.2) ** 2, distance_m=0.0, part_id=7)
            c.header.stamp = rospy.Time.from_sec(t)
            c.distance_m = c.clearance_m + 0.3
            c.position.x, c.position.z = SPEED * t, 2.0
            write(bag, "ground_truth/clearance", c, t)
        for k in range(int(DURATION * 10) + 1):
            t = k / 10.0
            goal = PoseStamped()
            goal.header.stamp = rospy.Time.from_sec(t)
            position = [math.nan] * 3 if t < 1.0 else [5.0 * (1 + min(int((t - 1.0) / 3.0), 2)), 0.0, 2.0]
            goal.pose.position.x, goal.pose.position.y, goal.pose.position.z = position
            write(bag, "mission/goal", goal, t)
            phase = "taking_off" if t < 1.0 else "flying" if t < 9.5 else "landed"
            status = new("MissionStatus", phase=phase, waypoint_index=-1, waypoints_reached=3 if t >= 9.5 else 0,
                         waypoints_total=3, text=phase)
            status.header.stamp = goal.header.stamp
            write(bag, "mission/status", status, t)
        hit = new("Collision", penetration_m=0.01, part_id=7, plant_id=2, part_type="branch")
        hit.header.stamp = rospy.Time.from_sec(7.0)
        write(bag, "collisions", hit, 7.0)
    return path


def run(*args):
    return subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=300,
                          stdin=subprocess.DEVNULL)


def assert_png(path):
    data = path.read_bytes()
    assert data.startswith(PNG_SIGNATURE), path
    import matplotlib.image

    image = matplotlib.image.imread(str(path))
    assert image.ndim == 3 and image.shape[0] > 100 and image.shape[1] > 100, path
    assert image[..., :3].std() > 0.01, f"{path} is blank"


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    """The analysis of the complete bag (default output folder)."""
    folder = tmp_path_factory.mktemp("full")
    bag = write_bag(folder / "flight.bag")
    result = run(bag)
    assert result.returncode == 0, result.stderr
    out = folder / "flight_analysis"
    return out, json.loads((out / "summary.json").read_text())


def test_summary_matches_the_closed_form(full):
    _, s = full
    assert s["duration_s"] == pytest.approx(DURATION)
    assert s["path_length_m"] == pytest.approx(SPEED * DURATION, rel=1e-9)
    assert s["max_speed_mps"] == pytest.approx(SPEED)
    assert s["mean_speed_mps"] == pytest.approx(SPEED)
    assert s["tracking_rmse_m"] == pytest.approx(0.2, abs=1e-9)
    assert s["tracking_max_error_m"] == pytest.approx(0.2, abs=1e-9)
    # The settling phase (the origin guess, > 3 m off) is not in the error: it is the offset throughout.
    assert s["estimation_start_s"] == pytest.approx(SETTLE)
    assert s["estimation_settling_excluded_s"] == pytest.approx(SETTLE)
    assert s["estimation_rmse_m"] == pytest.approx(np.linalg.norm(OFFSET), abs=1e-9)
    assert s["estimation_max_error_m"] == pytest.approx(np.linalg.norm(OFFSET), abs=1e-9)
    aligned = [k for k in range(1001) if k / 100.0 >= SETTLE]
    outside = [k for k in aligned if k < 0.4 * 1001]
    assert s["estimation_outside_3sigma_fraction"] == pytest.approx(len(outside) / len(aligned), abs=1e-9)
    # NEES |offset|^2 / sigma^2: 25 while sigma is 0.1 m, 1 once it is 0.5 m.
    nees = [0.25 / (0.1 ** 2 if k < 0.4 * 1001 else 0.5 ** 2) for k in aligned]
    assert s["estimation_position_nees_mean"] == pytest.approx(np.mean(nees), rel=1e-9)
    assert s["min_clearance_m"] == pytest.approx(0.4, abs=1e-9)
    assert s["min_clearance_time_s"] == pytest.approx(6.2, abs=1e-6)
    assert s["min_clearance_part_id"] == 7
    assert s["min_clearance_position"] == pytest.approx([SPEED * 6.2, 0.0, 2.0])
    assert s["collisions"] == 1 and s["collision_events"][0]["part_type"] == "branch"
    assert (s["waypoints_reached"], s["waypoints_total"], s["final_phase"]) == (3, 3, "landed")
    assert s["waypoints_source"] == "mission/goal"
    assert s["waypoints"] == [[5.0, 0.0, 2.0], [10.0, 0.0, 2.0], [15.0, 0.0, 2.0]]
    assert s["plants"] == 2 and s["scene"] == "test_row"
    assert s["speed_limit_mps"] is None  # neither --mission nor a report.json beside the bag
    assert s["notes"] == []


def test_every_figure_is_a_png_and_the_markdown_has_the_numbers(full):
    out, s = full
    names = ["map.png", "tracking.png", "estimation.png", "clearance.png", "speed.png"]
    assert sorted(s["figures"]) == sorted(names)
    for name in names:
        assert_png(out / name)
    md = (out / "summary.md").read_text()
    assert "| path length | 15.00 m |" in md
    assert "| min clearance | 0.400 m at 6.20 s |" in md
    assert sorted(p.name for p in out.iterdir()) == sorted(names + ["summary.json", "summary.md"])


def test_without_estimator_status_the_settling_is_in_the_error_and_a_note_says_so(tmp_path):
    bag = write_bag(tmp_path / "flight.bag", skip=("estimator/status",))
    result = run(bag, "--out", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["estimation_start_s"] is None
    # The last guess before alignment (at the origin) is the farthest from the vehicle.
    assert s["estimation_max_error_m"] == pytest.approx(np.linalg.norm(truth_position(SETTLE - 0.01)), abs=1e-9)
    assert any("estimator/status" in n for n in s["notes"])


def test_the_speed_limit_comes_from_the_report_beside_the_bag(tmp_path):
    bag = write_bag(tmp_path / "flight.bag")
    (tmp_path / "report.json").write_text(json.dumps({"success": True, "max_speed_mps": 1.2}))
    result = run(bag, "--out", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert (s["speed_limit_mps"], s["speed_limit_source"]) == (1.2, "report.json")


def test_missing_topics_are_skipped_with_a_note(tmp_path):
    bag = write_bag(tmp_path / "partial.bag", skip=("ground_truth/clearance", "trajectory"))
    out = tmp_path / "out"
    result = run(bag, "--out", out)
    assert result.returncode == 0, result.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["min_clearance_m"] is None and s["tracking_rmse_m"] is None
    assert any("ground_truth/clearance" in n and "clearance.png skipped" in n for n in s["notes"])
    assert any("tracking.png skipped" in n for n in s["notes"])
    assert sorted(s["figures"]) == ["estimation.png", "map.png", "speed.png"]
    assert not (out / "clearance.png").exists() and not (out / "tracking.png").exists()
    assert s["path_length_m"] == pytest.approx(SPEED * DURATION)
    assert "ground_truth/clearance" in (out / "summary.md").read_text()


def test_waypoints_from_a_mission_file_into_an_existing_folder(tmp_path):
    bag = write_bag(tmp_path / "flight.bag", skip=("mission/goal",))
    out = tmp_path / "existing"
    out.mkdir()
    (out / "keep.txt").write_text("user file")
    waypoints = [[12.0, 3.35, 2.0], [27.0, 3.35, 1.5], [42.0, -3.35, 2.5]]
    json_mission = tmp_path / "row.json"
    json_mission.write_text(json.dumps({"name": "row", "waypoints": [{"position": w} for w in waypoints]}))
    csv_mission = tmp_path / "row.csv"  # the original Agri-fly format
    csv_mission.write_text("# x,y,z\n" + "".join(",".join(str(v) for v in w) + "\n" for w in waypoints))
    for mission in (json_mission, csv_mission):
        result = run(bag, "--out", out, "--mission", mission)
        assert result.returncode == 0, result.stderr
        s = json.loads((out / "summary.json").read_text())
        assert s["waypoints_source"] == str(mission)
        assert s["waypoints"] == waypoints
    assert (out / "keep.txt").read_text() == "user file"
    assert not [p for p in out.iterdir() if p.name.startswith(".")], "temporary folder left behind"


@pytest.mark.parametrize("content", [b"", b"#ROSBAG V2.0\n" + b"\x00garbage" * 50, None])
def test_a_corrupt_bag_exits_1_naming_it_and_writes_nothing(tmp_path, content):
    bag = tmp_path / "broken.bag"
    if content is None:  # a real bag cut short, as a killed recorder leaves it
        data = write_bag(tmp_path / "good.bag").read_bytes()
        (tmp_path / "good.bag").unlink()
        content = data[: len(data) // 2]
    bag.write_bytes(content)
    result = run(bag)
    assert result.returncode == 1
    assert str(bag) in result.stderr and "Traceback" not in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.bag"]


def test_a_missing_bag_or_an_unwritable_folder_exits_1_naming_it(tmp_path):
    missing = tmp_path / "nothing.bag"
    result = run(missing)
    assert result.returncode == 1 and str(missing) in result.stderr
    bag = write_bag(tmp_path / "flight.bag")
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = run(bag, "--out", blocker / "out")
    assert result.returncode == 1 and str(blocker / "out") in result.stderr and "Traceback" not in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "flight.bag"]


# The pure functions against independent truths.

def test_path_length_and_rmse_closed_forms():
    angles = np.linspace(0, 2 * np.pi, 10001)
    circle = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
    assert fa.path_length(circle) == pytest.approx(2 * np.pi, rel=1e-7)
    assert fa.path_length(circle[:1]) == 0.0
    assert fa.rmse([[3.0, 4.0, 0.0], [0.0, 0.0, 0.0]]) == pytest.approx(math.sqrt(12.5))
    assert fa.rmse(np.zeros((0, 3))) is None
    assert fa.time_average([0.0, 1.0, 3.0], [0.0, 2.0, 2.0]) == pytest.approx((1.0 + 4.0) / 3.0)


def test_nees_against_a_brute_force_inverse():
    rng = np.random.default_rng(7)
    errors = rng.normal(size=(50, 3))
    a = rng.normal(size=(50, 3, 3))
    covariances = a @ np.transpose(a, (0, 2, 1)) + 0.1 * np.eye(3)
    expected = [e @ np.linalg.inv(p) @ e for e, p in zip(errors, covariances)]
    assert fa.nees(errors, covariances) == pytest.approx(expected, rel=1e-9)
    # A consistent sample (errors drawn from the covariance) averages to its dof.
    draws = np.array([rng.multivariate_normal(np.zeros(3), covariances[i % 50]) for i in range(20000)])
    assert np.mean(fa.nees(draws, covariances[np.arange(20000) % 50])) == pytest.approx(3.0, rel=0.05)
    # Not positive definite: NaN, not a number that means nothing.
    assert np.isnan(fa.nees([[1.0, 0.0, 0.0]], [np.zeros((3, 3))])[0])


def test_evaluate_trajectory_holds_outside_and_switches_at_boundaries():
    # x(t) = t^2 on [0, 1], then 1 + 2 tau on [0, 2]: start 10 s.
    trajectory = fa.Trajectory(10.0, [fa.Segment(1.0, [0, 0, 1], [1], [2]), fa.Segment(2.0, [1, 2], [1], [2])])
    t = np.array([9.0, 10.0, 10.5, 11.0, 12.0, 13.0, 20.0])
    p = fa.evaluate_trajectory(trajectory, t)
    assert p[:, 0] == pytest.approx([0.0, 0.0, 0.25, 1.0, 3.0, 5.0, 5.0])
    assert p[:, 1] == pytest.approx([1.0] * 7) and p[:, 2] == pytest.approx([2.0] * 7)
    assert fa.trajectory_problem(trajectory) == ""
    broken = fa.Trajectory(0.0, [fa.Segment(1.0, [0], [0], [0]), fa.Segment(1.0, [0.5], [0], [0])])
    assert "does not start" in fa.trajectory_problem(broken)
    assert "non-finite" in fa.trajectory_problem(fa.Trajectory(0.0, [fa.Segment(1.0, [math.nan], [0], [0])]))


def test_reference_schedule_follows_the_controller_queue():
    def const(start, x):
        return fa.Trajectory(start, [fa.Segment(1.0, [x], [0], [0])])

    received = [(0.0, const(0.0, 1.0)),
                (0.1, const(2.0, 2.0)),   # queued for 2 s ...
                (0.2, const(1.0, 3.0)),   # ... dropped by this one, which starts earlier
                (0.3, const(1.5, 4.0)),   # queued after it
                (1.8, const(1.6, 5.0))]   # late (start already past at receipt): active on receipt
    t = np.array([-1.0, 0.5, 1.2, 1.55, 1.7, 1.9, 3.0])
    x = fa.evaluate_reference(fa.reference_schedule(received), t)[:, 0]
    assert np.isnan(x[0])
    assert x[1:] == pytest.approx([1.0, 3.0, 4.0, 4.0, 5.0, 5.0])


def test_interpolate_bridges_samples_but_not_gaps():
    t = np.array([0.0, 1.0, 2.0, 5.0])
    v = np.stack([t * 2.0, -t], axis=1)
    q = np.array([-0.5, 0.0, 0.25, 2.0, 3.0, 5.0, 6.0])
    out = fa.interpolate(t, v, q, max_gap_s=1.5)
    assert np.isnan(out[[0, 4, 6]]).all()
    assert out[[1, 2, 3, 5], 0] == pytest.approx([0.0, 0.5, 4.0, 10.0])
    assert out[[1, 2, 3, 5], 1] == pytest.approx([0.0, -0.25, -2.0, -5.0])


def test_distinct_points_keeps_first_appearances():
    nan = math.nan
    points = [[nan, nan, nan], [1, 2, 3], [1, 2, 3], [4, 5, 6], [1, 2, 3 + 1e-9]]
    assert fa.distinct_points(points).tolist() == [[1, 2, 3], [4, 5, 6]]
